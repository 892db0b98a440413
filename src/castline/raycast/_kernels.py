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


@loop_kernel
def rebuild_hits(geom_id, prim_id, u, v, face_offset, faces, vertices, screen_from_world, maxint,
                 int_depth, object_id, prim_out, bary, world_position, z_float, z_int):
    """Barycentrics, float64 hit points and screen depth from Embree's (geomID, primID, u, v).

    A hit whose screen z is not below ``maxint`` (beyond the far plane) becomes a miss; with a
    float z-buffer the test is in float32, exactly as the rasterizer's.
    """
    m = screen_from_world
    for s in range(geom_id.shape[0]):
        g = geom_id[s]
        if g >= 0:
            f = face_offset[g] + prim_id[s]
            b1 = np.float64(u[s])
            b2 = np.float64(v[s])
            b0 = 1.0 - b1 - b2
            px = b0 * vertices[faces[f, 0], 0] + b1 * vertices[faces[f, 1], 0] + b2 * vertices[faces[f, 2], 0]
            py = b0 * vertices[faces[f, 0], 1] + b1 * vertices[faces[f, 1], 1] + b2 * vertices[faces[f, 2], 1]
            pz = b0 * vertices[faces[f, 0], 2] + b1 * vertices[faces[f, 1], 2] + b2 * vertices[faces[f, 2], 2]
            zs = (m[2, 0] * px + m[2, 1] * py + m[2, 2] * pz + m[2, 3]) / \
                 (m[3, 0] * px + m[3, 1] * py + m[3, 2] * pz + m[3, 3])
            # visible only below MAXINT in the buffer's own format (float32 rounds z up to MAXINT near it)
            if (zs < maxint) if int_depth else (np.float32(zs) < np.float32(maxint)):
                object_id[s] = g
                prim_out[s] = prim_id[s]
                bary[s, 0], bary[s, 1], bary[s, 2] = b0, b1, b2
                world_position[s, 0], world_position[s, 1], world_position[s, 2] = px, py, pz
                if int_depth:
                    z_int[s] = np.int32(np.floor(zs))
                else:
                    z_float[s] = np.float32(zs)
                continue
        object_id[s] = -1
        prim_out[s] = -1
        bary[s, 0] = bary[s, 1] = bary[s, 2] = 0.0
        world_position[s, 0] = world_position[s, 1] = world_position[s, 2] = 0.0
        if int_depth:
            z_int[s] = maxint
        else:
            z_float[s] = np.float32(maxint)
