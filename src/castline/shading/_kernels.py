"""numba kernels of the shading library (private: callers go through shader/interpolate).

Per-sample work runs over *all* samples of a range and skips misses, so no
compaction copies are made; samples write only their own row (deterministic).
The shading kernels are serial and nogil: the shader runs ranges of samples
on Python threads (:mod:`castline.threads`), so the model code is compiled
once, not again inside a parallel kernel.
"""

import numpy as np
from numba import types
from numba.extending import overload

from castline._numba import inline_kernel, kernel, loop_kernel
from castline.numerics import safe_normalize
from castline.shading import classic, models
from castline.shading.context import (EYE_POINT, IN_WORLD, MATERIAL, affine, surface_in_lighting_space,
                                      tangent_in_lighting_space)
from castline.shading.frame import tangent_frame
from castline.shading.microfacet import ALPHA_MIN
from castline.shading.texture_table import (AMBIENT_COLUMN, BUMP, COLOR, COLOR_COLUMN, FIRST_LEVEL, FREQUENCY, GL,
                                            IMAGE, KIND, NORMAL_MAP, OCTAVES, ROUGHNESS, ROUGHNESS_COLUMN,
                                            ROUGHNESS_SQUARED, SCALE_U, SCALE_V, sample)
from castline.shading.textures import WIDTH, HEIGHT, texel_scale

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
    ux, uy, uz, ok = safe_normalize(nx, ny, nz, NORMAL_FALLBACK)
    if ok:
        return ux, uy, uz
    return face_normals[f, 0], face_normals[f, 1], face_normals[f, 2]


@kernel
def physical(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model_id, p, constant_eye, objects, space_from_world,
             normal_matrix, light_dirs, light_colors, ambient):
    """A physically based material (row ``p``) at one world point: ``sum_l f(L, V) pi c_l max(N.L, 0) + albedo La``.

    A directional light of colour c delivers irradiance pi c, so Lambert's
    albedo kd gives the classic diffuse term exactly.  Two-sided like Mitsuba's
    ``twosided``: a normal facing away from the eye is flipped.  No clamping
    (linear radiance).  ``(tx, ty, tz)`` is a world tangent guess (zero: none).  Returns (r, g, b).
    """
    nx, ny, nz, ex, ey, ez = surface_in_lighting_space(px, py, pz, nx, ny, nz, obj, constant_eye, objects,
                                                       space_from_world, normal_matrix)
    r = g = b = 0.0
    if ambient.shape[0] == 3:
        ar, ag, ab = models.diffuse_albedo(model_id, p)
        r, g, b = ar * ambient[0], ag * ambient[1], ab * ambient[2]
    if nx * ex + ny * ey + nz * ez < 0.0:
        nx, ny, nz = -nx, -ny, -nz
    if nx == 0.0 and ny == 0.0 and nz == 0.0:  # a degenerate face: the ambient term only
        return r, g, b
    tx, ty, tz = tangent_in_lighting_space(tx, ty, tz, obj, objects, space_from_world)
    xx, xy, xz, yx, yy, yz = tangent_frame(nx, ny, nz, tx, ty, tz)
    vx, vy, vz = ex * xx + ey * xy + ez * xz, ex * yx + ey * yy + ez * yz, ex * nx + ey * ny + ez * nz
    for k in range(light_dirs.shape[1]):
        wx, wy, wz = light_dirs[obj, k, 0], light_dirs[obj, k, 1], light_dirs[obj, k, 2]
        lz = wx * nx + wy * ny + wz * nz
        if not (lz > 0.0 and vz > 0.0):
            continue
        lx, ly = wx * xx + wy * xy + wz * xz, wx * yx + wy * yy + wz * yz
        fr, fg, fb = models.evaluate(model_id, p, lx, ly, lz, vx, vy, vz)
        w = np.pi * lz
        r += fr * w * light_colors[k, 0]
        g += fg * w * light_colors[k, 1]
        b += fb * w * light_colors[k, 2]
    return r, g, b


def shade_point(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model, m, row, constant_eye, objects, space_from_world,
                normal_matrix, light_dirs, light_colors, ambient):
    """The one dispatch point: material ``m``'s model (``model[m]``) with material row ``row``: (r, g, b).

    Kernels only (a numba overload, inlined into its callers).  ``model`` is
    None in a scene of classic materials only: the caller is then compiled
    without the physically based models, chosen by type at compile time.
    """
    raise TypeError("shade_point is called from numba kernels only")


