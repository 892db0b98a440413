"""Screen derivatives of the barycentrics, analytic per triangle: the rasterizer's texture footprints.

With the corners' homogeneous screen coordinates c_i = (X_i, Y_i, W_i)
(``screen_from_world`` before the division), a screen point q = (x, y, 1)
has perspective-correct barycentrics b_i = r_i / (r_0 + r_1 + r_2) with
r_i = (c_j x c_k) . q (i, j, k cyclic): the rows of the inverse of the matrix
[c_0 c_1 c_2], up to its determinant, which cancels.  The r_i are linear in
x and y (the triangle setup), so db_i/dx and db_i/dy follow by the quotient
rule.  The homogeneous form holds for corners behind the camera too (W < 0),
so clipping does not enter.
"""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.sampling import sample_position
from castline.threads import run_rows


@inline_kernel
def _homogeneous(m, p):
    """(X, Y, W) of world point p under ``screen_from_world`` (before the division)."""
    return (m[0, 0] * p[0] + m[0, 1] * p[1] + m[0, 2] * p[2] + m[0, 3],
            m[1, 0] * p[0] + m[1, 1] * p[1] + m[1, 2] * p[2] + m[1, 3],
            m[3, 0] * p[0] + m[3, 1] * p[1] + m[3, 2] * p[2] + m[3, 3])


@kernel
def _bary_derivatives(lo, hi, object_id, face_offset, prim_id, faces, positions, m, width, height, offsets,
                      jitter_first, jitter_count, seed, out):
    """:func:`screen_bary_derivatives` of samples ``lo..hi - 1``."""
    for n in range(lo, hi):
        obj = object_id[n]
        if obj < 0:
            out[n, 0] = out[n, 1] = out[n, 2] = out[n, 3] = 0.0
            continue
        x, y = sample_position(n, width, height, offsets, jitter_first, jitter_count, seed)
        f = face_offset[obj] + prim_id[n]
        # homogeneous screen corners (X, Y, W)
        h = faces[f]
        q0, q1, q2 = positions[h[0]], positions[h[1]], positions[h[2]]
        x0, y0, w0 = _homogeneous(m, q0)
        x1, y1, w1 = _homogeneous(m, q1)
        x2, y2, w2 = _homogeneous(m, q2)
        # g_i = c_j x c_k: r_i = g_i . (x, y, 1), dr_i/dx = g_i[0], dr_i/dy = g_i[1]
        g0x, g0y, g0w = y1 * w2 - w1 * y2, w1 * x2 - x1 * w2, x1 * y2 - y1 * x2
        g1x, g1y, g1w = y2 * w0 - w2 * y0, w2 * x0 - x2 * w0, x2 * y0 - y2 * x0
        g2x, g2y, g2w = y0 * w1 - w0 * y1, w0 * x1 - x0 * w1, x0 * y1 - y0 * x1
        r1 = g1x * x + g1y * y + g1w
        r2 = g2x * x + g2y * y + g2w
        total = r1 + r2 + g0x * x + g0y * y + g0w
        if total == 0.0:
            out[n, 0] = out[n, 1] = out[n, 2] = out[n, 3] = 0.0
            continue
        # d(r_i / R) = (dr_i R - r_i dR) / R^2
        inv = 1.0 / (total * total)
        dx_total, dy_total = g0x + g1x + g2x, g0y + g1y + g2y
        out[n, 0] = (g1x * total - r1 * dx_total) * inv
        out[n, 1] = (g2x * total - r2 * dx_total) * inv
        out[n, 2] = (g1y * total - r1 * dy_total) * inv
        out[n, 3] = (g2y * total - r2 * dy_total) * inv


def screen_bary_derivatives(samples, world, camera, pattern):
    """(n, 4) float64 d(b1, b2)/dx, d(b1, b2)/dy of every sample (0 on misses).

    Parameters
    ----------
    samples : SurfaceSamples
    world : WorldMesh
    camera : CameraModel
    pattern : SamplePattern
    """
    out = np.empty((samples.count, 4))
    run_rows(_bary_derivatives, samples.count, samples.object_id, world.face_offset, samples.prim_id, world.faces,
             world.positions, camera.screen_from_world.matrix, camera.width, camera.height,
             *pattern.kernel_arguments(camera.pixel_center), out)
    return out
