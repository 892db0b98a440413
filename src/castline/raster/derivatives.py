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
from numba import prange

from castline._numba import parallel_kernel
from castline.sampling import sample_offset


@parallel_kernel
def _bary_derivatives(object_id, face_offset, prim_id, faces, positions, m, width, height, offsets, jitter_first,
                      jitter_count, seed, out):
    for n in prange(object_id.shape[0]):
        obj = object_id[n]
        if obj < 0:
            out[n, 0] = out[n, 1] = out[n, 2] = out[n, 3] = 0.0
            continue
        s, rest = n // (width * height), n % (width * height)
        j, i = rest // width, rest % width
        ox, oy = sample_offset(offsets, jitter_first, jitter_count, seed, s, i, j, width)
        x, y = i + ox, j + oy
        f = face_offset[obj] + prim_id[n]
        c = np.empty((3, 3))
        for k in range(3):
            p = positions[faces[f, k]]
            for row, axis in ((0, 0), (1, 1), (2, 3)):
                c[k, row] = m[axis, 0] * p[0] + m[axis, 1] * p[1] + m[axis, 2] * p[2] + m[axis, 3]
        # g_i = c_j x c_k: r_i = g_i . (x, y, 1), dr_i/dx = g_i[0], dr_i/dy = g_i[1]
        g = np.empty((3, 3))
        for k in range(3):
            a, b = c[(k + 1) % 3], c[(k + 2) % 3]
            g[k, 0] = a[1] * b[2] - a[2] * b[1]
            g[k, 1] = a[2] * b[0] - a[0] * b[2]
            g[k, 2] = a[0] * b[1] - a[1] * b[0]
        r1 = g[1, 0] * x + g[1, 1] * y + g[1, 2]
        r2 = g[2, 0] * x + g[2, 1] * y + g[2, 2]
        total = r1 + r2 + g[0, 0] * x + g[0, 1] * y + g[0, 2]
        if total == 0.0:
            out[n, 0] = out[n, 1] = out[n, 2] = out[n, 3] = 0.0
            continue
        for axis in range(2):  # d(r_i / R) = (dr_i R - r_i dR) / R^2
            d_total = g[0, axis] + g[1, axis] + g[2, axis]
            out[n, 2 * axis] = (g[1, axis] * total - r1 * d_total) / (total * total)
            out[n, 2 * axis + 1] = (g[2, axis] * total - r2 * d_total) / (total * total)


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
    _bary_derivatives(samples.object_id, world.face_offset, samples.prim_id, world.faces, world.positions,
                      camera.screen_from_world.matrix, camera.width, camera.height,
                      *pattern.kernel_arguments(camera.pixel_center), out)
    return out
