"""One render: plan -> visibility (either pipeline) -> shared shading -> film."""

import time
from dataclasses import dataclass, field

import numpy as np

from castline.errors import CastlineError
from castline.film import resolve
from castline.plan import build_plan
from castline.sampling import sample_positions
from castline.shading.classic import shade_classic
from castline.shading.interpolate import attribute_weights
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


def visibility(scene, world, pipeline, *, progress=None):
    """SurfaceSamples of ``scene`` from one pipeline ("raycast", "scanline" or "lee")."""
    camera = scene.camera
    pattern = scene.render.pattern
    shape = (pattern.count, camera.height, camera.width)
    positions = sample_positions(pattern, camera.width, camera.height, camera.pixel_center).reshape(-1, 2)
    if pipeline == "raycast":
        from castline.raycast import trace_primary

        return trace_primary(world, camera, positions, shape, threads=scene.render.threads, progress=progress)
    raise CastlineError(f"pipeline {pipeline!r} is not available")


def shade_and_resolve(scene, world, samples):
    """The shared back end: interpolate, shade the visible samples, resolve pixels."""
    face = world.global_face(samples.object_id[samples.hit], samples.prim_id[samples.hit])
    weights = attribute_weights(samples.bary[samples.hit], face, world, scene.camera,
                                scene.render.interpolation)
    colors = shade_classic(scene, world, samples, face, weights)
    return resolve(colors, samples.hit, scene.render.background, scene.render.pattern, samples.shape)


def render(scene, *, pipeline=None, progress=None, world=None):
    """Render ``scene`` with one pipeline.

    Parameters
    ----------
    scene : Scene
    pipeline : str, optional
        Overrides ``scene.render.pipeline`` ("raycast", "scanline", "lee").
    progress : callable(int) or None
        Receives the number of samples finished, for progress bars.
    world : WorldMesh, optional
        Reuse prepared world geometry.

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
    world = world or build_world(scene)
    timings["setup"] = time.perf_counter() - start
    start = time.perf_counter()
    samples = visibility(scene, world, pipeline, progress=progress)
    timings["visibility"] = time.perf_counter() - start
    start = time.perf_counter()
    image = shade_and_resolve(scene, world, samples)
    timings["shade+resolve"] = time.perf_counter() - start
    return RenderResult(image, samples, pipeline, plan, timings)
