"""A float64 ray caster by brute force: the reference visibility of ``castline stress``.

Every sample's ray (the same inverted matrices as the ray caster, in float64,
relative to the eye) is tested against every face that the pipelines draw
(:func:`~castline.world.dropped_faces`) with the Moller-Trumbore test in
float64; the nearest hit with ``t >= 0`` and a screen depth below MAXINT wins
(ties: the lower face index).  Edges are inclusive, and widened by
:data:`EDGE_SLACK`, so a sample exactly on a shared edge sees one of its
faces, never neither.  The barycentrics, hit points and screen depths are
those of the float64 ray; the barycentrics' screen derivatives are central
differences of the same ray test on the hit face's plane.  Faces are
prefiltered per tile of samples by their projected bounding boxes; it is
still slow, meant for the small scenes of the stress catalogue.
"""

import numpy as np

from castline.camera import MAXINT, translation
from castline.raycast.trace import camera_rays
from castline.sampling import sample_positions
from castline.surface import SurfaceSamples
from castline.world import dropped_faces

PAIRS_PER_CHUNK = 1 << 21  # ray-face pairs tested at once (about 200 MB of float64 temporaries)
# Moller-Trumbore is not watertight: a ray exactly through a shared edge can get b = -1e-17 from both
# faces.  Widening every face by this barycentric slack closes that gap (shared-edges case); a ray within
# it of two faces takes the nearer, or the lower index.
EDGE_SLACK = 1e-12
TILE = 16  # pixels: the side of the square tiles whose rays are tested together
TILE_MARGIN = 1.0  # pixels added around a face's projected bounding box
DERIVATIVE_STEP = 1e-3  # pixels: the central-difference step of the barycentric derivatives


def plane_hits(origins, directions, v0, e1, e2):
    """Moller-Trumbore on broadcast arrays (..., 3): ray parameter t and barycentrics b1, b2 on each plane.

    ``v0`` is a face's first corner and ``e1, e2`` its edges from it; rays parallel to the plane give
    inf or nan (the caller's tests reject them).
    """
    p = np.cross(directions, e2)
    det = np.sum(e1 * p, axis=-1)
    s = origins - v0
    q = np.cross(s, e1)
    return np.sum(e2 * q, axis=-1) / det, np.sum(s * p, axis=-1) / det, np.sum(directions * q, axis=-1) / det


