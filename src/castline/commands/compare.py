"""Both pipelines on one scene: images, a difference image, and where and why they differ.

Every sample whose visibility differs (hit, object or primitive) gets one
cause, the first that applies, each decided exactly rather than by a band:

``fill rule``
    the sample lies exactly on a snapped edge (fixed-point edge value 0) of
    either candidate triangle, where only the rasterizer's top-left rule decides;
``snapping``
    the rasterizer's 1/256-pixel snapping moved an edge across the sample:
    its fixed-point test and the exact float64 test of the same triangle disagree;
``float32``
    the sample lies within Embree's float32 error bound of an exact edge of
    either candidate (:func:`embree_error_pixels`);
``depth tie``
    both triangles cover the sample in both senses and their depths there
    are equal in the z-buffer's resolution or within Embree's float32 error;
``painter order``
    (decided before the others; visibility ``painter`` only) the painter's
    algorithm drew a farther face over a nearer one: the rasterizer's face
    there differs from a z-buffered traversal's of the same triangles, the
    painter's known error (its report counts the misordered pairs);
``unexplained``
    everything else: a real disagreement, which a correct castline never
    shows.  A pipeline that tested both triangles at the sample and kept the
    farther one (beyond a depth tie) is always unexplained, whatever the edges say.
"""

import numpy as np

from castline import _core
from castline import bands
from castline.metrics import HALF_STEP, largest_channel
from castline.plan import build_plan
from castline.records import record
from castline.render import RenderResult, render, set_up, shader_of, visibility
from castline.sampling import offsets_at

CAUSES = ("fill rule", "snapping", "float32", "depth tie", "painter order", "unexplained")
# A pixel "differs" when it would differ in an 8-bit image: by more than half a step.
PIXEL_THRESHOLD = HALF_STEP
# Embree's float32 ray-triangle test (ray and camera-relative vertices rounded to float32, then a few
# products): its edge decisions and hit distances are exact to within this many float32 unit roundoffs
# of the coordinates' magnitude.  Embree's robust mode documents no constant; 32 bounds the
# rounding of the inputs (2), the edge cross products (about 4 each) and the division, with margin.
EMBREE_ROUNDOFFS = 32
FLOAT32_ROUNDOFF = 2.0**-24


@record(frozen=False)
class Comparison:
    """Two renders of one scene and their differences.

    Attributes
    ----------
    raycast, raster : RenderResult
    difference : (height, width, 3) float32
        ``|raster - raycast|`` per pixel.
    differing_samples : int
        Samples whose hit or (object, primitive) differ.
    cause_of : (differing_samples,) int8
        Index into CAUSES of each differing sample, in sample order.
    differing_index : (differing_samples,) int64
        Flat indices of the differing samples.
    differing_pixels : int
        Pixels whose difference exceeds PIXEL_THRESHOLD in some channel.
    max_difference : float
    warm_up_seconds : float
        The one-time costs before the timed renders (not in their timings): the scene's world, BVH and
        tables built, the libraries loaded by a render of a tiny frame.
    prepared : Prepared or None
        The world and accelerators both renders used (``prepared.timings``: what building each took).
    """

    raycast: object
    raster: object
    difference: np.ndarray
    differing_samples: int
    differing_pixels: int
    max_difference: float
    cause_of: np.ndarray
    differing_index: np.ndarray
    warm_up_seconds: float = 0.0
    prepared: object = None
    largest_difference: np.ndarray = None
    """(height, width) float32: each pixel's largest channel of ``difference``."""

    @property
    def causes(self):
        """Differing samples per cause: dict of str (keys :data:`CAUSES`) -> int."""
        return {name: int((self.cause_of == k).sum()) for k, name in enumerate(CAUSES)}

    @property
    def tie_samples(self):
        """Differing samples that the conventions explain (every cause but 'unexplained')."""
        return self.differing_samples - self.causes.get("unexplained", 0)

    @property
    def unexplained_samples(self):
        return self.causes.get("unexplained", 0)

    @property
    def tie_share(self):
        return self.tie_samples / self.differing_samples if self.differing_samples else 1.0

    def summary(self):
        total = self.raycast.samples.count
        explained = ", ".join(f"{self.causes[c]} {c}" for c in CAUSES[:-1] if self.causes.get(c))
        return (f"{self.differing_samples} of {total} samples differ in visibility "
                f"({explained + ', ' if explained else ''}{self.unexplained_samples} unexplained)"
                f"; {self.differing_pixels} pixels differ by more than half an 8-bit step, "
                f"max difference {self.max_difference:.4g}" + self._traced_note())

    def _traced_note(self):
        """Where the ray caster traced reflection and refraction and the rasterizer looked maps up, say so."""
        if self.raycast.plan.runs("traced reflection and refraction") and not self.raster.plan.runs(
                "traced reflection and refraction"):
            return ("; the ray caster traces reflection and refraction, the rasterizer looks them up in the "
                    "maps: that is most of the difference")
        return ""


