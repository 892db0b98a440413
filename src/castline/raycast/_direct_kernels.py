"""numba kernels of the direct Embree path: generate, intersect and rebuild in one pass, no Python per ray.

Imported only where :data:`castline.raycast.embree_direct.LIBRARY` loaded.
The rays are the float32 rays of the embreex path, bit for bit (the same
float64 arithmetic of :func:`castline.rays.screen_ray`, then rounded), so
both paths give the same ids.
"""

import numpy as np

from castline._numba import loop_kernel
from castline.raycast._kernels import rebuild_hit
from castline.raycast.embree_direct import SCRATCH_WORDS, intersect_one
from castline.rays import screen_ray
from castline.sampling import sample_position


def work_arrays(n):
    """Scratch arrays for n rays: geomID, primID (int32), u, v (float32), and the ray-hit record (uint32)."""
    return (np.empty(n, np.int32), np.empty(n, np.int32), np.empty(n, np.float32), np.empty(n, np.float32),
            np.empty(SCRATCH_WORDS, np.uint32))


@loop_kernel
def trace_pattern(lo, width, height, offsets, jitter_first, jitter_count, seed, world_from_screen, z_far, frame,
                  scene, face_offset, faces, vertices, screen_from_world, maxint, int_depth, scratch, object_id,
                  prim_out, bary, world_position, z_float, z_int):
    """Samples ``lo, lo + 1, ...`` (ordered (k, row, col)) traced through Embree scene ``scene``: the outputs' rows.

    Origins are relative to ``frame`` (the scene's origin), as its vertices.  Each ray is generated,
    intersected and its hit rebuilt (:func:`rebuild_hit`) in turn, the float64 ray still at hand;
    ``scratch`` is the (SCRATCH_WORDS,) uint32 ray-hit record.
    """
    for r in range(object_id.shape[0]):
        x, y = sample_position(lo + r, width, height, offsets, jitter_first, jitter_count, seed)
        ox, oy, oz, dx, dy, dz = screen_ray(x, y, world_from_screen, z_far)
        ox, oy, oz = ox - frame[0], oy - frame[1], oz - frame[2]
        g, prim, u, v = intersect_one(scene, scratch, np.float32(ox), np.float32(oy), np.float32(oz),
                                      np.float32(dx), np.float32(dy), np.float32(dz))
        rebuild_hit(r, g, prim, u, v, ox, oy, oz, dx, dy, dz, frame, face_offset, faces, vertices, screen_from_world,
                    maxint, int_depth, object_id, prim_out, bary, world_position, z_float, z_int)


@loop_kernel
def intersect_rows(scene, origins, directions, geom_id, prim_id, u, v, scratch):
    """First hits of (n, 3) float32 rays (origins relative to the scene's origin): embreex ``run``'s outputs.

    ``scratch`` is a (SCRATCH_WORDS,) uint32 array for the ray-hit record.
    """
    for r in range(origins.shape[0]):
        geom_id[r], prim_id[r], u[r], v[r] = intersect_one(scene, scratch, origins[r, 0], origins[r, 1],
                                                           origins[r, 2], directions[r, 0], directions[r, 1],
                                                           directions[r, 2])
