"""numba kernels of the shading library (private: callers go through classic/interpolate).

Per-sample work runs over *all* samples in one prange and skips misses, so no
compaction copies are made; samples write only their own row (deterministic).
"""

import numpy as np
from numba import prange

from castline._numba import inline_kernel, kernel, parallel_kernel

# An interpolated normal shorter than this is "cancelled": use the geometric normal.
NORMAL_FALLBACK = 1e-12

# Columns of the material table.
KA, KD, KS, SPEC, EYE_CONSTANT = 0, 3, 6, 9, 10
# Columns of the per-object table: material index, eye point (3), constant eye vector (3),
# 1 when the lighting space is the world itself (no transform needed).
MATERIAL, EYE_POINT, EYE_DIRECTION, IN_WORLD = 0, 1, 4, 7
# Integer exponents up to this are raised by repeated squaring; each squaring doubles the relative
# rounding error, so the result is within about n eps (<= 1.5e-11 here) of pow's.
MAX_SQUARING_EXPONENT = 2.0**16


@inline_kernel
def power(x, n):
    """x ** n for 0 < x <= 1: repeated squaring for integer n (a few multiplies), else pow."""
    if n != np.floor(n) or n > MAX_SQUARING_EXPONENT:
        return x ** n
    k = int(n)
    result = 1.0
    while k > 0:
        if k & 1:
            result *= x
        x *= x
        k >>= 1
    return result


@inline_kernel
def vertex_weights(b0, b1, b2, f, faces, w_vertex, screen):
    """Attribute weights of a sample: the barycentrics, or screen-linear ``b_i w_i / sum b_j w_j``."""
    if not screen:
        return b0, b1, b2
    a0 = b0 * w_vertex[faces[f, 0]]
    a1 = b1 * w_vertex[faces[f, 1]]
    a2 = b2 * w_vertex[faces[f, 2]]
    total = a0 + a1 + a2
    return a0 / total, a1 / total, a2 / total


@inline_kernel
def shading_normal(f, w0, w1, w2, faces, normals, face_normals):
    """Unit interpolated vertex normal; the geometric normal where the blend cancels."""
    v0, v1, v2 = faces[f, 0], faces[f, 1], faces[f, 2]
    nx = w0 * normals[v0, 0] + w1 * normals[v1, 0] + w2 * normals[v2, 0]
    ny = w0 * normals[v0, 1] + w1 * normals[v1, 1] + w2 * normals[v2, 1]
    nz = w0 * normals[v0, 2] + w1 * normals[v1, 2] + w2 * normals[v2, 2]
    length = np.sqrt(nx * nx + ny * ny + nz * nz)
    if length > NORMAL_FALLBACK:
        return nx / length, ny / length, nz / length
    return face_normals[f, 0], face_normals[f, 1], face_normals[f, 2]


@inline_kernel
def classic(px, py, pz, nx, ny, nz, obj, materials, objects, space_from_world, normal_matrix,
            light_dirs, light_colors, ambient, out, row):
    """The note's HW4 model at one world point with a world normal; writes ``out[row]``.

    ``Color = Ks sum Le (R.E)^s + Kd sum Le (N.L) + Ka La``, ``R = 2(N.L)N - L``.
    Per light: N.L and N.E both > 0 shade; both < 0 flip N and shade; else skip.
    Point and normal are first moved into the object's lighting space, where
    ``light_dirs[obj]`` and the eye are given.  Result clamped to [0, 1].
    """
    if objects[obj, IN_WORLD] != 0.0:
        x, y, z = px, py, pz
        ax, ay, az = nx, ny, nz
    else:
        m = space_from_world[obj]
        q = normal_matrix[obj]
        x = m[0, 0] * px + m[0, 1] * py + m[0, 2] * pz + m[0, 3]
        y = m[1, 0] * px + m[1, 1] * py + m[1, 2] * pz + m[1, 3]
        z = m[2, 0] * px + m[2, 1] * py + m[2, 2] * pz + m[2, 3]
        ax = q[0, 0] * nx + q[0, 1] * ny + q[0, 2] * nz
        ay = q[1, 0] * nx + q[1, 1] * ny + q[1, 2] * nz
        az = q[2, 0] * nx + q[2, 1] * ny + q[2, 2] * nz
    length = np.sqrt(ax * ax + ay * ay + az * az)
    if length > 0.0:  # a degenerate face has no normal: it gets the ambient term only
        length = 1.0 / length
    nx, ny, nz = ax * length, ay * length, az * length
    mat = materials[int(objects[obj, MATERIAL])]
    if mat[EYE_CONSTANT] != 0.0:
        ex, ey, ez = objects[obj, EYE_DIRECTION], objects[obj, EYE_DIRECTION + 1], objects[obj, EYE_DIRECTION + 2]
    else:
        ex = objects[obj, EYE_POINT] - x
        ey = objects[obj, EYE_POINT + 1] - y
        ez = objects[obj, EYE_POINT + 2] - z
        length = np.sqrt(ex * ex + ey * ey + ez * ez)
        if length > 0.0:
            ex, ey, ez = ex / length, ey / length, ez / length
    ne = nx * ex + ny * ey + nz * ez
    s_r = s_g = s_b = 0.0
    d_r = d_g = d_b = 0.0
    lights = light_dirs[obj]
    for k in range(lights.shape[0]):
        lx, ly, lz = lights[k, 0], lights[k, 1], lights[k, 2]
        nl = nx * lx + ny * ly + nz * lz
        if nl > 0.0 and ne > 0.0:
            sign = 1.0
        elif nl < 0.0 and ne < 0.0:
            sign = -1.0  # both on the back: flip N
            nl = -nl
        else:
            continue
        # R = 2 (N.L) N - L with the (possibly flipped) N, so R.E = 2 (N.L)(N.E) - L.E
        re = min(2.0 * nl * (sign * ne) - (lx * ex + ly * ey + lz * ez), 1.0)
        p = power(re, mat[SPEC]) if re > 0.0 else 0.0
        s_r += light_colors[k, 0] * p
        s_g += light_colors[k, 1] * p
        s_b += light_colors[k, 2] * p
        d_r += light_colors[k, 0] * nl
        d_g += light_colors[k, 1] * nl
        d_b += light_colors[k, 2] * nl
    r = mat[KS] * s_r + mat[KD] * d_r
    g = mat[KS + 1] * s_g + mat[KD + 1] * d_g
    b = mat[KS + 2] * s_b + mat[KD + 2] * d_b
    if ambient.shape[0] == 3:  # empty when the scene has no ambient light
        r += mat[KA] * ambient[0]
        g += mat[KA + 1] * ambient[1]
        b += mat[KA + 2] * ambient[2]
    out[row, 0] = min(max(r, 0.0), 1.0)
    out[row, 1] = min(max(g, 0.0), 1.0)
    out[row, 2] = min(max(b, 0.0), 1.0)


