"""numba kernels of the shading library (private: callers go through shader/interpolate).

Per-sample work runs over *all* samples of a range and skips misses, so no
compaction copies are made; samples write only their own row (deterministic).
The shading kernels are serial and nogil: the shader runs ranges of samples
on Python threads (:mod:`castline.threads`), so the model code is compiled
once, not again inside a parallel kernel.
"""

import numpy as np
from numba import prange

from castline._numba import inline_kernel, kernel, parallel_kernel
from castline.shading import classic, models
from castline.shading.context import MATERIAL, surface_in_lighting_space, tangent_in_lighting_space
from castline.shading.frame import tangent_frame

# An interpolated normal shorter than this is "cancelled": use the geometric normal.
NORMAL_FALLBACK = 1e-12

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


@kernel
def physical(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model, params, constant_eye, objects, space_from_world,
             normal_matrix, light_dirs, light_colors, ambient):
    """A physically based material at one world point: ``sum_l f(L, V) pi c_l max(N.L, 0) + albedo La``.

    A directional light of colour c delivers irradiance pi c, so Lambert's
    albedo kd gives the classic diffuse term exactly.  Two-sided like Mitsuba's
    ``twosided``: a normal facing away from the eye is flipped.  No clamping
    (linear radiance).  ``(tx, ty, tz)`` is a world tangent guess (zero: none).  Returns (r, g, b).
    """
    nx, ny, nz, ex, ey, ez = surface_in_lighting_space(px, py, pz, nx, ny, nz, obj, constant_eye, objects,
                                                       space_from_world, normal_matrix)
    m = int(objects[obj, MATERIAL])
    p = params[m]
    r = g = b = 0.0
    if ambient.shape[0] == 3:
        ar, ag, ab = models.diffuse_albedo(model[m], p)
        r, g, b = ar * ambient[0], ag * ambient[1], ab * ambient[2]
    if nx * ex + ny * ey + nz * ez < 0.0:
        nx, ny, nz = -nx, -ny, -nz
    if nx == 0.0 and ny == 0.0 and nz == 0.0:  # a degenerate face: the ambient term only
        return r, g, b
    tx, ty, tz = tangent_in_lighting_space(tx, ty, tz, obj, objects, space_from_world)
    xx, xy, xz, yx, yy, yz = tangent_frame(nx, ny, nz, tx, ty, tz)
    vx, vy, vz = ex * xx + ey * xy + ez * xz, ex * yx + ey * yy + ez * yz, ex * nx + ey * ny + ez * nz
    lights = light_dirs[obj]
    for k in range(lights.shape[0]):
        wx, wy, wz = lights[k, 0], lights[k, 1], lights[k, 2]
        lz = wx * nx + wy * ny + wz * nz
        if not (lz > 0.0 and vz > 0.0):
            continue
        lx, ly = wx * xx + wy * xy + wz * xz, wx * yx + wy * yy + wz * yz
        fr, fg, fb = models.evaluate(model[m], p, lx, ly, lz, vx, vy, vz)
        w = np.pi * lz
        r += fr * w * light_colors[k, 0]
        g += fg * w * light_colors[k, 1]
        b += fb * w * light_colors[k, 2]
    return r, g, b


@inline_kernel
def shade_point(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model, params, constant_eye, objects, space_from_world,
                normal_matrix, light_dirs, light_colors, ambient):
    """The one dispatch point: the classic model, or a physically based one, by the object's material: (r, g, b)."""
    if model[int(objects[obj, MATERIAL])] == models.CLASSIC:
        return classic.shade(px, py, pz, nx, ny, nz, obj, params, constant_eye, objects, space_from_world,
                             normal_matrix, light_dirs, light_colors, ambient)
    return physical(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model, params, constant_eye, objects, space_from_world,
                    normal_matrix, light_dirs, light_colors, ambient)


@kernel
def shade_points(points, normals, tangents, obj, model, params, constant_eye, objects, space_from_world,
                 normal_matrix, light_dirs, light_colors, ambient, out):
    """Colour of (p, 3) world points with (p, 3) world normals and tangent guesses of objects ``obj``."""
    for s in range(points.shape[0]):
        out[s, 0], out[s, 1], out[s, 2] = shade_point(
            points[s, 0], points[s, 1], points[s, 2], normals[s, 0], normals[s, 1], normals[s, 2], tangents[s, 0],
            tangents[s, 1], tangents[s, 2], obj[s], model, params, constant_eye, objects, space_from_world,
            normal_matrix, light_dirs, light_colors, ambient)


@kernel
def shade_samples(object_id, prim_id, bary, world_position, object_mode, face_offset, faces, normals,
                  face_normals, face_tangent, w_vertex, screen, face_slot, corner_colors, background, model, params,
                  constant_eye, objects, space_from_world, normal_matrix, light_dirs, light_colors, ambient, out):
    """Colour of every sample in one pass: background, flat, Gouraud or Phong by its object's mode.

    Phong (mode 2) interpolates the normal and shades the sample; flat (0)
    copies and Gouraud (1) blends the precomputed ``corner_colors[face_slot[f]]``
    (3 corners, rgb; a flat face stores its colour thrice).  ``face_tangent``
    (F, 3) holds dp/du per face where some material is anisotropic, else (0, 3).
    """
    for s in range(object_id.shape[0]):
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
        tx = ty = tz = 0.0
        if face_tangent.shape[0] > 0:
            tx, ty, tz = face_tangent[f, 0], face_tangent[f, 1], face_tangent[f, 2]
        out[s, 0], out[s, 1], out[s, 2] = shade_point(
            world_position[s, 0], world_position[s, 1], world_position[s, 2], nx, ny, nz, tx, ty, tz, obj, model,
            params, constant_eye, objects, space_from_world, normal_matrix, light_dirs, light_colors, ambient)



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