def embree_error_pixels(world, camera, embree_origin, faces, screen_points):
    """Embree's float32 error bound for a face at a screen point, in pixels and in screen z.

    Embree sees camera-relative float32 corners of size up to ``R = max |v -
    origin|``, so an edge or a hit distance of the face is exact to ``E =
    EMBREE_ROUNDOFFS * 2^-24 * R`` world units; the screen Jacobian at the
    face's point under the sample (always in front of the eye, also for faces
    that cross the near plane) turns E into pixels and screen-z units.

    Parameters
    ----------
    faces : (m,) int64 global faces
    screen_points : (m, 3) float64
        Screen (x, y, z) on each face's plane; rows with a non-finite z get 0.

    Returns
    -------
    pixels, depth : (m,) float64
    """
    corners = world.positions[world.faces[faces]]                           # (m, 3, 3)
    reach = np.linalg.norm(corners - embree_origin, axis=2).max(axis=1)
    reach = np.maximum(reach, np.linalg.norm(camera.eye_world - embree_origin))
    finite = np.isfinite(screen_points).all(axis=1)
    points = camera.screen_from_world.inverted().apply_homogeneous(np.where(finite[:, None], screen_points, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        p = points[:, :3] / points[:, 3:4]                                   # world point on the face
        m = camera.screen_from_world.matrix
        w = p @ m[3, :3] + m[3, 3]
        screen = (p @ m[:3, :3].T + m[:3, 3]) / w[:, None]
        # d(screen_r)/d(world) = (m_r - screen_r m_3) / w for rows r = x, y, z
        jac = (m[None, :3, :3] - screen[:, :, None] * m[3, :3][None, None]) / w[:, None, None]
    error = EMBREE_ROUNDOFFS * FLOAT32_ROUNDOFF * reach
    pixels = np.where(finite, error * np.linalg.norm(jac[:, :2], axis=(1, 2)), 0.0)
    depth = np.where(finite, error * np.linalg.norm(jac[:, 2], axis=1), 0.0)
    bad = ~(np.isfinite(pixels) & np.isfinite(depth))
    return np.where(bad, 0.0, pixels), np.where(bad, 0.0, depth)


def edge_distance(world, camera, face, positions):
    """Screen distance (pixels) from each position to the nearest edge of its face.

    Parameters
    ----------
    face : (m,) int64 global faces; -1 gives inf
    positions : (m, 2) float64 screen positions

    Returns
    -------
    (m,) float64; inf where the face is -1 or has a corner behind the eye.
    """
    out = np.full(len(face), np.inf)
    valid = face >= 0
    if not valid.any():
        return out
    corners = world.positions[world.faces[face[valid]]]                  # (m, 3, 3)
    m = camera.screen_from_world.matrix
    h = corners @ m[[0, 1, 3], :3].T + m[[0, 1, 3], 3]                   # (m, 3, 3): x, y, w
    in_front = (h[..., 2] > 0).all(axis=1)
    xy = h[..., :2] / np.where(h[..., 2:3] > 0, h[..., 2:3], 1.0)
    p = positions[valid][:, None, :]
    a, b = xy, np.roll(xy, -1, axis=1)
    ab = b - a
    t = np.clip(np.einsum("mij,mij->mi", p - a, ab) / np.maximum(np.einsum("mij,mij->mi", ab, ab), 1e-300), 0, 1)
    dist = np.linalg.norm(p - (a + t[..., None] * ab), axis=2).min(axis=1)
    out[valid] = np.where(in_front, dist, np.inf)
    return out


def classify_disagreements(prepared, camera, pattern, index, ray_face, raster_face, *, coverage="fixed"):
    """The cause (index into :data:`CAUSES`) of each differing sample.

    Parameters
    ----------
    prepared : Prepared
    index : (m,) int64 flat sample indices, ordered (k, row, col)
    ray_face, raster_face : (m,) int64 global faces (-1: miss)
    coverage : {"fixed", "float"}
        The rasterizer's edge test: under ``"float"`` its coverage is the float64 edge test itself, so
        ``fill rule`` means exactly on an unsnapped edge and ``snapping`` never applies.

    Returns
    -------
    (m,) int8
    """
    tris, world = prepared.triangles, prepared.world
    k_index, rest = np.divmod(index, camera.width * camera.height)
    row, col = np.divmod(rest, camera.width)
    order = np.argsort(tris.face, kind="stable")
    first = np.searchsorted(tris.face[order], np.arange(len(world.faces) + 1))
    # (sample, side, piece) triples for every piece of both candidate faces
    owner, side, tri = [], [], []
    for s_side, faces in enumerate((raster_face, ray_face)):
        valid = np.flatnonzero(faces >= 0)
        counts = first[faces[valid] + 1] - first[faces[valid]]
        owner.append(np.repeat(valid, counts))
        side.append(np.full(counts.sum(), s_side))
        starts = np.repeat(first[faces[valid]], counts)
        within = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        tri.append(order[starts + within])
    owner, side, tri = (np.concatenate(a).astype(np.int64) for a in (owner, side, tri))
    q = len(tri)
    inside_snapped, on_edge, inside_exact = (np.zeros(q, np.bool_) for _ in range(3))
    gap, plane_z = np.empty(q), np.empty(q)
    _core.sample_edge_tests(tris.xy, tris.z, *pattern.kernel_arguments(camera.pixel_center), camera.width,
                            tri, k_index[owner], col[owner], row[owner], inside_snapped, on_edge, inside_exact, gap,
                            plane_z, coverage == "float")
    m = len(index)
    offsets = offsets_at(pattern, camera.pixel_center, k_index[owner], col[owner], row[owner], camera.width)
    points = np.stack([col[owner] + offsets[:, 0], row[owner] + offsets[:, 1], plane_z], axis=1)
    tol_px, tol_z = embree_error_pixels(world, camera, prepared.embree.origin, tris.face[tri], points)

    def per_sample(values, s_side, reduce=np.logical_or, start=False):
        out = np.full(m, start, dtype=np.asarray(values).dtype)
        pick = side == s_side
        reduce.at(out, owner[pick], values[pick])
        return out

    snapped = [per_sample(inside_snapped, s) for s in (0, 1)]
    exact = [per_sample(inside_exact, s) for s in (0, 1)]
    fill = per_sample(on_edge, 0) | per_sample(on_edge, 1)
    snapping = (snapped[0] & ~exact[0]) | (exact[1] & ~snapped[1])
    near = np.zeros(m, bool)
    np.logical_or.at(near, owner, gap <= tol_px)
    # depth of each face at the sample (its plane; inf where it has no piece there) and its error
    depth = [per_sample(np.where(np.isfinite(plane_z), plane_z, np.inf), s, np.minimum, np.inf) for s in (0, 1)]
    z_tol = [per_sample(tol_z, s, np.maximum, 0.0) for s in (0, 1)]
    finite = np.isfinite(depth[0]) & np.isfinite(depth[1])
    gap_z = np.abs(np.where(finite, depth[0], 0.0) - np.where(finite, depth[1], 0.0))
    if camera.depth == "int":
        same_z = np.floor(depth[0]) == np.floor(depth[1])
    else:
        same_z = depth[0].astype(np.float32) == depth[1].astype(np.float32)
    tie = finite & (same_z | (gap_z <= z_tol[0] + z_tol[1] + 1.0))
    both = snapped[0] & snapped[1] & exact[0] & exact[1]
    depth_tie = both & tie
    # The wrong surface in front is never explained: the z-buffer tested the ray caster's face
    # (snapped coverage) and kept a farther one, or Embree saw the raster's face and kept a farther one.
    nearer_missed = finite & ~tie & (((snapped[1] & (depth[1] < depth[0])) | (exact[0] & (depth[0] < depth[1]))))
    cause = np.full(m, CAUSES.index("unexplained"), np.int8)
    for name, mask in reversed((("fill rule", fill), ("snapping", snapping), ("float32", near),
                                ("depth tie", depth_tie))):
        cause[mask & ~nearer_missed] = CAUSES.index(name)
    return cause


def painter_misordered(scene, prepared, painted):
    """(n,) bool over the samples: where the painter's ``painted`` samples show another surface than a z-buffer.

    The z-buffered traversal draws the same triangles with the same fill rule
    and snapping, so every sample it flags is the painter's ordering error
    and nothing else.
    """
    z = visibility(scene.with_overrides(visibility="zbuffer"), prepared, "scanline")
    return (painted.hit != z.hit) | (painted.object_id != z.object_id) | (painted.prim_id != z.prim_id)


def compare_pipelines(scene, *, progress=None, band_samples=bands.BAND_SAMPLES, needs_samples=None):
    """Render ``scene`` with the ray caster and a rasterizer and measure the difference.

    Parameters
    ----------
    scene : Scene
        Its ``render.raster`` picks the rasterizer's traversal.
    band_samples : int
        Frames of more samples are drawn in bands where both plans allow (:mod:`castline.bands`): both
        pipelines band by band, each chunk of samples compared as it is found.
    needs_samples : str, optional
        What needs every sample of both renders (``"--gzpixel"``): the frame is then drawn whole.

    Returns
    -------
    Comparison
        Its renders' timings leave out the first render's one-time costs (``warm_up_seconds``).
    """
    prepared, warm = set_up(scene, ("raycast", "scanline"))
    plans = {name: build_plan(scene.with_overrides(pipeline=name)) for name in ("raycast", "scanline")}
    if needs_samples is None and bands.banded(scene, plans, band_samples):
        return _compare_in_bands(scene, prepared, warm, plans, progress, band_samples)
    ray = render(scene, pipeline="raycast", prepared=prepared, progress=progress, needs_samples=needs_samples)
    ras = render(scene, pipeline="scanline", prepared=prepared, needs_samples=needs_samples)
    a, b = ray.samples, ras.samples
    world = prepared.world
    differ = (a.hit != b.hit) | (a.object_id != b.object_id) | (a.prim_id != b.prim_id)
    index = np.flatnonzero(differ)
    cause = classify_disagreements(prepared, scene.camera, scene.render.pattern, index,
                                   world.global_face(a.object_id[index], a.prim_id[index]),
                                   world.global_face(b.object_id[index], b.prim_id[index]),
                                   coverage=scene.render.coverage)
    if scene.render.visibility == "painter":
        cause[painter_misordered(scene, prepared, b).ravel()[index]] = CAUSES.index("painter order")
    difference = np.abs(ras.image - ray.image)
    largest = largest_channel(difference)
    return Comparison(ray, ras, difference, len(index), int((largest > PIXEL_THRESHOLD).sum()),
                      float(largest.max()), cause, index, warm, prepared, largest)


def _compare_in_bands(scene, prepared, warm, plans, progress, band_samples):
    """:func:`compare_pipelines` of a large frame: both pipelines drawn band by band, only the differing
    samples' indices and faces kept (the painter's order, which needs a second frame, never comes here)."""
    frame = bands.draw_bands(scene, prepared, {name: (plan, shader_of(scene, prepared, plan))
                                               for name, plan in plans.items()},
                             progress=progress, band_samples=band_samples)
    results = {name: RenderResult(frame.images[name], bands.tally_of(scene, frame.hits[name]), name, plan,
                                  frame.timings[name], frame.statistics[name]) for name, plan in plans.items()}
    index = frame.differing_index
    cause = classify_disagreements(prepared, scene.camera, scene.render.pattern, index, frame.faces["raycast"],
                                   frame.faces["scanline"], coverage=scene.render.coverage)
    ray, ras = results["raycast"], results["scanline"]
    difference = np.subtract(ras.image, ray.image)
    np.abs(difference, out=difference)  # in place: a frame-sized temporary less
    largest = largest_channel(difference)
    return Comparison(ray, ras, difference, len(index), int((largest > PIXEL_THRESHOLD).sum()),
                      float(largest.max()), cause, index, warm, prepared, largest)
