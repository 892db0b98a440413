"""One render: plan -> visibility (either pipeline) -> shared shading -> film."""

import time
from dataclasses import field

import numpy as np

from castline import bands
from castline.errors import CastlineError
from castline.film import resolve
from castline.plan import build_plan
from castline.records import record
from castline.shading.shader import Shader
from castline.world import build_world


@record(frozen=False)
class RenderResult:
    """What a render produced.

    Attributes
    ----------
    image : (height, width, 3) float32
    samples : SurfaceSamples or SampleTally
        Every sample, or (a frame drawn in bands, :mod:`castline.bands`) their shape and hit count.
    pipeline : str
    plan : Plan
    timings : dict of str -> float
        Seconds per stage.
    statistics : dict
        ``culling`` (triangles each test removed, object-order pipeline),
        ``visibility`` (the hidden-surface algorithm's counts), ``painter``
        (its :class:`PainterReport`), ``layers`` (transparency: surfaces blended).
    """

    image: np.ndarray
    samples: object
    pipeline: str
    plan: object
    timings: dict = field(default_factory=dict)
    statistics: dict = field(default_factory=dict)

    @property
    def hit_count(self):
        """Samples that hit a surface."""
        hits = getattr(self.samples, "hit_count", None)
        return int(self.samples.hit.sum()) if hits is None else hits


class Prepared:
    """Per-scene work that does not depend on the frame: world geometry and accelerators.

    Built once and reused across frames (benchmarks, sweeps); the Embree BVH
    is built on first use, so the rasterizer never pays for it.  What
    depends only on the world and the camera's position (the Embree scenes,
    the BSP tree, textures, environments) is shared with :meth:`for_frame`'s
    Prepared of the same scene at another resolution.

    Attributes
    ----------
    embree_path : {None, "direct", "embreex"}
        How its Embree scenes are built (:class:`~castline.raycast.embree.EmbreeWorld`'s ``path``).
    timings : dict of str -> float
        Seconds of each structure built so far ("world", "BVH", "BSP tree",
        "textures", "environment"), shared like the structures.
    """

    def __init__(self, scene, *, world=None, embree_path=None, _shared=None):
        self.scene = scene
        self.embree_path = embree_path  # EmbreeWorld's path: None (direct where it loads), "direct", "embreex"
        start = time.perf_counter()
        self.world = world if world is not None else build_world(scene)
        self._shared = _shared if _shared is not None else {"timings": {}, "built": {}}
        if world is None:
            self.timings["world"] = time.perf_counter() - start
        self.closed = np.array([o.closed for o in scene.objects], dtype=bool)
        self._triangles = None
        self._drawn = None
        self._bsp_frame = None
        self.portal_view = "the scene declares no cells"  # what portal culling saw, once it ran

    def for_frame(self, scene):
        """A Prepared of ``scene`` (this scene at another width and height) sharing this one's world,
        Embree scenes, BSP tree, textures and environments: they depend on the camera's position only."""
        if not np.array_equal(scene.camera.eye_world, self.scene.camera.eye_world):
            raise ValueError("for_frame: the camera moved; build a new Prepared")
        return Prepared(scene, world=self.world, embree_path=self.embree_path, _shared=self._shared)

    @property
    def timings(self):
        return self._shared["timings"]

    def _built(self, name, build, key=None):
        """The shared structure ``name`` (of ``key``, for tables made per variant of a scene's materials),
        built on first use; its seconds add up under ``name`` in :attr:`timings`."""
        built = self._shared["built"]
        if (name, key) not in built:
            start = time.perf_counter()
            built[name, key] = build()
            self.timings[name] = self.timings.get(name, 0.0) + time.perf_counter() - start
        return built[name, key]

    @property
    def triangles(self):
        """The rasterizer's vertex stage (projected, culled, clipped triangles)."""
        if self._triangles is None:
            from castline.raster.clip import vertex_stage

            self._triangles = vertex_stage(self.world, self.scene.camera, self.closed)
        return self._triangles

    @property
    def drawn(self):
        """The vertex stage's triangles less those portal culling removes (all of them without cells)."""
        if self._drawn is None:
            self._drawn = self._portal_culled(self.triangles)
        return self._drawn

    def _portal_culled(self, tris):
        """``tris`` less the triangles portal culling removes (``tris`` itself in a scene without cells)."""
        from castline.culling import kept_triangles, portal_culling

        kept, self.portal_view = portal_culling(self.scene, self.world, tris)
        return kept_triangles(tris, kept) if self.scene.cells else tris

    @property
    def bsp_tree(self):
        """The scene's BSP tree (view-independent: built once, for every camera)."""
        from castline.raster.visibility import bsp_tree

        return self._built("BSP tree", lambda: bsp_tree(self.world))

    @property
    def bsp_frame(self):
        """The BSP tree's fragments projected for the scene's camera, portal culled, in both orders."""
        if self._bsp_frame is None:
            from dataclasses import replace

            from castline.raster.visibility import bsp_frame

            frame = bsp_frame(self.bsp_tree, self.world, self.scene.camera, self.closed)
            self._bsp_frame = replace(frame, back_to_front=self._portal_culled(frame.back_to_front))
        return self._bsp_frame

    def textures(self, scene):
        """The :class:`TextureTable` of ``scene`` (this scene or a variant of its materials), loaded once."""
        from castline.shading.texture_table import TextureTable

        key = tuple((name, m.model, m.shading, m.textures) for name, m in scene.materials.items())
        return self._built("textures", lambda: TextureTable(scene), key)

    def environment(self, scene):
        """The :class:`EnvironmentTable` of ``scene`` (its irradiance map only where a material needs it), loaded once."""
        from castline.shading.environment_table import EnvironmentTable

        env = scene.environment
        irradiance = any(m.environment.irradiance.any() for m in scene.materials.values())
        key = (None if env is None else (env.kind, env.files, env.world_from_environment.matrix.tobytes(),
                                         env.intensity, env.filter), tuple(scene.render.background), irradiance)
        return self._built("environment", lambda: EnvironmentTable(env, scene.render.background, irradiance=irradiance),
                           key)

    @property
    def embree_all(self):
        """An Embree scene of every face (none culled), for traced reflection and refraction rays."""
        from castline.raycast.embree import EmbreeWorld

        every_face = np.zeros_like(self.closed)
        return self._built("BVH of every face",
                           lambda: EmbreeWorld(self.world, self.scene.camera, every_face, path=self.embree_path))

    @property
    def embree(self):
        """The Embree scene of the world as the camera sees it (back faces of closed objects culled)."""
        from castline.raycast.embree import EmbreeWorld

        return self._built("BVH",
                           lambda: EmbreeWorld(self.world, self.scene.camera, self.closed, path=self.embree_path))


