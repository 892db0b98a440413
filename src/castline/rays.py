"""The ray of a screen point, from the inverted camera matrices: shared by ray generation and background lookups."""

import numpy as np

from castline._numba import inline_kernel
from castline.camera import MAXINT

# Rays aim from their near-plane point (z_ndc = 0) at their point at z_ndc = 1/2.
AIM_DEPTH = MAXINT / 2.0


@inline_kernel
def screen_ray(x, y, m, z_far):
    """The ray through screen (x, y): its preimage at z = 0 (near plane) and the unit direction towards z = ``z_far``.

    ``m`` is ``world_from_screen`` (4, 4).  Returns (ox, oy, oz, dx, dy, dz) in world space.
    """
    w0 = m[3, 0] * x + m[3, 1] * y + m[3, 3]
    w1 = w0 + m[3, 2] * z_far
    bx = m[0, 0] * x + m[0, 1] * y + m[0, 3]
    by = m[1, 0] * x + m[1, 1] * y + m[1, 3]
    bz = m[2, 0] * x + m[2, 1] * y + m[2, 3]
    ox, oy, oz = bx / w0, by / w0, bz / w0
    dx = (bx + m[0, 2] * z_far) / w1 - ox
    dy = (by + m[1, 2] * z_far) / w1 - oy
    dz = (bz + m[2, 2] * z_far) / w1 - oz
    length = np.sqrt(dx * dx + dy * dy + dz * dz)
    return ox, oy, oz, dx / length, dy / length, dz / length
