"""Lines: the note's integer midpoint algorithm, and wireframes through the depth buffer.

Lines are drawn on the pixel grid of sample 0; a line pixel is written where
its screen z, less a small offset, passes the depth buffer's test.  Over a
shaded model this removes hidden lines: back edges lie behind the front
surface by more than the offset.
"""

import numpy as np

from castline._numba import kernel
from castline.camera import MAXINT
from castline.sampling import pixel_centre_offset


@kernel
def midpoint_line(x0, y0, x1, y1, out):
    """Pixels of the integer line (x0, y0)-(x1, y1), endpoints included, into ``out``.

    Works in all octants: steep lines swap the roles of x and y, and lines are
    walked from the smaller major coordinate.  The decision variable is the
    doubled signed distance of the midpoint; integers only.

    Returns
    -------
    int
        Number of pixels written to ``out`` ((n, 2) int64, columns x, y).
    """
    steep = abs(y1 - y0) > abs(x1 - x0)
    if steep:
        x0, y0, x1, y1 = y0, x0, y1, x1
    if x0 > x1:
        x0, y0, x1, y1 = x1, y1, x0, y0
    dx = x1 - x0
    dy = abs(y1 - y0)
    step = 1 if y1 >= y0 else -1
    d = 2 * dy - dx  # 2 * (distance of the first midpoint), scaled by dx
    y = y0
    for k in range(dx + 1):
        x = x0 + k
        if steep:
            out[k, 0], out[k, 1] = y, x
        else:
            out[k, 0], out[k, 1] = x, y
        if d > 0:
            y += step
            d -= 2 * dx
        d += 2 * dy
    return dx + 1


@kernel
def clip_segment(x0, y0, x1, y1, xmax, ymax):
    """Liang-Barsky: the part of a segment inside [-1, xmax] x [-1, ymax], or t0 > t1 if none."""
    t0, t1 = 0.0, 1.0
    dx, dy = x1 - x0, y1 - y0
    for p, q in ((-dx, x0 + 1.0), (dx, xmax - x0), (-dy, y0 + 1.0), (dy, ymax - y0)):
        if p == 0.0:
            if q < 0.0:
                return 1.0, 0.0
        elif p < 0.0:
            t0 = max(t0, q / p)
        else:
            t1 = min(t1, q / p)
    return t0, t1


@kernel
def draw_wire(segments, z, depth, offset, color, image):
    """Draw screen segments (m, 2, 2) with screen z (m, 2) through ``depth`` (h, w)."""
    height, width = depth.shape
    buffer = np.empty((2 * (height + width) + 8, 2), np.int64)
    for m in range(segments.shape[0]):
        ax, ay = segments[m, 0, 0], segments[m, 0, 1]
        bx, by = segments[m, 1, 0], segments[m, 1, 1]
        t0, t1 = clip_segment(ax, ay, bx, by, float(width), float(height))
        if t0 > t1:
            continue
        # the visible piece; screen z is affine along a screen line
        x0, y0 = ax + t0 * (bx - ax), ay + t0 * (by - ay)
        x1, y1 = ax + t1 * (bx - ax), ay + t1 * (by - ay)
        z0 = z[m, 0] + t0 * (z[m, 1] - z[m, 0])
        z1 = z[m, 0] + t1 * (z[m, 1] - z[m, 0])
        n = midpoint_line(np.int64(round(x0)), np.int64(round(y0)), np.int64(round(x1)), np.int64(round(y1)),
                          buffer)
        major_x = abs(x1 - x0) >= abs(y1 - y0)
        span = (x1 - x0) if major_x else (y1 - y0)
        for k in range(n):
            x, y = buffer[k, 0], buffer[k, 1]
            if 0 <= x < width and 0 <= y < height:
                t = 0.0 if span == 0.0 else min(max(((x - x0) if major_x else (y - y0)) / span, 0.0), 1.0)
                if z0 + t * (z1 - z0) - offset < depth[y, x]:
                    image[y, x, 0], image[y, x, 1], image[y, x, 2] = color[0], color[1], color[2]


def draw_wireframe(image, tris, depth, camera, *, offset, color):
    """Overlay the edges of screen triangles onto ``image`` in place.

    Parameters
    ----------
    image : (h, w, 3) float32
    tris : ScreenTriangles
        Culled back faces are not in it, so their edges are not drawn.
    depth : (h, w) float64
        Screen z of sample 0 per pixel (MAXINT where empty).
    offset : float
        Depth offset as a fraction of MAXINT.
    color : (3,) float
    """
    corners = tris.xy - pixel_centre_offset(camera.pixel_center)  # pixel i is sampled at i + offset
    zs = tris.z
    segments = np.concatenate([corners[:, [0, 1]], corners[:, [1, 2]], corners[:, [2, 0]]])
    z = np.concatenate([zs[:, [0, 1]], zs[:, [1, 2]], zs[:, [2, 0]]])
    draw_wire(np.ascontiguousarray(segments), np.ascontiguousarray(z), np.ascontiguousarray(depth, np.float64),
              offset * MAXINT, np.asarray(color, np.float64), image)
