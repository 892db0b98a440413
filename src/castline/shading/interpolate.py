"""Attribute interpolation from barycentrics: the one copy both pipelines use.

The per-sample math lives in ``_kernels.vertex_weights`` and
``_kernels.shading_normal`` (inlined into the shading kernels); these wrappers
expose it for arrays.
"""

import numpy as np

from castline.shading import _kernels
from castline.threads import run_rows


def clip_w(world, camera):
    """Clip-space w of every vertex (the perspective divisor): (V,) float64."""
    ndc = camera.ndc_from_world.matrix
    return world.positions @ ndc[3, :3] + ndc[3, 3]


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
        ``"screen"`` gives the screen-linear weights of classic Gouraud
        interpolation: ``l_i = b_i w_i / sum_j b_j w_j`` with ``w`` the clip
        w of each vertex (undoing the perspective division).

    Returns
    -------
    (n, 3) float64
    """
    screen = interpolation == "screen"
    w_vertex = clip_w(world, camera) if screen else np.ones(1)
    out = np.empty((len(face), 3))
    run_rows(_kernels.attribute_weight_rows, len(face), np.ascontiguousarray(bary, np.float64),
             np.ascontiguousarray(face, np.int64), world.faces, w_vertex, screen, out)
    return out


def interpolate(values, faces, face, weights):
    """Blend per-vertex values: (V, d) values, (n,) faces, (n, 3) weights -> (n, d) float64."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    out = np.empty((len(face), values.shape[1]))
    run_rows(_kernels.interpolate_rows, len(face), values, faces, np.ascontiguousarray(face, np.int64),
                              np.ascontiguousarray(weights, np.float64), out)
    return out
