"""The vertex stage: world -> clip space, frustum and back-face culling, homogeneous clipping.

Clip space is ``ndc_from_world`` before the divide.  A point is in front of
the near plane exactly when ``z_clip >= 0`` (both projections, see camera.py),
which also implies ``w > 0``: clipping there first means nothing behind the
eye is ever divided, so nothing wraps around.  Triangles are also clipped to
a guard band ``|x|, |y| <= GUARD w`` so fixed-point screen coordinates stay
far inside int64 range; the guard band lies far outside the viewport and
never changes coverage.
"""

from dataclasses import field

import numpy as np

from castline import _core
from castline.records import record
from castline.threads import thread_count
from castline.world import dropped_faces

# Guard band: 2**20 pixels in screen space (fixed-point products stay < 2**62).
GUARD_PIXELS = 2.0**20


@record
class ScreenTriangles:
    """Triangles ready for traversal, in submission order.

    Attributes
    ----------
    xy : (T, 3, 2) float64
        Screen positions of the (possibly clipped) corners.
    z : (T, 3) float64
        Screen z of the corners (affine in screen space).
    inv_w : (T, 3) float64
        1 / clip w of the corners, for perspective-correct weights.
    clip_slot : (T,) int64
        -1 for an unclipped triangle (its corners are the source's), else an
        index into ``clip_bary``.
    clip_bary : (C, 3, 3) float64
        Barycentrics of each corner of a clipped piece in its source triangle.
    face : (T,) int64
        Global source face.  Culled back faces and faces without area are
        never here (``world.dropped_faces``); the others are drawn whichever
        way they wind on screen.
    culled : dict of str -> int
        Faces the vertex stage removed, by test: ``no area``, ``back-face``
        (closed objects), ``view frustum`` (all corners beyond one plane).
    """

    xy: np.ndarray
    z: np.ndarray
    inv_w: np.ndarray
    clip_slot: np.ndarray
    clip_bary: np.ndarray
    face: np.ndarray
    culled: dict = field(default_factory=dict, compare=False)


def clip_planes(guard_x, guard_y):
    """Plane rows p with ``p . (x, y, z, w) >= 0`` inside: near, then the guard band."""
    return np.array([[0, 0, 1, 0], [-1, 0, 0, guard_x], [1, 0, 0, guard_x],
                     [0, -1, 0, guard_y], [0, 1, 0, guard_y]], dtype=np.float64)


def clip_polygon(points, bary, planes):
    """Sutherland-Hodgman in homogeneous space.

    Each crossing edge is intersected with its endpoints in a canonical
    (lexicographic) order, so the edge AB of one triangle and BA of its
    neighbour give bit-identical vertices: no cracks along clipped edges.

    Parameters
    ----------
    points : list of (4,) float64
    bary : list of (3,) float64
    planes : (p, 4) float64

    Returns
    -------
    points, bary : lists, possibly empty
    """
    for plane in planes:
        if not points:
            break
        out_p, out_b = [], []
        d = [float(plane @ p) for p in points]
        for k in range(len(points)):
            a, b = k, (k + 1) % len(points)
            if d[a] >= 0:
                out_p.append(points[a])
                out_b.append(bary[a])
            if (d[a] >= 0) != (d[b] >= 0):
                lo, hi = (a, b) if tuple(points[a]) < tuple(points[b]) else (b, a)
                t = d[lo] / (d[lo] - d[hi])
                out_p.append(points[lo] + t * (points[hi] - points[lo]))
                out_b.append(bary[lo] + t * (bary[hi] - bary[lo]))
        points, bary = out_p, out_b
    return points, bary


def vertex_stage(world, camera, closed):
    """Project, cull and clip every face of ``world``.

    Parameters
    ----------
    world : WorldMesh
    camera : CameraModel
    closed : (O,) bool
        Objects declared closed (their back faces are culled).

    Returns
    -------
    ScreenTriangles
        In submission order (by source face; a clipped face's pieces in a row).
    """
    screen = camera.screen_from_ndc.matrix
    guard_x = GUARD_PIXELS * 2.0 / camera.width
    guard_y = GUARD_PIXELS * 2.0 / camera.height
    # The side planes sit 2 pixels outside the viewport: sub-pixel samples may lie past its border.
    side_x, side_y = 1.0 + 4.0 / camera.width, 1.0 + 4.0 / camera.height
    n_vertices = len(world.positions)
    clip, vertex_xy = np.empty((n_vertices, 4)), np.empty((n_vertices, 2))
    vertex_z, outcode = np.empty(n_vertices), np.empty(n_vertices, np.uint8)
    threads = thread_count()
    _core.project_vertices(world.positions, camera.ndc_from_world.matrix, screen, side_x, side_y, guard_x, guard_y,
                           camera.projection == "pinhole", clip, vertex_xy, vertex_z, outcode, threads)
    status = np.empty(len(world.faces), np.int8)
    dropped = dropped_faces(world, camera, closed)
    _core.classify_faces(world.faces, outcode, dropped, status, threads)
    no_area = int(world.degenerate.sum())
    culled = {"no area": no_area, "back-face": int(dropped.sum()) - no_area,
              "view frustum": int(((status == 0) & ~dropped).sum())}
    planes = clip_planes(guard_x, guard_y)
    pieces = {}
    for f in np.flatnonzero(status < 0):  # few faces: a plain loop is clear and cheap
        points, bary = clip_polygon(list(clip[world.faces[f]]), list(np.eye(3)), planes)
        # fan triangulation keeps the winding
        pieces[f] = [([points[0], points[k], points[k + 1]], [bary[0], bary[k], bary[k + 1]])
                     for k in range(1, len(points) - 1)]
    count = (status == 1).astype(np.int64)
    for f, triangles in pieces.items():
        count[f] = len(triangles)
    slot = np.cumsum(count) - count
    total = int(count.sum())
    xy, z, inv_w = np.empty((total, 3, 2)), np.empty((total, 3)), np.empty((total, 3))
    face, clip_slot = np.empty(total, np.int64), np.empty(total, np.int64)
    _core.emit_faces(world.faces, clip, vertex_xy, vertex_z, status, slot, xy, z, inv_w, face, clip_slot, threads)
    clip_bary = []
    for f, triangles in pieces.items():
        for k, (points, bary) in enumerate(triangles):
            t = slot[f] + k
            _core.project_clip_points(np.array(points), screen, xy[t], z[t], inv_w[t])
            face[t] = f
            clip_slot[t] = len(clip_bary)
            clip_bary.append(bary)
    return ScreenTriangles(xy=xy, z=z, inv_w=inv_w, clip_slot=clip_slot,
                           clip_bary=np.array(clip_bary, dtype=np.float64).reshape(-1, 3, 3), face=face, culled=culled)
