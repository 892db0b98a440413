"""Attribute interpolation from barycentrics: the one copy both pipelines use."""

import numpy as np

from castline.shading import _kernels


def attribute_weights(bary, face, world, camera, interpolation):
    """Per-sample weights of the three vertices for attribute interpolation.

    Parameters
    ----------
    bary : (n, 3) float64
        Perspective-correct barycentrics (from either pipeline).
    face : (n,) int64
        Global face index of each sample.
    world : WorldMesh
    camera : CameraModel
    interpolation : {"perspective", "screen"}
        ``"screen"`` returns the screen-linear weights the classic Gouraud
        interpolation uses: ``l_i = b_i w_i / sum_j b_j w_j`` with ``w`` the
        clip-space w of each vertex (the inverse of the perspective divide).

    Returns
    -------
    (n, 3) float64
    """
    if interpolation == "perspective":
        return bary
    ndc = camera.ndc_from_world.matrix
    w_vertex = world.positions @ ndc[3, :3] + ndc[3, 3]           # (V,)
    w = w_vertex[world.faces[face]]                               # (n, 3)
    weighted = bary * w
    return weighted / weighted.sum(axis=1, keepdims=True)


def interpolate(values, faces, face, weights):
    """Blend per-vertex values: (V, d) -> (n, d) float64."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    out = np.empty((len(face), values.shape[1]))
    _kernels.interpolate_rows(values, faces, np.ascontiguousarray(face, np.int64),
                              np.ascontiguousarray(weights, np.float64), out)
    return out


def interpolate_normals(world, face, weights):
    """Unit shading normals (n, 3), re-normalised, geometric normal where they cancel."""
    out = np.empty((len(face), 3))
    _kernels.shading_normals(world.normals, world.face_normals, world.faces,
                             np.ascontiguousarray(face, np.int64),
                             np.ascontiguousarray(weights, np.float64), out)
    return out