@overload(shade_point, inline="always")
def _shade_point(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model, m, row, constant_eye, objects, space_from_world,
                 normal_matrix, light_dirs, light_colors, ambient):
    if isinstance(model, types.NoneType):
        def classic_only(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model, m, row, constant_eye, objects,
                         space_from_world, normal_matrix, light_dirs, light_colors, ambient):
            return classic.shade(px, py, pz, nx, ny, nz, obj, row, constant_eye, objects, space_from_world,
                                 normal_matrix, light_dirs, light_colors, ambient)
        return classic_only

    def any_model(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model, m, row, constant_eye, objects, space_from_world,
                  normal_matrix, light_dirs, light_colors, ambient):
        if model[m] == models.CLASSIC:
            return classic.shade(px, py, pz, nx, ny, nz, obj, row, constant_eye, objects, space_from_world,
                                 normal_matrix, light_dirs, light_colors, ambient)
        return physical(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model[m], row, constant_eye, objects,
                        space_from_world, normal_matrix, light_dirs, light_colors, ambient)
    return any_model


@loop_kernel
def shade_points(points, normals, tangents, obj, model, params, constant_eye, objects, space_from_world,
                 normal_matrix, light_dirs, light_colors, ambient, out):
    """Colour of (p, 3) world points with (p, 3) world normals and tangent guesses of objects ``obj``."""
    for s in range(points.shape[0]):
        m = int(objects[obj[s], MATERIAL])
        out[s, 0], out[s, 1], out[s, 2] = shade_point(
            points[s, 0], points[s, 1], points[s, 2], normals[s, 0], normals[s, 1], normals[s, 2], tangents[s, 0],
            tangents[s, 1], tangents[s, 2], obj[s], model, m, params[m], constant_eye, objects, space_from_world,
            normal_matrix, light_dirs, light_colors, ambient)


@inline_kernel
def _weight_slopes(b0, b1, b2, d1, d2, f, faces, w_vertex, screen):
    """d(w1, w2) of the attribute weights from d(b1, b2) of the barycentrics (db0 = -db1 - db2).

    Perspective: the weights are the barycentrics.  Screen-linear: w_i = b_i W_i / S with S = sum b_j W_j,
    so dw_i = W_i (db_i S - b_i dS) / S^2, dS = sum W_j db_j.
    """
    if not screen:
        return d1, d2
    q0, q1, q2 = w_vertex[faces[f, 0]], w_vertex[faces[f, 1]], w_vertex[faces[f, 2]]
    total = b0 * q0 + b1 * q1 + b2 * q2
    d_total = -(d1 + d2) * q0 + d1 * q1 + d2 * q2
    return (q1 * (d1 * total - b1 * d_total) / (total * total), q2 * (d2 * total - b2 * d_total) / (total * total))


@inline_kernel
def sample_uv(f, w0, w1, w2, b0, b1, b2, faces, uvs, w_vertex, screen, bary_derivatives, s, footprint):
    """(u, v) blended with the attribute weights w, and its screen derivatives (zero without any): 6 floats.

    ``bary_derivatives[s]`` = d(b1, b2)/dx, d(b1, b2)/dy of the perspective-correct barycentrics b per pixel,
    turned into the weights' derivatives and scaled by ``footprint``; with w0 = 1 - w1 - w2,
    du/dx = dw1/dx (u1 - u0) + dw2/dx (u2 - u0).
    """
    a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
    u = w0 * uvs[a, 0] + w1 * uvs[b, 0] + w2 * uvs[c, 0]
    v = w0 * uvs[a, 1] + w1 * uvs[b, 1] + w2 * uvs[c, 1]
    if bary_derivatives.shape[0] == 0:
        return u, v, 0.0, 0.0, 0.0, 0.0
    d = bary_derivatives[s]
    x1, x2 = _weight_slopes(b0, b1, b2, d[0], d[1], f, faces, w_vertex, screen)
    y1, y2 = _weight_slopes(b0, b1, b2, d[2], d[3], f, faces, w_vertex, screen)
    u1, u2, v1, v2 = uvs[b, 0] - uvs[a, 0], uvs[c, 0] - uvs[a, 0], uvs[b, 1] - uvs[a, 1], uvs[c, 1] - uvs[a, 1]
    return (u, v, footprint * (x1 * u1 + x2 * u2), footprint * (x1 * v1 + x2 * v2),
            footprint * (y1 * u1 + y2 * u2), footprint * (y1 * v1 + y2 * v2))


