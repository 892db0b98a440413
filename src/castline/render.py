"""One render: plan -> visibility (either pipeline) -> shared shading -> film."""

import time
from dataclasses import dataclass, field

import numpy as np

from castline.errors import CastlineError
from castline.film import resolve
from castline.plan import build_plan
from castline.sampling import sample_positions
from castline.shading.classic import shade_classic
from castline.world import build_world


@dataclass
class RenderResult:
    """What a render produced.

    Attributes
    ----------
    image : (height, width, 3) float32
    samples : SurfaceSamples
    pipeline : str
    plan : Plan
    timings : dict of str -> float
        Seconds per stage.
    """

    image: np.ndarray
    samples: object
    pipeline: str
    plan: object
    timings: dict = field(default_factory=dict)


class Prepared:
    """Per-scene work that does not depend on the frame: world geometry and accelerators.

    Built once and reused across frames (benchmarks, sweeps); the Embree BVH
    is built on first use, so the rasterizer never pays for it.
    """

    def __init__(self, scene):
        self.scene = scene
        self.world = build_world(scene)
        self._embree = None

    @property
    def embree(self):
        if self._embree is None:
            from castline.raycast.embree import EmbreeWorld

            self._embree = EmbreeWorld(self.world)
        return self._embree


def visibility(scene, prepared, pipeline, *, progress=None):
    """SurfaceSamples of ``scene`` from one pipeline ("raycast", "scanline" or "lee")."""
    camera = scene.camera
    pattern = scene.render.pattern
    shape = (pattern.count, camera.height, camera.width)
    positions = sample_positions(pattern, camera.width, camera.height, camera.pixel_center).reshape(-1, 2)
    if pipeline == "raycast":
        from castline.raycast import trace_primary

        return trace_primary(prepared.world, camera, positions, shape, threads=scene.render.threads,
                             progress=progress, embree=prepared.embree)
    if pipeline in ("scanline", "lee"):
        from castline.raster import rasterize

        closed = np.array([o.closed for o in scene.objects])
        return rasterize(prepared.world, camera, pattern, closed, algorithm=pipeline)
    raise CastlineError(f"pipeline {pipeline!r} is not available")


def shade_and_resolve(scene, world, samples):
    """The shared back end: shade the visible samples, then resolve pixels."""
    colors = np.empty((samples.count, 3))
    colors[:] = scene.render.background
    shade_classic(scene, world, samples, colors)
    return resolve(colors, scene.render.pattern, samples.shape)


def render(scene, *, pipeline=None, progress=None, prepared=None):
    """Render ``scene`` with one pipeline.

    Parameters
    ----------
    scene : Scene
    pipeline : str, optional
        Overrides ``scene.render.pipeline`` ("raycast", "scanline", "lee").
    progress : callable(int) or None
        Receives the number of samples finished, for progress bars.
    prepared : Prepared, optional
        Reuse the scene's world geometry and acceleration structures; their
        build time is then left out of ``timings``.

    Returns
    -------
    RenderResult
    """
    pipeline = pipeline or scene.render.pipeline
    if pipeline == "both":
        raise CastlineError("render() draws one pipeline; use compare_pipelines() for 'both'")
    plan = build_plan(scene.with_overrides(pipeline=pipeline))
    timings = {}
    start = time.perf_counter()
    if prepared is None:
        prepared = Prepared(scene)
        if pipeline == "raycast":
            prepared.embree  # noqa: B018 -- build the BVH inside the setup timing
        timings["setup"] = time.perf_counter() - start
    start = time.perf_counter()
    samples = visibility(scene, prepared, pipeline, progress=progress)
    timings["visibility"] = time.perf_counter() - start
    start = time.perf_counter()
    image = shade_and_resolve(scene, prepared.world, samples)
    timings["shade+resolve"] = time.perf_counter() - start
    return RenderResult(image, samples, pipeline, plan, timings)
