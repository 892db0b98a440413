"""numba kernels of the ray caster: ray generation and hit reconstruction.

Serial and ``nogil``: each runs inside one of the Python worker threads that
also call Embree, so a chunk of rays is generated, traced and rebuilt on one
core while the other core works on the next chunk.
"""

import numpy as np

from castline._numba import inline_kernel, loop_kernel
from castline.rays import screen_ray
from castline.sampling import sample_position


@inline_kernel
def _ray(x, y, m, z_far, frame, origins, directions, row):
    """Write the ray through screen (x, y) (:func:`castline.rays.screen_ray`), its origin relative to ``frame`` (3,)."""
    ox, oy, oz, dx, dy, dz = screen_ray(x, y, m, z_far)
    origins[row, 0], origins[row, 1], origins[row, 2] = ox - frame[0], oy - frame[1], oz - frame[2]
    directions[row, 0], directions[row, 1], directions[row, 2] = dx, dy, dz


@loop_kernel
def generate_rays(positions, world_from_screen, z_far, frame, origins, directions):
    """Rays through (n, 2) screen positions into (n, 3) origins (relative to ``frame``) and unit directions."""
    for s in range(positions.shape[0]):
        _ray(positions[s, 0], positions[s, 1], world_from_screen, z_far, frame, origins, directions, s)


@loop_kernel
def generate_pattern_rays(lo, width, height, offsets, jitter_first, jitter_count, seed, world_from_screen, z_far,
                          frame, origins, directions):
    """Rays of samples ``lo, lo + 1, ...`` ordered (k, row, col): sample k of pixel (i, j) (``sample_position``)."""
    for r in range(origins.shape[0]):
        x, y = sample_position(lo + r, width, height, offsets, jitter_first, jitter_count, seed)
        _ray(x, y, world_from_screen, z_far, frame, origins, directions, r)


@inline_kernel
def refined_barycentrics(ox, oy, oz, dx, dy, dz, vertices, faces, f, frame, b1, b2):
    """The float64 ray's barycentrics on face ``f``, for Embree's float32 (b1, b2) of the same hit.

    Embree sees float32 corners relative to the camera, rounded by 2^-24 x their distance, and returns
    float32 u, v: 3e5 units away through a 0.001-degree view that is half a pixel, and on a face 1e7 px
    across u, v alone move the shaded point visibly (``castline stress`` cases fov-1e-3, huge-1e7px).
    Moller-Trumbore in float64 on the world corners, clamped to the face (the ray may pass just outside
    it in float64); Embree's values stand where the ray is parallel to it.  Edges are differences of
    world corners (exact to their own size); only the corner-to-origin vector goes through ``frame``.
    """
    i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
    ax, ay, az = vertices[i0, 0], vertices[i0, 1], vertices[i0, 2]
    e1x, e1y, e1z = vertices[i1, 0] - ax, vertices[i1, 1] - ay, vertices[i1, 2] - az
    e2x, e2y, e2z = vertices[i2, 0] - ax, vertices[i2, 1] - ay, vertices[i2, 2] - az
    px, py, pz = dy * e2z - dz * e2y, dz * e2x - dx * e2z, dx * e2y - dy * e2x
    det = e1x * px + e1y * py + e1z * pz
    if det == 0.0:
        return b1, b2
    inverse = 1.0 / det
    sx, sy, sz = ox - (ax - frame[0]), oy - (ay - frame[1]), oz - (az - frame[2])  # corner 0 to the origin
    qx, qy, qz = sy * e1z - sz * e1y, sz * e1x - sx * e1z, sx * e1y - sy * e1x
    r1 = max((sx * px + sy * py + sz * pz) * inverse, 0.0)
    r2 = max((dx * qx + dy * qy + dz * qz) * inverse, 0.0)
    total = r1 + r2
    if total <= 1.0:
        return r1, r2
    if total <= 1e300:
        return r1 / total, r2 / total
    return b1, b2  # inf or nan: a ray (nearly) parallel to the face


@inline_kernel
def rebuild_hit(s, g, prim, u, v, ox, oy, oz, dx, dy, dz, frame, face_offset, faces, vertices, m, maxint, int_depth,
                object_id, prim_out, bary, world_position, z_float, z_int):
    """Row ``s`` of the outputs from Embree's hit (geomID ``g``, primID, u, v) of the float64 ray (o, d).

    ``o`` is relative to ``frame``; the barycentrics are the float64 ray's (:func:`refined_barycentrics`),
    not Embree's u, v.  A hit whose screen z (``m`` = screen_from_world) is not below ``maxint`` (beyond the
    far plane) becomes a miss; with a float z-buffer the test is in float32, exactly as the rasterizer's.
    """
    if g >= 0:
        f = face_offset[g] + prim
        b1, b2 = refined_barycentrics(ox, oy, oz, dx, dy, dz, vertices, faces, f, frame, np.float64(u), np.float64(v))
        b0 = 1.0 - b1 - b2
        px = b0 * vertices[faces[f, 0], 0] + b1 * vertices[faces[f, 1], 0] + b2 * vertices[faces[f, 2], 0]
        py = b0 * vertices[faces[f, 0], 1] + b1 * vertices[faces[f, 1], 1] + b2 * vertices[faces[f, 2], 1]
        pz = b0 * vertices[faces[f, 0], 2] + b1 * vertices[faces[f, 1], 2] + b2 * vertices[faces[f, 2], 2]
        zs = (m[2, 0] * px + m[2, 1] * py + m[2, 2] * pz + m[2, 3]) / \
             (m[3, 0] * px + m[3, 1] * py + m[3, 2] * pz + m[3, 3])
        # visible only below MAXINT in the buffer's own format (float32 rounds z up to MAXINT near it)
        if (zs < maxint) if int_depth else (np.float32(zs) < np.float32(maxint)):
            object_id[s] = g
            prim_out[s] = prim
            bary[s, 0], bary[s, 1], bary[s, 2] = b0, b1, b2
            world_position[s, 0], world_position[s, 1], world_position[s, 2] = px, py, pz
            if int_depth:
                z_int[s] = np.int32(np.floor(zs))
            else:
                z_float[s] = np.float32(zs)
            return
    object_id[s] = -1
    prim_out[s] = -1
    bary[s, 0] = bary[s, 1] = bary[s, 2] = 0.0
    world_position[s, 0] = world_position[s, 1] = world_position[s, 2] = 0.0
    if int_depth:
        z_int[s] = maxint
    else:
        z_float[s] = np.float32(maxint)


@loop_kernel
def rebuild_hits(geom_id, prim_id, u, v, origins, directions, frame, face_offset, faces, vertices, screen_from_world,
                 maxint, int_depth, object_id, prim_out, bary, world_position, z_float, z_int):
    """:func:`rebuild_hit` for every row: Embree's hits of the float64 rays ``origins``, ``directions`` (n, 3)."""
    for s in range(geom_id.shape[0]):
        rebuild_hit(s, geom_id[s], prim_id[s], u[s], v[s], origins[s, 0], origins[s, 1], origins[s, 2],
                    directions[s, 0], directions[s, 1], directions[s, 2], frame, face_offset, faces, vertices,
                    screen_from_world, maxint, int_depth, object_id, prim_out, bary, world_position, z_float, z_int)