@kernel
def bumped_normal(nx, ny, nz, frames, f, hu, hv):
    """The normal of p + h N for height slopes (hu, hv) = dh/du, dh/dv: |pu x pv| N + s (hv pu x N + hu N x pv).

    On a flat face (N along pu x pv) that is pu x pv + hv pu x N + hu N x pv,
    the cross product of p' = p + h N's tangents; the shading normal N stands
    in for the face's, so a smooth mesh stays smooth where the slope is 0;
    s = +-1 turns the tilt to N's side of the uv frame.  Unchanged where the
    face has no uv frame (pu x pv = 0).
    """
    ux, uy, uz, wx, wy, wz = frames[f, 0], frames[f, 1], frames[f, 2], frames[f, 3], frames[f, 4], frames[f, 5]
    cx, cy, cz = uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx
    side = cx * nx + cy * ny + cz * nz
    if side == 0.0:
        return nx, ny, nz
    sign = 1.0 if side > 0.0 else -1.0
    area = np.sqrt(cx * cx + cy * cy + cz * cz)
    bx = area * nx + sign * (hv * (uy * nz - uz * ny) + hu * (ny * wz - nz * wy))
    by = area * ny + sign * (hv * (uz * nx - ux * nz) + hu * (nz * wx - nx * wz))
    bz = area * nz + sign * (hv * (ux * ny - uy * nx) + hu * (nx * wy - ny * wx))
    length = np.sqrt(bx * bx + by * by + bz * bz)
    return bx / length, by / length, bz / length


@kernel
def height_slopes(tex, t, obj, u, v, px, py, pz, scale):
    """scale dh/du, scale dh/dv by central differences half a texel each way.

    A procedural height's "texel" is 1/64 of its finest feature: of the last
    octave (frequency 2^(octaves - 1)) or of a check.
    """
    info, levels = tex[0], tex[2]
    finest = max(info[t, FREQUENCY] * 2.0 ** (info[t, OCTAVES] - 1.0), info[t, SCALE_U], info[t, SCALE_V])
    du = dv = 1.0 / (64.0 * finest)
    if info[t, KIND] == IMAGE:
        base = levels[int(info[t, FIRST_LEVEL])]
        gl = info[t, GL] == 1.0
        du, dv = 1.0 / texel_scale(base[WIDTH], gl), 1.0 / texel_scale(base[HEIGHT], gl)
    h_u1 = sample(tex, t, obj, u + 0.5 * du, v, px, py, pz, 0.0, 0.0, 0.0, 0.0)[0]
    h_u0 = sample(tex, t, obj, u - 0.5 * du, v, px, py, pz, 0.0, 0.0, 0.0, 0.0)[0]
    h_v1 = sample(tex, t, obj, u, v + 0.5 * dv, px, py, pz, 0.0, 0.0, 0.0, 0.0)[0]
    h_v0 = sample(tex, t, obj, u, v - 0.5 * dv, px, py, pz, 0.0, 0.0, 0.0, 0.0)[0]
    return scale * (h_u1 - h_u0) / du, scale * (h_v1 - h_v0) / dv


@kernel
def mapped_normal(nx, ny, nz, frames, f, r, g, b):
    """A tangent-space normal map texel: n = 2 rgb - 1 in the frame (X = dp/du made normal to N, Y = N x X, N)."""
    mx, my, mz = 2.0 * r - 1.0, 2.0 * g - 1.0, 2.0 * b - 1.0
    xx, xy, xz, yx, yy, yz = tangent_frame(nx, ny, nz, frames[f, 0], frames[f, 1], frames[f, 2])
    ax, ay, az = mx * xx + my * yx + mz * nx, mx * xy + my * yy + mz * ny, mx * xz + my * yz + mz * nz
    length = np.sqrt(ax * ax + ay * ay + az * az)
    if not length > NORMAL_FALLBACK:
        return nx, ny, nz
    return ax / length, ay / length, az / length


