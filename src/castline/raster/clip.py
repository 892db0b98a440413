"""The vertex stage: world -> clip space, frustum and back-face culling, homogeneous clipping.

Clip space is ``ndc_from_world`` before the divide.  A point is in front of
the near plane exactly when ``z_clip >= 0`` (both projections, see camera.py),
which also implies ``w > 0``: clipping there first means nothing behind the
eye is ever divided, so nothing wraps around.  Triangles are also clipped to
a guard band ``|x|, |y| <= GUARD w`` so fixed-point screen coordinates stay
far inside int64 range; the guard band lies far outside the viewport and
never changes coverage.
"""

from dataclasses import dataclass

import numpy as np

# Guard band: 2**20 pixels in screen space (fixed-point products stay < 2**62).
GUARD_PIXELS = 2.0**20


@dataclass(frozen=True)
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
    corner_bary : (T, 3, 3) float64
        Barycentrics of each corner in its source triangle (identity when unclipped).
    face : (T,) int64
        Global source face.
    cull : (T,) bool
        Drop the triangle when it faces away (closed objects only).
    """

    xy: np.ndarray
    z: np.ndarray
    inv_w: np.ndarray
    corner_bary: np.ndarray
    face: np.ndarray
    cull: np.ndarray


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
        Objects declared closed (back-face culling allowed).

    Returns
    -------
    ScreenTriangles
    """
    ndc_from_world = camera.ndc_from_world.matrix
    screen = camera.screen_from_ndc.matrix
    clip = world.positions @ ndc_from_world[:, :3].T + ndc_from_world[:, 3]      # (V, 4)
    corners = clip[world.faces]                                                  # (F, 3, 4)
    x, y, z, w = (corners[..., c] for c in range(4))
    far_beyond = z > w if camera.projection == "pinhole" else np.zeros_like(z, bool)
    # Frustum culling: drop a face only when all three corners are beyond the same plane.  The
    # side planes sit 2 pixels outside the viewport: sub-pixel samples may lie past its border.
    mx, my = 1.0 + 4.0 / camera.width, 1.0 + 4.0 / camera.height
    outside = ((x > mx * w).all(1) | (x < -mx * w).all(1) | (y > my * w).all(1) | (y < -my * w).all(1)
               | (z < 0).all(1) | far_beyond.all(1))
    guard_x = GUARD_PIXELS * 2.0 / camera.width
    guard_y = GUARD_PIXELS * 2.0 / camera.height
    needs_clip = ~outside & ((z < 0).any(1) | (np.abs(x) > guard_x * w).any(1) | (np.abs(y) > guard_y * w).any(1))
    keep = np.flatnonzero(~outside & ~needs_clip)

    pieces_clip, pieces_bary, pieces_face = [corners[keep]], [np.broadcast_to(np.eye(3), (len(keep), 3, 3))], [keep]
    planes = clip_planes(guard_x, guard_y)
    for f in np.flatnonzero(needs_clip):  # few faces: a plain loop is clear and cheap
        points, bary = clip_polygon(list(corners[f]), list(np.eye(3)), planes)
        for k in range(1, len(points) - 1):  # fan triangulation keeps the winding
            pieces_clip.append(np.array([[points[0], points[k], points[k + 1]]]))
            pieces_bary.append(np.array([[bary[0], bary[k], bary[k + 1]]]))
            pieces_face.append(np.array([f]))
    tri_clip = np.concatenate(pieces_clip)
    tri_bary = np.concatenate(pieces_bary)
    tri_face = np.concatenate(pieces_face).astype(np.int64)
    order = np.argsort(tri_face, kind="stable")  # submission order: by source face
    tri_clip, tri_bary, tri_face = tri_clip[order], tri_bary[order], tri_face[order]
    inv_w = 1.0 / tri_clip[..., 3]
    ndc = tri_clip[..., :3] * inv_w[..., None]
    xy = np.stack([screen[0, 0] * ndc[..., 0] + screen[0, 3], screen[1, 1] * ndc[..., 1] + screen[1, 3]], -1)
    return ScreenTriangles(
        xy=np.ascontiguousarray(xy), z=np.ascontiguousarray(screen[2, 2] * ndc[..., 2]),
        inv_w=np.ascontiguousarray(inv_w), corner_bary=np.ascontiguousarray(tri_bary), face=tri_face,
        cull=np.asarray(closed, bool)[world.face_object[tri_face]])
