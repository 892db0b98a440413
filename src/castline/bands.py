"""Rendering in bands: a large frame drawn, shaded and resolved a few tile rows at a time.

A band is the frame's output rows ``y0 .. y1 - 1`` (whole ``TILE``-row tiles)
with the margin its reconstruction filter reaches (``reach`` rows above and
below).  Its samples are found by the same camera and kernels as the whole
frame's, each told where in the frame it lies (the ray caster's first sample,
the traversal's and the rebuild's first row, the film's rows), shaded in
chunks of ``CHUNK_SAMPLES``, resolved into the band's image rows and freed:
what a render holds is its image plus one band's colours (and, for the
rasterizer, its id and depth buffers), whatever the sample count.  Pixel
for pixel the image equals the whole frame's (``tests/test_bands.py``).

What needs every sample at once (transparency's layers, traced reflection
and refraction, the wireframe overlay through the depth buffer, the painter's
and Warnock's frame-wide statistics, the rasterizer's texture footprints, the float64 reference, GzRender's
frame buffer) keeps the whole-frame path: :func:`whole_frame_reason` names it.
"""

import threading
import time

import numpy as np

from castline import _core
from castline.film import resolve_rows
from castline.records import record
from castline.surface import SampleTally, SurfaceSamples
from castline.threads import run_chunks, thread_count

BAND_SAMPLES = 1 << 20
"""Frames of more samples than this are drawn in bands (smaller frames, the tests and the golden record keep
the whole-frame path); a band is as many tile rows as hold about this many samples, at least one."""
CHUNK_SAMPLES = 1 << 16
"""Samples a worker traces or rebuilds, then shades, at a time."""


def whole_frame_reason(scene, plan, pipeline):
    """Why ``pipeline`` draws ``scene`` as a whole frame (a short phrase), or None where it can draw it in bands."""
    if pipeline not in ("raycast", "scanline"):
        return f"the {pipeline} pipeline"
    for stage, reason in (("transparency", "transparency"), ("traced reflection and refraction", "traced rays"),
                          ("wireframe", "the wireframe overlay")):
        if plan.runs(stage):
            return reason
    if pipeline == "scanline" and scene.render.visibility not in ("zbuffer", "bsp"):
        return f"visibility {scene.render.visibility}"
    if pipeline == "scanline" and plan.runs("uv derivatives"):
        return "the rasterizer's texture footprints"
    return None


def frame_samples(scene):
    """Samples in a frame of ``scene``: width x height x spp."""
    return scene.render.pattern.count * scene.camera.width * scene.camera.height


def banded(scene, plans, band_samples=BAND_SAMPLES):
    """Whether the frame is drawn in bands: more than ``band_samples`` samples, and every pipeline of
    ``plans`` (dict of pipeline -> Plan) able to."""
    return frame_samples(scene) > band_samples and all(
        whole_frame_reason(scene, plan, pipeline) is None for pipeline, plan in plans.items())


@record
class Band:
    """Output rows ``y0 .. y1 - 1``; samples of rows ``w0 .. w1 - 1`` (the filter's margin added, inside the
    frame); the rasterizer's buffers hold rows ``t0 .. t1 - 1`` (the whole tiles over them)."""

    y0: int
    y1: int
    w0: int
    w1: int
    t0: int
    t1: int