@inline_kernel
def textured_sample(tex, m, f, obj, u, v, dudx, dvdx, dudy, dvdy, px, py, pz, nx, ny, nz, frames, row):
    """Fill ``row`` (the material's parameters) with its textured values; returns the (bumped) normal.

    The colour texture replaces the colour column(s), the roughness texture
    the roughness (alpha = r^2 for GGX); a bump or normal map bends N.
    """
    slots, bump_scale = tex[5], tex[6]
    slot = slots[m]
    if slot[COLOR] >= 0:
        r, g, b = sample(tex, slot[COLOR], obj, u, v, px, py, pz, dudx, dvdx, dudy, dvdy)
        for column in (slot[COLOR_COLUMN], slot[AMBIENT_COLUMN]):
            if column >= 0:
                row[column], row[column + 1], row[column + 2] = r, g, b
    if slot[ROUGHNESS] >= 0:
        rough = min(max(sample(tex, slot[ROUGHNESS], obj, u, v, px, py, pz, dudx, dvdx, dudy, dvdy)[0], 0.0), 1.0)
        row[slot[ROUGHNESS_COLUMN]] = max(rough * rough, ALPHA_MIN) if slot[ROUGHNESS_SQUARED] else rough
    if slot[BUMP] >= 0:
        hu, hv = height_slopes(tex, slot[BUMP], obj, u, v, px, py, pz, bump_scale[m])
        nx, ny, nz = bumped_normal(nx, ny, nz, frames, f, hu, hv)
    if slot[NORMAL_MAP] >= 0:
        r, g, b = sample(tex, slot[NORMAL_MAP], obj, u, v, px, py, pz, 0.0, 0.0, 0.0, 0.0)
        nx, ny, nz = mapped_normal(nx, ny, nz, frames, f, r, g, b)
    return nx, ny, nz


@inline_kernel
def eye_objects(objects, scratch, obj, eye_points, s, space_from_world):
    """The per-object table a secondary ray's hit is shaded with: ``scratch`` (a copy of ``objects``) with object
    ``obj``'s eye point moved to the ray's origin ``eye_points[s]`` (world) in lighting space.
    """
    x, y, z = eye_points[s, 0], eye_points[s, 1], eye_points[s, 2]
    if objects[obj, IN_WORLD] == 0.0:
        x, y, z = affine(space_from_world, obj, x, y, z, 1.0)
    scratch[obj, EYE_POINT], scratch[obj, EYE_POINT + 1], scratch[obj, EYE_POINT + 2] = x, y, z
    return scratch


@inline_kernel
def _corner_blend(corner_colors, face_slot, f, mode, w0, w1, w2, tr, tg, tb, out, s):
    """out[s] = the flat face colour (mode 0) or the Gouraud blend of its corners (1), times (tr, tg, tb)."""
    q = face_slot[f]
    k0, k1, k2 = (1.0, 0.0, 0.0) if mode == 0 else (w0, w1, w2)
    out[s, 0] = tr * (k0 * corner_colors[q, 0, 0] + k1 * corner_colors[q, 1, 0] + k2 * corner_colors[q, 2, 0])
    out[s, 1] = tg * (k0 * corner_colors[q, 0, 1] + k1 * corner_colors[q, 1, 1] + k2 * corner_colors[q, 2, 1])
    out[s, 2] = tb * (k0 * corner_colors[q, 0, 2] + k1 * corner_colors[q, 1, 2] + k2 * corner_colors[q, 2, 2])


@inline_kernel
def _plain_sample(s, obj, f, mode, m, bary, world_position, faces, normals, face_normals, frames, w_vertex, screen,
                  face_slot, corner_colors, model, params, constant_eye, objects, space_from_world, normal_matrix,
                  light_dirs, light_colors, ambient, out):
    """One untextured sample of a hit: flat (0) copies, Gouraud (1) blends, Phong (2) shades its normal."""
    if mode == 0:
        _corner_blend(corner_colors, face_slot, f, mode, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, out, s)
        return
    w0, w1, w2 = vertex_weights(bary[s, 0], bary[s, 1], bary[s, 2], f, faces, w_vertex, screen)
    if mode == 1:
        _corner_blend(corner_colors, face_slot, f, mode, w0, w1, w2, 1.0, 1.0, 1.0, out, s)
        return
    nx, ny, nz = shading_normal(f, w0, w1, w2, faces, normals, face_normals)
    tx = ty = tz = 0.0
    if frames.shape[0] > 0:
        tx, ty, tz = frames[f, 0], frames[f, 1], frames[f, 2]
    out[s, 0], out[s, 1], out[s, 2] = shade_point(
        world_position[s, 0], world_position[s, 1], world_position[s, 2], nx, ny, nz, tx, ty, tz, obj, model, m,
        params[m], constant_eye, objects, space_from_world, normal_matrix, light_dirs, light_colors, ambient)