def visibility(scene, prepared, pipeline, *, progress=None, on_chunk=None, derivatives=False, statistics=None):
    """SurfaceSamples of ``scene`` from one pipeline ("raycast", "scanline", or "float64": the stress suite's
    brute-force float64 ray caster, :mod:`castline.raycast.exact`).

    The object-order pipeline resolves visibility with ``scene.render.visibility`` (z-buffer, painter,
    Warnock or BSP), traverses with ``scene.render.raster`` ("scanline" or "lee"), and records its culling
    counts and the algorithm's statistics in ``statistics`` (a dict) where given.
    ``on_chunk(samples, lo, hi)`` sees each finished range of samples, on the thread that found it.
    ``derivatives``: also the barycentrics' screen derivatives (texture footprints).
    """
    camera = scene.camera
    pattern = scene.render.pattern
    shape = (pattern.count, camera.height, camera.width)
    if pipeline == "raycast":
        from castline.raycast import trace_primary

        return trace_primary(prepared.world, camera, pattern, shape, closed=prepared.closed,
                             threads=scene.render.threads,
                             progress=progress, embree=prepared.embree, on_chunk=on_chunk, derivatives=derivatives)
    if pipeline == "scanline":
        from castline.raster import rasterize

        method = scene.render.visibility
        tris = prepared.drawn
        samples, visible = rasterize(prepared.world, camera, pattern, prepared.closed, algorithm=scene.render.raster,
                                     triangles=tris, fill_rule=scene.render.fill_rule, derivatives=derivatives,
                                     visibility=method, bsp=prepared.bsp_frame if method == "bsp" else None,
                                     on_chunk=on_chunk, depth_ties=scene.render.depth_ties,
                                     coverage=scene.render.coverage)
        if statistics is not None:
            statistics["faces"] = len(prepared.world.faces)
            statistics["culling"] = dict(tris.culled)  # per source face, whichever algorithm draws them
            statistics["visibility"] = visible.stats
            if visible.report is not None:
                statistics["painter"] = visible.report
        return samples
    if pipeline == "float64":
        from castline.raycast.exact import trace_float64

        return trace_float64(prepared.world, camera, pattern, prepared.closed, derivatives=derivatives)
    raise CastlineError(f"pipeline {pipeline!r} is not available")


