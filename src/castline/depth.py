"""Screen-space depth, the quantity both z-buffers store.

``z_screen = MAXINT * z_ndc``; ``depth = "int"`` stores ``floor(z_screen)`` as
int32 (a choice: the note casts to int, and floor equals truncation on
[0, MAXINT]); ``depth = "float"`` stores float32(z_screen).  A sample is
visible only where ``z_screen < MAXINT`` (the buffer's initial value), which
is also what removes geometry beyond a pinhole camera's far plane.
"""

import numpy as np

from castline.camera import MAXINT


def screen_depth(camera, points):
    """Screen z of world points: (n, 3) -> (n,) float64."""
    m = camera.screen_from_world.matrix
    return (points @ m[2, :3] + m[2, 3]) / (points @ m[3, :3] + m[3, 3])


def to_depth_format(z, depth):
    """Screen z (float64, inf on a miss) -> the z-buffer format: (n,) int32 or float32."""
    z = np.minimum(z, MAXINT)
    if depth == "int":
        return np.floor(z).astype(np.int32)
    return z.astype(np.float32)
