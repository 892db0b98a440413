"""numba kernels of the shading library (private: callers go through interpolate/classic)."""

import numpy as np
from numba import prange

from castline._numba import parallel_kernel

# An interpolated normal shorter than this is "cancelled": use the geometric normal.
NORMAL_FALLBACK = 1e-12


@parallel_kernel
def interpolate_rows(values, faces, face, weights, out):
    """out[s] = sum_i weights[s, i] * values[faces[face[s], i]] for (n,) samples."""
    for s in prange(face.shape[0]):
        f = face[s]
        for c in range(values.shape[1]):
            acc = 0.0
            for i in range(3):
                acc += weights[s, i] * values[faces[f, i], c]
            out[s, c] = acc


@parallel_kernel
def shading_normals(normals, face_normals, faces, face, weights, out):
    """Unit interpolated vertex normals; the geometric normal where they cancel."""
    for s in prange(face.shape[0]):
        f = face[s]
        nx = ny = nz = 0.0
        for i in range(3):
            v = faces[f, i]
            w = weights[s, i]
            nx += w * normals[v, 0]
            ny += w * normals[v, 1]
            nz += w * normals[v, 2]
        length = np.sqrt(nx * nx + ny * ny + nz * nz)
        if length > NORMAL_FALLBACK:
            out[s, 0], out[s, 1], out[s, 2] = nx / length, ny / length, nz / length
        else:
            out[s, 0], out[s, 1], out[s, 2] = face_normals[f, 0], face_normals[f, 1], face_normals[f, 2]


@parallel_kernel
def classic_model(points, normals, material, ka, kd, ks, spec, eye_constant,
                  eye_point, eye_direction, light_dirs, light_colors, ambient, out):
    """The note's HW4 model per point, with its sign rule and clamping.

    ``Color = Ks sum Le (R.E)^s + Kd sum Le (N.L) + Ka La``, ``R = 2(N.L)N - L``.
    Per light: N.L and N.E both > 0 shade; both < 0 flip N and shade; else skip.
    All vectors are in one lighting space; ``out`` is (n, 3), clamped to [0, 1].
    """
    for s in prange(points.shape[0]):
        m = material[s]
        if eye_constant[m]:
            ex, ey, ez = eye_direction[0], eye_direction[1], eye_direction[2]
        else:
            ex = eye_point[0] - points[s, 0]
            ey = eye_point[1] - points[s, 1]
            ez = eye_point[2] - points[s, 2]
            length = np.sqrt(ex * ex + ey * ey + ez * ez)
            if length > 0.0:
                ex, ey, ez = ex / length, ey / length, ez / length
        nx, ny, nz = normals[s, 0], normals[s, 1], normals[s, 2]
        ne = nx * ex + ny * ey + nz * ez
        spec_r = spec_g = spec_b = 0.0
        diff_r = diff_g = diff_b = 0.0
        for k in range(light_dirs.shape[0]):
            lx, ly, lz = light_dirs[k, 0], light_dirs[k, 1], light_dirs[k, 2]
            nl = nx * lx + ny * ly + nz * lz
            if nl > 0.0 and ne > 0.0:
                sign = 1.0
            elif nl < 0.0 and ne < 0.0:
                sign = -1.0  # both on the back: flip N
                nl = -nl
            else:
                continue
            # R = 2 (N.L) N - L with the (possibly flipped) N; R.E = 2 (N.L)(N.E) - L.E
            re = 2.0 * nl * (sign * ne) - (lx * ex + ly * ey + lz * ez)
            if re > 1.0:
                re = 1.0
            if re > 0.0:
                p = re ** spec[m]
                spec_r += light_colors[k, 0] * p
                spec_g += light_colors[k, 1] * p
                spec_b += light_colors[k, 2] * p
            diff_r += light_colors[k, 0] * nl
            diff_g += light_colors[k, 1] * nl
            diff_b += light_colors[k, 2] * nl
        r = ks[m, 0] * spec_r + kd[m, 0] * diff_r + ka[m, 0] * ambient[0]
        g = ks[m, 1] * spec_g + kd[m, 1] * diff_g + ka[m, 1] * ambient[1]
        b = ks[m, 2] * spec_b + kd[m, 2] * diff_b + ka[m, 2] * ambient[2]
        out[s, 0] = min(max(r, 0.0), 1.0)
        out[s, 1] = min(max(g, 0.0), 1.0)
        out[s, 2] = min(max(b, 0.0), 1.0)