def overlay_wireframe(scene, prepared, samples, image):
    """Draw the scene's triangle edges over ``image`` through sample 0's depth buffer."""
    from castline.raster.lines import draw_wireframe

    k, height, width = samples.shape
    depth = samples.screen_z.reshape(k, height, width)[0].astype(np.float64)
    draw_wireframe(image, prepared.triangles, depth, scene.camera,
                   offset=scene.render.line_depth_offset, color=scene.render.wire_color)


MAX_WHOLE_FRAME_SAMPLES = 2**26
"""The most samples a render that needs every sample at once may draw (about 100 bytes each)."""


def whole_frame_check(scene, reason):
    """Raise a one-line CastlineError where a frame too large to hold every sample of needs them all (``reason``)."""
    n = bands.frame_samples(scene)
    if n > MAX_WHOLE_FRAME_SAMPLES:
        camera = scene.camera
        raise CastlineError(f"{camera.width} x {camera.height} x {scene.render.pattern.count} = {n} samples: "
                            f"{reason} needs every sample of the frame at once, at most {MAX_WHOLE_FRAME_SAMPLES} "
                            "(about 100 bytes each); lower the resolution or spp")


def shader_of(scene, prepared, plan):
    """The :class:`Shader` a render with ``plan`` shades with, or None where the plan runs no shading."""
    if not plan.runs("shading"):
        return None
    return Shader(scene, prepared.world, prepared.textures(scene),
                  prepared.environment(scene) if plan.runs("environment") else None,
                  traced=plan.runs("traced reflection and refraction"))


def render(scene, *, pipeline=None, progress=None, prepared=None, band_samples=bands.BAND_SAMPLES,
           needs_samples=None):
    """Render ``scene`` with one pipeline.

    Parameters
    ----------
    scene : Scene
    pipeline : str, optional
        Overrides ``scene.render.pipeline`` ("raycast" or "scanline"; "float64" for the stress suite's
        reference).
    progress : callable(int) or None
        Receives the number of samples finished, for progress bars.
    prepared : Prepared, optional
        Reuse the scene's world geometry and acceleration structures; their
        build time is then left out of ``timings``.
    band_samples : int
        Frames of more samples are drawn in bands where the plan allows (:mod:`castline.bands`).
    needs_samples : str, optional
        What needs every sample (``"--gzpixel"``): the frame is then drawn whole.

    Returns
    -------
    RenderResult
    """
    pipeline = pipeline or scene.render.pipeline
    if pipeline == "both":
        raise CastlineError("render() draws one pipeline; use compare_pipelines() for 'both'")
    # the float64 reference runs the rasterizer's stages, but shades after visibility
    plan = build_plan(scene.with_overrides(pipeline="scanline" if pipeline == "float64" else pipeline))
    timings = {}
    start = time.perf_counter()
    if prepared is None:
        prepared = Prepared(scene)
        if pipeline == "raycast":
            prepared.embree  # noqa: B018 -- build the BVH inside the setup timing
        if plan.runs("traced reflection and refraction"):
            prepared.embree_all  # noqa: B018
        if plan.runs("BSP tree"):
            prepared.bsp_frame  # noqa: B018 -- build the tree inside the setup timing
        if plan.runs("textures"):
            prepared.textures(scene)  # load the texture files inside the setup timing
        if plan.runs("environment"):
            prepared.environment(scene)
        timings["setup"] = time.perf_counter() - start
    pattern = scene.render.pattern
    shader = shader_of(scene, prepared, plan)
    if needs_samples is None and bands.banded(scene, {pipeline: plan}, band_samples):
        frame = bands.draw_bands(scene, prepared, {pipeline: (plan, shader)}, progress=progress,
                                 band_samples=band_samples)
        timings.update(frame.timings[pipeline])
        return RenderResult(frame.images[pipeline], bands.tally_of(scene, frame.hits[pipeline]), pipeline, plan,
                            timings, frame.statistics[pipeline])
    whole_frame_check(scene, needs_samples or bands.whole_frame_reason(scene, plan, pipeline) or "this render")
    colors = np.empty((pattern.count * scene.camera.height * scene.camera.width, 3), np.float32)
    on_chunk = None
    # shade each chunk of samples on the worker thread that found it (the float64 reference returns them whole)
    if plan.runs("streamed shading") and pipeline != "float64":
        def on_chunk(samples, lo, hi):
            shader.shade_range(samples, colors, lo, hi)
    statistics = {}
    if plan.runs("transparency"):
        if pipeline == "float64":
            raise CastlineError("the float64 reference draws opaque scenes only (a material has opacity < 1)")
        samples = _blend_layers(scene, prepared, pipeline, plan, shader, colors, timings, statistics, progress)
    else:
        samples = _opaque(scene, prepared, pipeline, plan, shader, colors, on_chunk, timings, statistics, progress)
    start = time.perf_counter()
    image = resolve(colors, pattern, samples.shape, scene.render.reconstruction)
    timings["resolve"] = time.perf_counter() - start
    if plan.runs("wireframe"):
        start = time.perf_counter()
        overlay_wireframe(scene, prepared, samples, image)
        timings["wireframe"] = time.perf_counter() - start
    return RenderResult(image, samples, pipeline, plan, timings, statistics)


