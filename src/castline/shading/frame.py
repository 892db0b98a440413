"""Tangent frames for anisotropic shading, the same in both pipelines.

The tangent X is the face's dp/du (from its uv parametrisation) made
orthogonal to the shading normal; where an object has no uvs, or dp/du is
degenerate or parallel to N, X comes from the branchless orthonormal basis of
N (Duff et al. 2017, the one Mitsuba's ``coordinate_system`` builds).  Y = N x X.
Isotropic models do not depend on the choice.
"""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.threads import FACE_ROWS, run_rows

TANGENT_MIN = 1e-9  # a tangent shorter than this after removing its normal part is degenerate


@inline_kernel
def orthonormal_basis(nx, ny, nz):
    """X, Y completing the unit normal N to a right-handed frame (X, Y, N)."""
    sign = 1.0 if nz >= 0.0 else -1.0
    a = -1.0 / (sign + nz)
    b = nx * ny * a
    return 1.0 + sign * nx * nx * a, sign * b, -sign * nx, b, sign + ny * ny * a, -ny


@inline_kernel
def tangent_frame(nx, ny, nz, tx, ty, tz):
    """(X, Y) for the unit normal N and a tangent guess T (zero: none): Gram-Schmidt, else the basis of N."""
    d = tx * nx + ty * ny + tz * nz
    ux, uy, uz = tx - d * nx, ty - d * ny, tz - d * nz
    length = np.sqrt(ux * ux + uy * uy + uz * uz)
    if not length > TANGENT_MIN:
        return orthonormal_basis(nx, ny, nz)
    ux, uy, uz = ux / length, uy / length, uz / length
    return ux, uy, uz, ny * uz - nz * uy, nz * ux - nx * uz, nx * uy - ny * ux


@kernel
def _face_uv_derivatives(lo, hi, positions, uvs, faces, face_object, has_uvs, out):
    """dp/du, dp/dv of faces ``lo..hi - 1`` into ``out`` (F, 6)."""
    for f in range(lo, hi):
        for k in range(6):
            out[f, k] = 0.0
        if not has_uvs[face_object[f]]:
            continue
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        du1, dv1 = uvs[b, 0] - uvs[a, 0], uvs[b, 1] - uvs[a, 1]
        du2, dv2 = uvs[c, 0] - uvs[a, 0], uvs[c, 1] - uvs[a, 1]
        det = du1 * dv2 - dv1 * du2
        if det == 0.0:
            continue
        for k in range(3):  # e1 = du1 pu + dv1 pv, e2 = du2 pu + dv2 pv, solved for pu and pv
            e1 = positions[b, k] - positions[a, k]
            e2 = positions[c, k] - positions[a, k]
            out[f, k] = (dv2 * e1 - dv1 * e2) / det
            out[f, 3 + k] = (du1 * e2 - du2 * e1) / det


def face_uv_derivatives(world):
    """(F, 6) float64 world dp/du and dp/dv of every face (zeros where the object has no uvs or they are degenerate)."""
    out = np.empty((len(world.faces), 6))
    run_rows(_face_uv_derivatives, len(world.faces), world.positions, world.uvs, world.faces, world.face_object,
             world.has_uvs, out, min_rows=FACE_ROWS)
    return out


def face_tangents(world):
    """(F, 3) float64 dp/du of every face (zeros where the object has no uvs or they are degenerate)."""
    return np.ascontiguousarray(face_uv_derivatives(world)[:, :3])