@loop_kernel
def shade_samples(object_id, prim_id, bary, world_position, eye_points, scratch_objects, object_mode, face_offset,
                  faces, normals, face_normals, frames, w_vertex, screen, face_slot, corner_colors, background, model,
                  params, constant_eye, objects, space_from_world, normal_matrix, light_dirs, light_colors, ambient,
                  out):
    """Colour of every sample of an untextured scene in one pass: background, flat, Gouraud or Phong.

    Phong (mode 2) interpolates the normal and shades the sample; flat (0)
    copies and Gouraud (1) blends the precomputed ``corner_colors[face_slot[f]]``
    (3 corners, rgb; a flat face stores its colour thrice).  ``frames`` (F, 6)
    holds dp/du, dp/dv per face where some material is anisotropic, else
    (0, 6).  A scene without textures compiles none of the texture code.
    ``eye_points`` (n, 3) are the origins of secondary rays (their eyes), or
    None for camera samples (a specialisation without the eye code); flat
    and Gouraud colours stay the camera's.  ``scratch_objects`` is a copy of
    ``objects`` the eye code may overwrite.
    """
    for s in range(object_id.shape[0]):
        obj = object_id[s]
        if obj < 0:
            out[s, 0], out[s, 1], out[s, 2] = background[0], background[1], background[2]
            continue
        objs = objects
        if eye_points is not None:  # pruned at compile time for camera samples (None)
            objs = eye_objects(objects, scratch_objects, obj, eye_points, s, space_from_world)
        _plain_sample(s, obj, face_offset[obj] + prim_id[s], object_mode[obj], int(objects[obj, MATERIAL]), bary,
                      world_position, faces, normals, face_normals, frames, w_vertex, screen, face_slot,
                      corner_colors, model, params, constant_eye, objs, space_from_world, normal_matrix,
                      light_dirs, light_colors, ambient, out)