def nearest_faces(origins, directions, corners, screen_from_eye, depth):
    """The nearest visible face of each ray, by testing all of them.

    Parameters
    ----------
    origins, directions : (n, 3) float64
        Camera-relative rays.
    corners : (F, 3, 3) float64
        Camera-relative corners of the candidate faces.
    screen_from_eye : (4, 4) float64
        Screen from camera-relative coordinates.
    depth : {"int", "float"}
        The z-buffer's format: a hit is visible only below MAXINT in it.

    Returns
    -------
    face : (n,) int64
        Index into ``corners``; -1 on a miss.
    t, b1, b2 : (n,) float64
    """
    n, f = len(origins), len(corners)
    face, t_best = np.full(n, -1, np.int64), np.full(n, np.inf)
    b1_best, b2_best = np.zeros(n), np.zeros(n)
    if f == 0:
        return face, t_best, b1_best, b2_best
    e1, e2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]  # (F, 3)
    step = max(1, PAIRS_PER_CHUNK // f)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for lo in range(0, n, step):
            o, d = origins[lo:lo + step, None, :], directions[lo:lo + step, None, :]
            t, b1, b2 = plane_hits(o, d, corners[None, :, 0], e1[None], e2[None])    # (c, F) each
            hit = (b1 >= -EDGE_SLACK) & (b2 >= -EDGE_SLACK) & (b1 + b2 <= 1 + EDGE_SLACK) & (t >= 0)
            # the hit's screen z, in the z-buffer's own format, must be below MAXINT
            point = o + t[..., None] * d
            zs = (point @ screen_from_eye[2, :3] + screen_from_eye[2, 3]) / \
                (point @ screen_from_eye[3, :3] + screen_from_eye[3, 3])
            hit &= (zs < MAXINT) if depth == "int" else (zs.astype(np.float32) < np.float32(MAXINT))
            t = np.where(hit, t, np.inf)
            best = np.argmin(t, axis=1)                                    # first of equal t: the lower face
            rows = np.arange(len(best))
            found = np.isfinite(t[rows, best])
            chunk = slice(lo, lo + len(best))
            face[chunk] = np.where(found, best, -1)
            t_best[chunk] = t[rows, best]
            b1_best[chunk], b2_best[chunk] = np.where(found, b1[rows, best], 0), np.where(found, b2[rows, best], 0)
    return face, t_best, b1_best, b2_best


def trace_float64(world, camera, pattern, closed, *, derivatives=False):
    """Visibility of every sample of ``pattern`` by the float64 brute-force ray caster.

    Parameters
    ----------
    world : WorldMesh
    camera : CameraModel
    pattern : SamplePattern
    closed : (O,) bool
        Objects whose back faces are culled, as in both pipelines.
    derivatives : bool
        Also the barycentrics' screen derivatives (texture footprints).

    Returns
    -------
    SurfaceSamples
    """
    shape = (pattern.count, camera.height, camera.width)
    positions = sample_positions(pattern, camera.width, camera.height, camera.pixel_center).reshape(-1, 2)
    eye = camera.eye_world
    origins, directions = camera_rays(camera, positions, frame=eye)
    candidates = np.flatnonzero(~dropped_faces(world, camera, closed))
    corners = world.positions[world.faces[candidates]] - eye                # (F, 3, 3) camera-relative
    screen_from_eye = camera.screen_from_world.matrix @ translation(eye).matrix
    local = np.full(len(positions), -1, np.int64)
    b1, b2 = np.zeros(len(positions)), np.zeros(len(positions))
    for rows, faces in _tiles(camera, positions, corners + eye):
        if len(faces) == 0:
            continue
        found, _, b1[rows], b2[rows] = nearest_faces(origins[rows], directions[rows], corners[faces],
                                                     screen_from_eye, camera.depth)
        local[rows] = np.where(found >= 0, faces[np.maximum(found, 0)], -1)
    hit = local >= 0
    face = np.where(hit, candidates[np.maximum(local, 0)], -1)
    object_id = np.where(hit, world.face_object[np.maximum(face, 0)], -1).astype(np.int32)
    prim_id = np.where(hit, face - world.face_offset[np.maximum(object_id, 0)], -1).astype(np.int32)
    bary = np.where(hit[:, None], np.stack([1.0 - b1 - b2, b1, b2], axis=1), 0.0)
    world_position = np.where(hit[:, None], np.einsum("ni,nij->nj", bary, world.positions[world.faces[face]]), 0.0)
    z = np.full(len(hit), float(MAXINT))
    z[hit] = camera.screen_from_world.apply_points(world_position[hit])[:, 2]   # misses have no point to project
    if camera.depth == "int":
        screen_z = np.where(hit, np.floor(np.minimum(z, MAXINT - 1)), MAXINT).astype(np.int32)
    else:
        screen_z = z.astype(np.float32)
    samples = SurfaceSamples(shape=shape, hit=hit, object_id=object_id, prim_id=prim_id, bary=bary,
                             screen_z=screen_z, world_position=world_position)
    if derivatives:
        samples.bary_derivatives = _bary_derivatives(camera, positions, eye, corners[np.maximum(local, 0)], hit)
    return samples


def _tiles(camera, positions, corners):
    """(sample rows, candidate faces) per square tile of :data:`TILE` pixels: a prefilter, nothing more.

    A face entirely in front of the centre of projection can only be hit by rays through its projected
    bounding box (widened by :data:`TILE_MARGIN` pixels against rounding); a face with a corner at or
    behind it is a candidate everywhere.
    """
    m = camera.screen_from_world.matrix
    h = corners @ m[[0, 1, 3], :3].T + m[[0, 1, 3], 3]                     # (F, 3, 3): x, y, w
    in_front = (h[..., 2] > 0).all(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        xy = h[..., :2] / h[..., 2:3]
    lo = np.where(in_front[:, None], xy.min(axis=1), -np.inf) - TILE_MARGIN
    hi = np.where(in_front[:, None], xy.max(axis=1), np.inf) + TILE_MARGIN
    tile = np.floor(positions / TILE).astype(np.int64)
    key = tile[:, 1] * (camera.width // TILE + 2) + tile[:, 0]
    order = np.argsort(key, kind="stable")
    starts = np.flatnonzero(np.r_[True, np.diff(key[order]) != 0])
    for rows in np.split(order, starts[1:]):
        p_lo, p_hi = positions[rows].min(axis=0), positions[rows].max(axis=0)
        faces = np.flatnonzero((lo <= p_hi).all(axis=1) & (hi >= p_lo).all(axis=1))
        yield rows, faces


def _bary_derivatives(camera, positions, eye, corners, hit):
    """(n, 4) db1/dx, db2/dx, db1/dy, db2/dy per pixel on each hit face's plane (central differences)."""
    out = np.zeros((len(positions), 4))
    rows = np.flatnonzero(hit)
    for axis in (0, 1):
        b = []
        for sign in (1.0, -1.0):
            shifted = positions[rows].copy()
            shifted[:, axis] += sign * DERIVATIVE_STEP
            o, d = camera_rays(camera, shifted, frame=eye)
            c = corners[rows]
            with np.errstate(divide="ignore", invalid="ignore"):
                b.append(np.stack(plane_hits(o, d, c[:, 0], c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])[1:], axis=1))
        out[rows, 2 * axis:2 * axis + 2] = (b[0] - b[1]) / (2 * DERIVATIVE_STEP)
    out[~np.isfinite(out)] = 0.0
    return out