def bands(height, band_rows, reach, tile):
    """The bands of a frame of ``height`` rows, ``band_rows`` (a multiple of ``tile``) output rows each."""
    out = []
    for y0 in range(0, height, band_rows):
        y1 = min(height, y0 + band_rows)
        w0, w1 = max(0, y0 - reach), min(height, y1 + reach)
        out.append(Band(y0, y1, w0, w1, w0 // tile * tile, min(height, -(-w1 // tile) * tile)))
    return out


def band_rows_for(scene, band_samples, tile):
    """Output rows per band: whole tiles holding about ``band_samples`` samples, at least one tile."""
    per_row = frame_samples(scene) // scene.camera.height
    return max(1, band_samples // (per_row * tile)) * tile


class BandPipeline:
    """One pipeline's samples of any rows of the frame, shaded: the ray caster traces them, the rasterizer
    traverses a band's tiles once and rebuilds its samples from the id buffer."""

    def __init__(self, scene, prepared, pipeline, plan, shader):
        self.scene, self.prepared, self.pipeline, self.shader = scene, prepared, pipeline, shader
        self.derivatives = plan.runs("uv derivatives")
        self.hits = 0
        self.traversal = 0.0  # seconds of the rasterizer's tiles
        self.worker_seconds = 0.0  # seconds the workers spent finding and shading this pipeline's samples
        self.statistics = {}
        self.band = None
        if shader is not None:
            shader.shade_every_face()  # flat and Gouraud colours of any face a chunk may show
        if pipeline == "scanline":
            from castline.raster.traverse import tile_bins

            method = scene.render.visibility
            self.tris = prepared.bsp_frame.back_to_front if method == "bsp" else prepared.drawn
            self.bins = tile_bins(self.tris, scene.camera, scene.render.pattern)
            self.statistics = {"faces": len(prepared.world.faces), "culling": dict(prepared.drawn.culled),
                               "visibility": prepared.bsp_frame.stats if method == "bsp" else {}}

    def traverse(self, band):
        """The rasterizer's id and depth buffers of the band's tile rows (the ray caster keeps nothing)."""
        self.band = band
        if self.pipeline != "scanline":
            return
        from castline.raster.traverse import DEPTH_TEST, DEPTH_TEST_LAST, OVERWRITE, TILE

        start = time.perf_counter()
        scene, camera, bins = self.scene, self.scene.camera, self.bins
        render = scene.render
        k, rows = render.pattern.count, band.t1 - band.t0
        tile_row = bins.order // bins.tiles_x
        order = np.ascontiguousarray(bins.order[(tile_row >= band.t0 // TILE) & (tile_row * TILE < band.t1)])
        int_depth = camera.depth == "int"
        shape = (k, rows, camera.width)
        self.zbuf_i = np.empty(shape if int_depth else (1, 1, 1), np.int32)
        self.zbuf_f = np.empty((1, 1, 1) if int_depth else shape, np.float32)
        self.tri_buf = np.empty(shape, np.int32)
        mode = OVERWRITE if render.visibility == "bsp" else DEPTH_TEST_LAST if render.depth_ties == "last" \
            else DEPTH_TEST
        _core.traverse_tiles(order, self.tris.xy, self.tris.z, *bins.arguments, bins.start, bins.items,
                             bins.tiles_x, TILE, render.raster == "scanline", int_depth, mode, -1,
                             render.fill_rule == "none", render.coverage == "float", self.zbuf_i, self.zbuf_f,
                             np.empty((1, 1, 1), np.int32), self.tri_buf, thread_count(render.threads),
                             frame_height=camera.height, row0=band.t0)
        self.traversal += time.perf_counter() - start

    def samples(self, s, r0, r1):
        """The SurfaceSamples of sample ``s`` of the frame's rows ``r0 .. r1 - 1`` (within the band's)."""
        camera, pattern = self.scene.camera, self.scene.render.pattern
        width, per_frame = camera.width, camera.width * camera.height
        n = (r1 - r0) * width
        if self.pipeline == "raycast":
            from castline.raycast import trace_primary

            out = trace_primary(self.prepared.world, camera, pattern, (n,), closed=self.prepared.closed,
                                threads=1, embree=self.prepared.embree, derivatives=self.derivatives,
                                first=s * per_frame + r0 * width)
        else:
            world, tris = self.prepared.world, self.tris
            ids = self.tri_buf[s, r0 - self.band.t0:r1 - self.band.t0][None]
            zbuf = self.zbuf_i if camera.depth == "int" else self.zbuf_f
            out = SurfaceSamples(shape=(n,), hit=np.empty(n, np.bool_), object_id=np.empty(n, np.int32),
                                 prim_id=np.empty(n, np.int32), bary=np.empty((n, 3)),
                                 screen_z=zbuf[s, r0 - self.band.t0:r1 - self.band.t0].reshape(-1),
                                 world_position=np.empty((n, 3)))
            _core.rebuild_samples(0, r1 - r0, ids, tris.xy, tris.inv_w, tris.clip_slot, tris.clip_bary, tris.face,
                                  world.face_object, world.face_offset, *pattern.kernel_arguments(camera.pixel_center),
                                  world.faces, world.positions, out.object_id, out.prim_id, out.bary,
                                  out.world_position, sample0=s, row0=r0)
            np.greater_equal(out.object_id, 0, out=out.hit)
        return out

    def shade(self, samples, s, r0, colors):
        """Colour ``samples`` (sample ``s`` from row ``r0``) into ``colors`` (n, 3) float32."""
        camera = self.scene.camera
        if self.shader is None:
            colors[:] = self.scene.render.background
        else:
            first = s * camera.width * camera.height + r0 * camera.width
            self.shader.shade_range(samples, colors, 0, samples.count, first=first)


@record(frozen=False)
class BandedFrame:
    """What :func:`draw_bands` produced: per pipeline its image, hits and timings, and (two pipelines) the
    samples whose visibility differs.

    Attributes
    ----------
    images : dict of str -> (height, width, 3) float32
    hits : dict of str -> int
    statistics : dict of str -> dict
    timings : dict of str -> dict of str -> float
        Per pipeline, seconds over all bands: ``traversal`` (the rasterizer's tiles), then
        ``visibility+shading+film`` (box filter: samples found, shaded and summed into pixels, chunk by
        chunk) or ``visibility+shading`` and ``resolve`` (a wider filter); with two pipelines, drawn in the
        same chunks, the workers' seconds on this one's samples (``visibility+shading (worker seconds)``)
        and the wall seconds of both, named ``both pipelines' ...``.
    differing_index : (m,) int64
        Flat frame indices of the samples whose hit, object or primitive differ, ascending.
    faces : dict of str -> (m,) int64
        Each pipeline's global face at those samples (-1: a miss).
    """

    images: dict
    hits: dict
    statistics: dict
    timings: dict
    differing_index: np.ndarray
    faces: dict


def draw_bands(scene, prepared, pipelines, *, progress=None, band_samples=BAND_SAMPLES):
    """Draw ``scene`` with each of ``pipelines`` (dict of name -> (Plan, Shader or None)) band by band.

    With two pipelines every chunk of samples is compared between them as it is found, and only the
    differing samples' indices and faces are kept.

    Returns
    -------
    BandedFrame
    """
    from castline.raster.traverse import TILE

    camera = scene.camera
    height, width = camera.height, camera.width
    reconstruction = scene.render.reconstruction
    reach = 0 if reconstruction is None or reconstruction.name == "box" else reconstruction.reach
    drawn = {name: BandPipeline(scene, prepared, name, plan, shader) for name, (plan, shader) in pipelines.items()}
    images = {name: np.empty((height, width, 3), np.float32) for name in drawn}
    timings = {}  # wall seconds of every pipeline's chunks (and film)
    found = {}  # frame index of a chunk's first sample -> (differing frame indices, faces per pipeline)
    tally = Tally(drawn, prepared, found, progress)
    draw = _box_band if reach == 0 else _filtered_band
    rows_per_chunk = max(1, CHUNK_SAMPLES // width)
    for band in bands(height, band_rows_for(scene, band_samples, TILE), reach, TILE):
        for pipe in drawn.values():
            pipe.traverse(band)
        draw(scene, drawn, band, rows_per_chunk, images, timings, tally)
    keys = sorted(found)
    differing = np.concatenate([found[key][0] for key in keys]) if keys else np.zeros(0, np.int64)
    faces = {name: (np.concatenate([found[key][1][name] for key in keys]) if keys else np.zeros(0, np.int64))
             for name in drawn}
    return BandedFrame(images, {name: pipe.hits for name, pipe in drawn.items()},
                       {name: pipe.statistics for name, pipe in drawn.items()},
                       {name: _timings(pipe, timings, len(drawn)) for name, pipe in drawn.items()}, differing, faces)


def _timings(pipe, wall, pipelines):
    """One pipeline's seconds (:class:`BandedFrame`'s ``timings``)."""
    out = {"traversal": pipe.traversal} if pipe.pipeline == "scanline" else {}
    if pipelines == 1:
        return {**out, **wall}
    return {**out, "visibility+shading (worker seconds)": pipe.worker_seconds,
            **{f"both pipelines' {name}": seconds for name, seconds in wall.items()}}


class Tally:
    """What the chunks of a band report, one worker at a time: hits, differing samples, progress."""

    def __init__(self, drawn, prepared, found, progress):
        self.drawn, self.world, self.found, self.progress = drawn, prepared.world, found, progress
        self.lock = threading.Lock()

    def add(self, seen, first, band, r0, r1, width):
        """Count the hits of a chunk (``seen``: pipeline -> SurfaceSamples of the frame's samples ``first``, ...,
        rows ``r0 .. r1 - 1``) in the band's output rows only, and with two pipelines keep where they differ."""
        own = slice((max(r0, band.y0) - r0) * width, (min(r1, band.y1) - r0) * width)  # the margin left out
        with self.lock:
            for name, samples in seen.items():
                self.drawn[name].hits += int(samples.hit[own].sum())
            if self.progress is not None:
                self.progress((r1 - r0) * width)
        if len(seen) != 2 or own.start >= own.stop:
            return
        a, b = seen.values()
        differ = ((a.hit != b.hit) | (a.object_id != b.object_id) | (a.prim_id != b.prim_id))[own]
        index = np.flatnonzero(differ)
        faces = {name: self.world.global_face(s.object_id[own][index], s.prim_id[own][index])
                 for name, s in seen.items()}
        with self.lock:
            self.found[first + own.start] = (first + own.start + index, faces)


def _chunk_samples(drawn, s, r0, r1, colors_of, tally):
    """Every pipeline's samples of sample ``s``, rows ``r0 .. r1 - 1``, shaded into ``colors_of(name)``."""
    seen = {}
    for name, pipe in drawn.items():
        start = time.perf_counter()
        samples = pipe.samples(s, r0, r1)
        pipe.shade(samples, s, r0, colors_of(name))
        seen[name] = samples
        with tally.lock:
            pipe.worker_seconds += time.perf_counter() - start
    return seen


def _box_band(scene, drawn, band, rows_per_chunk, images, timings, tally):
    """A band under the box filter: each chunk of rows takes its pixels' samples in the pattern's order and
    sums them into its image rows as they are shaded, so no colours of the band are kept."""
    from castline.film import BoxSum

    camera, pattern = scene.camera, scene.render.pattern
    width, per_frame = camera.width, camera.width * camera.height
    start = time.perf_counter()

    def chunk(lo, hi):
        for q in range(lo, hi):
            r0 = band.y0 + q * rows_per_chunk
            r1 = min(band.y1, r0 + rows_per_chunk)
            sums = {name: BoxSum(pattern.weights) for name in drawn}
            for s in range(pattern.count):
                colors = {name: np.empty(((r1 - r0) * width, 3), np.float32) for name in drawn}
                seen = _chunk_samples(drawn, s, r0, r1, colors.get, tally)
                for name in drawn:
                    sums[name].add(colors[name].reshape(r1 - r0, width, 3))
                tally.add(seen, s * per_frame + r0 * width, band, r0, r1, width)
            for name in drawn:
                images[name][r0:r1] = sums[name].pixels()

    run_chunks(chunk, -(-(band.y1 - band.y0) // rows_per_chunk), threads=scene.render.threads, chunk=1)
    _add(timings, "visibility+shading+film", time.perf_counter() - start)


def _filtered_band(scene, drawn, band, rows_per_chunk, images, timings, tally):
    """A band under a filter wider than a pixel: the colours of its rows and margin kept, then resolved."""
    camera, pattern = scene.camera, scene.render.pattern
    k, height, width = pattern.count, camera.height, camera.width
    start = time.perf_counter()
    rows = band.w1 - band.w0
    colors = {name: np.empty((k, rows, width, 3), np.float32) for name in drawn}
    chunks_per_sample = -(-rows // rows_per_chunk)

    def chunk(lo, hi):
        for c in range(lo, hi):
            s, q = divmod(c, chunks_per_sample)
            r0 = band.w0 + q * rows_per_chunk
            r1 = min(band.w1, r0 + rows_per_chunk)
            seen = _chunk_samples(drawn, s, r0, r1,
                                  lambda name: colors[name][s, r0 - band.w0:r1 - band.w0].reshape(-1, 3), tally)
            tally.add(seen, s * width * height + r0 * width, band, r0, r1, width)

    run_chunks(chunk, k * chunks_per_sample, threads=scene.render.threads, chunk=1)
    _add(timings, "visibility+shading", time.perf_counter() - start)
    start = time.perf_counter()
    for name in drawn:
        images[name][band.y0:band.y1] = resolve_rows(colors[name], pattern, scene.render.reconstruction, height,
                                                     band.w0, band.y0, band.y1 - band.y0)
    _add(timings, "resolve", time.perf_counter() - start)


def _add(timings, name, seconds):
    timings[name] = timings.get(name, 0.0) + seconds


def tally_of(scene, hits):
    """The :class:`SampleTally` a banded render reports for its samples."""
    camera = scene.camera
    return SampleTally((scene.render.pattern.count, camera.height, camera.width), hits)