@loop_kernel
def shade_textured_samples(object_id, prim_id, bary, world_position, eye_points, scratch_objects, scratch,
                           bary_derivatives, object_mode,
                           face_offset,
                           faces, normals, face_normals, frames, uvs, w_vertex, screen, footprint, face_slot,
                           corner_colors, background, model, params, constant_eye, objects, space_from_world,
                           normal_matrix, light_dirs, light_colors, ambient, tex, out):
    """:func:`shade_samples` for a scene with textures; a textured material's samples look their textures up.

    The colour texture multiplies flat and Gouraud colours (shaded with the
    colour set to 1); under Phong shading the material's row is copied to a
    scratch row and its textured columns filled per sample.  ``tex`` is
    :meth:`TextureTable.args`; ``frames`` also serves bump and normal maps.
    ``scratch`` (ROW_WIDTH,) holds a textured material row.
    """
    slots = tex[5]
    for s in range(object_id.shape[0]):
        obj = object_id[s]
        if obj < 0:
            out[s, 0], out[s, 1], out[s, 2] = background[0], background[1], background[2]
            continue
        objs = objects
        if eye_points is not None:  # pruned at compile time for camera samples (None)
            objs = eye_objects(objects, scratch_objects, obj, eye_points, s, space_from_world)
        f = face_offset[obj] + prim_id[s]
        mode = object_mode[obj]
        m = int(objects[obj, MATERIAL])
        w0, w1, w2 = vertex_weights(bary[s, 0], bary[s, 1], bary[s, 2], f, faces, w_vertex, screen)
        px, py, pz = world_position[s, 0], world_position[s, 1], world_position[s, 2]
        if mode != 2:  # only a colour texture acts here (the others need per-sample normals)
            tr = tg = tb = 1.0
            if slots[m, COLOR] >= 0:
                u, v, dudx, dvdx, dudy, dvdy = sample_uv(f, w0, w1, w2, bary[s, 0], bary[s, 1], bary[s, 2], faces,
                                                         uvs, w_vertex, screen, bary_derivatives, s, footprint)
                tr, tg, tb = sample(tex, slots[m, COLOR], obj, u, v, px, py, pz, dudx, dvdx, dudy, dvdy)
            _corner_blend(corner_colors, face_slot, f, mode, w0, w1, w2, tr, tg, tb, out, s)
            continue
        nx, ny, nz = shading_normal(f, w0, w1, w2, faces, normals, face_normals)
        tx = ty = tz = 0.0
        if frames.shape[0] > 0:
            tx, ty, tz = frames[f, 0], frames[f, 1], frames[f, 2]
        row = params[m]
        if slots[m, COLOR] >= 0 or slots[m, ROUGHNESS] >= 0 or slots[m, BUMP] >= 0 or slots[m, NORMAL_MAP] >= 0:
            u, v, dudx, dvdx, dudy, dvdy = sample_uv(f, w0, w1, w2, bary[s, 0], bary[s, 1], bary[s, 2], faces, uvs,
                                                     w_vertex, screen, bary_derivatives, s, footprint)
            for c in range(params.shape[1]):  # element by element: a slice copy needs numba's NRT
                scratch[c] = params[m, c]
            nx, ny, nz = textured_sample(tex, m, f, obj, u, v, dudx, dvdx, dudy, dvdy, px, py, pz, nx, ny, nz,
                                         frames, scratch)
            row = scratch
        # One call site of the inlined dispatch in this kernel: inlining the overload twice into one function
        # mis-scopes its variables (numba's NumbaIRAssumptionWarning), so plain samples come through here too.
        out[s, 0], out[s, 1], out[s, 2] = shade_point(px, py, pz, nx, ny, nz, tx, ty, tz, obj, model, m, row,
                                                      constant_eye, objs, space_from_world, normal_matrix,
                                                      light_dirs, light_colors, ambient)


@kernel
def mark_faces(object_id, prim_id, object_mode, face_offset, mode, marked):
    """marked[f] = True for every face of a ``mode`` object that some sample sees."""
    for s in range(object_id.shape[0]):
        obj = object_id[s]
        if obj >= 0 and object_mode[obj] == mode:
            marked[face_offset[obj] + prim_id[s]] = True


@kernel
def attribute_weight_rows(lo, hi, bary, face, faces, w_vertex, screen, out):
    """``vertex_weights`` for samples ``lo..hi - 1``: (n, 3) barycentrics -> (n, 3) attribute weights."""
    for s in range(lo, hi):
        out[s, 0], out[s, 1], out[s, 2] = vertex_weights(bary[s, 0], bary[s, 1], bary[s, 2], face[s], faces,
                                                         w_vertex, screen)


@kernel
def interpolate_rows(lo, hi, values, faces, face, weights, out):
    """out[s] = sum_i weights[s, i] * values[faces[face[s], i]] for samples ``lo..hi - 1``."""
    for s in range(lo, hi):
        f = face[s]
        for c in range(values.shape[1]):
            acc = 0.0
            for i in range(3):
                acc += weights[s, i] * values[faces[f, i], c]
            out[s, c] = acc


@inline_kernel
def sample_normal(f, flat, b0, b1, b2, faces, normals, face_normals, w_vertex, screen):
    """The normal a sample of face f is shaded with: the face normal under flat shading, else the interpolated
    vertex normal at the attribute weights of barycentrics (b0, b1, b2)."""
    if flat:
        return face_normals[f, 0], face_normals[f, 1], face_normals[f, 2]
    w0, w1, w2 = vertex_weights(b0, b1, b2, f, faces, w_vertex, screen)
    return shading_normal(f, w0, w1, w2, faces, normals, face_normals)


@kernel
def normal_rows(face, bary, flat, faces, normals, face_normals, w_vertex, screen, out):
    """:func:`sample_normal` of (n,) hits (faces, (n, 3) barycentrics, flat or not) into ``out`` (n, 3)."""
    for s in range(face.shape[0]):
        out[s, 0], out[s, 1], out[s, 2] = sample_normal(face[s], flat[s], bary[s, 0], bary[s, 1], bary[s, 2], faces,
                                                        normals, face_normals, w_vertex, screen)
