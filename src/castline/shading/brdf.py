"""Evaluate any material's BRDF for arrays of directions: the entry point tests and tools use.

The render kernels call :func:`castline.shading.models.evaluate` per sample;
this wraps the same dispatch for (n, 3) arrays of world directions.
"""

import numpy as np
from castline._numba import kernel
from castline.shading import disney, models
from castline.shading.frame import tangent_frame


@kernel
def _evaluate_rows(model, lobe, p, light, view, normal, tangent, out):
    """f per row; ``lobe`` >= 0 picks one Disney lobe (``disney.LOBES``), -1 the whole model."""
    for s in range(light.shape[0]):
        nx, ny, nz = normal[s, 0], normal[s, 1], normal[s, 2]
        xx, xy, xz, yx, yy, yz = tangent_frame(nx, ny, nz, tangent[s, 0], tangent[s, 1], tangent[s, 2])
        lx = light[s, 0] * xx + light[s, 1] * xy + light[s, 2] * xz
        ly = light[s, 0] * yx + light[s, 1] * yy + light[s, 2] * yz
        lz = light[s, 0] * nx + light[s, 1] * ny + light[s, 2] * nz
        vx = view[s, 0] * xx + view[s, 1] * xy + view[s, 2] * xz
        vy = view[s, 0] * yx + view[s, 1] * yy + view[s, 2] * yz
        vz = view[s, 0] * nx + view[s, 1] * ny + view[s, 2] * nz
        if lz > 0.0 and vz > 0.0 and lobe >= 0:
            out[s, 0], out[s, 1], out[s, 2] = disney.evaluate_lobe(p, lobe, lx, ly, lz, vx, vy, vz)
        elif lz > 0.0 and vz > 0.0:
            out[s, 0], out[s, 1], out[s, 2] = models.evaluate(model, p, lx, ly, lz, vx, vy, vz)
        else:
            out[s, 0] = out[s, 1] = out[s, 2] = 0.0


def evaluate(material, light, view, normal, tangent=None, *, lobe=None):
    """f(L, V) of a physically based material, cosine not included: (n, 3) float64.

    Parameters
    ----------
    material : PhysicalMaterial
    light, view : (n, 3) float64
        Unit directions towards the light and towards the eye.
    normal : (n, 3) float64
        Unit shading normals.
    tangent : (n, 3) float64, optional
        Tangent guesses (made orthogonal to the normal); default: the normal's
        orthonormal basis (:mod:`castline.shading.frame`).
    lobe : str, optional
        A Disney material's single lobe (a key of ``disney.LOBES``); default the whole BRDF.
    """
    if lobe is not None and material.model != "disney":
        raise ValueError(f"only Disney materials have separate lobes, not {material.model!r}")
    light, view, normal = (np.ascontiguousarray(np.broadcast_to(a, np.shape(light)), np.float64)
                           for a in (light, view, normal))
    tangent = np.zeros_like(light) if tangent is None else \
        np.ascontiguousarray(np.broadcast_to(tangent, light.shape), np.float64)
    out = np.empty(light.shape)
    _evaluate_rows(material.model_id, -1 if lobe is None else disney.LOBES[lobe], material.row, light, view, normal,
                   tangent, out)
    return out