@parallel_kernel
def shade_points(points, normals, obj, materials, objects, space_from_world, normal_matrix,
                 light_dirs, light_colors, ambient, out):
    """Classic colour of (p, 3) world points with (p, 3) world normals of objects ``obj``."""
    for s in prange(points.shape[0]):
        classic(points[s, 0], points[s, 1], points[s, 2], normals[s, 0], normals[s, 1], normals[s, 2],
                obj[s], materials, objects, space_from_world, normal_matrix, light_dirs, light_colors,
                ambient, out, s)


@parallel_kernel
def shade_samples(object_id, prim_id, bary, world_position, object_mode, face_offset, faces, normals,
                  face_normals, w_vertex, screen, face_slot, corner_colors, background, materials, objects,
                  space_from_world, normal_matrix, light_dirs, light_colors, ambient, out):
    """Colour of every sample in one pass: background, flat, Gouraud or Phong by its object's mode.

    Phong (mode 2) interpolates the normal and shades the sample; flat (0)
    copies and Gouraud (1) blends the precomputed ``corner_colors[face_slot[f]]``
    (3 corners, rgb; a flat face stores its colour thrice).
    """
    for s in prange(object_id.shape[0]):
        obj = object_id[s]
        if obj < 0:
            out[s, 0], out[s, 1], out[s, 2] = background[0], background[1], background[2]
            continue
        f = face_offset[obj] + prim_id[s]
        mode = object_mode[obj]
        if mode == 0:
            c = corner_colors[face_slot[f]]
            out[s, 0], out[s, 1], out[s, 2] = c[0, 0], c[0, 1], c[0, 2]
            continue
        w0, w1, w2 = vertex_weights(bary[s, 0], bary[s, 1], bary[s, 2], f, faces, w_vertex, screen)
        if mode == 1:
            c = corner_colors[face_slot[f]]
            for k in range(3):
                out[s, k] = w0 * c[0, k] + w1 * c[1, k] + w2 * c[2, k]
            continue
        nx, ny, nz = shading_normal(f, w0, w1, w2, faces, normals, face_normals)
        classic(world_position[s, 0], world_position[s, 1], world_position[s, 2], nx, ny, nz, obj,
                materials, objects, space_from_world, normal_matrix, light_dirs, light_colors, ambient, out, s)


# The same body compiled serially, for shading sample ranges inside the ray caster's worker threads
# (parallel numba kernels must not be entered from several Python threads at once).
shade_samples_serial = kernel(shade_samples.py_func)


@kernel
def mark_faces(object_id, prim_id, object_mode, face_offset, mode, marked):
    """marked[f] = True for every face of a ``mode`` object that some sample sees."""
    for s in range(object_id.shape[0]):
        obj = object_id[s]
        if obj >= 0 and object_mode[obj] == mode:
            marked[face_offset[obj] + prim_id[s]] = True


@parallel_kernel
def attribute_weight_rows(bary, face, faces, w_vertex, screen, out):
    """``vertex_weights`` for (n,) samples: (n, 3) barycentrics -> (n, 3) attribute weights."""
    for s in prange(face.shape[0]):
        out[s, 0], out[s, 1], out[s, 2] = vertex_weights(bary[s, 0], bary[s, 1], bary[s, 2], face[s], faces,
                                                         w_vertex, screen)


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