def _opaque(scene, prepared, pipeline, plan, shader, colors, on_chunk, timings, statistics, progress):
    """Visibility, shading and traced rays of one pipeline into ``colors``; returns its SurfaceSamples."""
    start = time.perf_counter()
    samples = visibility(scene, prepared, pipeline, progress=progress, on_chunk=on_chunk,
                         derivatives=plan.runs("uv derivatives"), statistics=statistics)
    timings["visibility+shading" if on_chunk else "visibility"] = time.perf_counter() - start
    start = time.perf_counter()
    if shader is None:
        colors[:] = scene.render.background
    elif on_chunk is None:
        shader.shade(samples, colors)
    if on_chunk is None:
        timings["shading"] = time.perf_counter() - start
    if plan.runs("traced reflection and refraction"):
        from castline.raycast.secondary import TracedEnvironment

        start = time.perf_counter()
        TracedEnvironment(scene, prepared, shader).add(samples, colors)
        timings["traced rays"] = time.perf_counter() - start
    return samples


def _blend_layers(scene, prepared, pipeline, plan, shader, colors, timings, statistics, progress):
    """Transparency: every layer found, shaded (and traced), blended into ``colors``; returns the nearest layer."""
    from castline import transparency

    start = time.perf_counter()
    derivatives = plan.runs("uv derivatives")
    if pipeline == "raycast":
        first = visibility(scene, prepared, pipeline, progress=progress, derivatives=derivatives)
        layers, reached, complete = transparency.ray_layers(scene, prepared, first)
    else:
        layers, reached, complete = transparency.raster_layers(scene, prepared, derivatives=derivatives)
        statistics["faces"] = len(prepared.world.faces)
        statistics["culling"] = dict(prepared.drawn.culled)
        progress and progress(layers[0].count)
    timings["visibility (layers)"] = time.perf_counter() - start
    start = time.perf_counter()
    shaded = []
    for layer in layers:
        color = np.empty_like(colors)
        if shader is None:
            color[:] = scene.render.background
        else:
            shader.shade(layer, color)
        if plan.runs("traced reflection and refraction"):
            from castline.raycast.secondary import TracedEnvironment

            TracedEnvironment(scene, prepared, shader).add(layer, color)
        shaded.append(color)
    colors[:] = transparency.blend(layers, reached, shaded, transparency.object_opacity(scene))
    timings["shading and blending"] = time.perf_counter() - start
    statistics["layers"] = {"layers": len(layers), "complete": complete}
    return layers[0]


def warm_up(scene, pipelines, prepared=None):
    """Render ``scene`` on an 8 x 6 frame first: the one-time costs of a first render, timed apart.

    Loading Embree and the libraries a stage imports lazily, and filling the
    mesh cache, happen here, so callers never report them as render time.
    With ``prepared`` (the Prepared the renders then use) the tiny frame
    shares its world, BVH and tables (:meth:`Prepared.for_frame`): they are
    built here, once, and ``prepared.timings`` says how long each took.

    Parameters
    ----------
    scene : Scene
    pipelines : iterable of {"raycast", "scanline"}
    prepared : Prepared, optional

    Returns
    -------
    float
        Seconds spent.
    """
    start = time.perf_counter()
    tiny = scene.with_overrides(width=8, height=6)
    for pipeline in pipelines:
        render(tiny, pipeline=pipeline, prepared=None if prepared is None else prepared.for_frame(tiny))
    return time.perf_counter() - start


def set_up(scene, pipelines):
    """The scene's :class:`Prepared` and the seconds its one-time costs took: the world built, then
    :func:`warm_up` (which builds the BVH and tables the ``pipelines`` need, and loads the libraries)."""
    start = time.perf_counter()
    prepared = Prepared(scene)
    warm_up(scene, pipelines, prepared)
    return prepared, time.perf_counter() - start


def built_text(prepared):
    """What ``prepared`` built and how long each took: ``"world 12 ms, BVH 40 ms"`` (those under
    half a millisecond, such as an empty texture table, left out)."""
    built = [f"{name} {seconds * 1e3:.0f} ms" for name, seconds in prepared.timings.items() if seconds >= 5e-4]
    return ", ".join(built) or "nothing over 1 ms"
