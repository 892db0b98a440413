"""Benchmark: castline's ray-cast frame against bare embreex and Mitsuba 3.

An icosphere(subdivisions=6) (81,920 triangles) fills most of a 1024x1024
frame, classic Phong with two lights.  In the same run:

* castline: the whole frame (ray generation, intersection on all cores,
  shading, resolve);
* (a) one ``embreex`` ``scene.run`` over the same rays on one thread;
* (b) Mitsuba 3 (llvm_ad_rgb where usable, else scalar_rgb) rendering the same
  view: diffuse BSDF, one directional light, ``direct`` integrator, 1 spp.

Prints medians of several runs, timed round-robin so all three see the same
machine load; first-call (compile) times separately.
Run: ``python comparisons/bench_raycast.py [--repeats 7] [--size 1024]``.
"""

import argparse
import dataclasses
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import icosphere_scene, interleaved_medians, machine_line  # noqa: E402

from castline import render  # noqa: E402
from castline.render import Prepared  # noqa: E402
from castline.raycast import camera_rays  # noqa: E402
from castline.raycast.embree import EmbreeWorld  # noqa: E402
from castline.sampling import sample_positions  # noqa: E402


def mitsuba_frame(scene, world):
    """A callable rendering the same view in Mitsuba (diffuse, the first light only), and the variant."""
    from castline.reference.mitsuba import build_mitsuba_scene, load_mitsuba, render_mitsuba

    mi, variant = load_mitsuba()
    one_light = dataclasses.replace(scene, lights=scene.lights[:1])
    mi_scene = build_mitsuba_scene(mi, one_light, world)
    return (lambda: render_mitsuba(mi, one_light, world, mi_scene=mi_scene)), variant


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--subdivisions", type=int, default=6)
    args = parser.parse_args()
    print(machine_line())
    with tempfile.TemporaryDirectory() as tmp:
        scene = icosphere_scene(tmp, subdivisions=args.subdivisions, size=args.size)
    start = time.perf_counter()
    prepared = Prepared(scene)
    prepared.embree  # noqa: B018
    print(f"castline setup (world geometry + Embree BVH, once per scene): {time.perf_counter() - start:.3f} s")
    world = prepared.world
    n_rays = args.size * args.size
    print(f"scene: icosphere({args.subdivisions}), {len(world.faces):,} triangles, "
          f"{args.size}x{args.size}, classic Phong, 2 directional lights + ambient")

    start = time.perf_counter()
    first = render(scene, prepared=prepared)
    print(f"castline first frame (includes numba compile or cache load): {time.perf_counter() - start:.3f} s, "
          f"{first.samples.hit.mean():.0%} of samples hit")
    camera = scene.camera
    positions = sample_positions(scene.render.pattern, camera.width, camera.height, camera.pixel_center)
    embree = EmbreeWorld(world, camera, prepared.closed)
    origins, directions = camera_rays(camera, positions.reshape(-1, 2), frame=embree.origin)
    origins, directions = origins.astype(np.float32), directions.astype(np.float32)
    frame, variant = mitsuba_frame(scene, world)
    from castline.reference.mitsuba import translation_notes

    for note in translation_notes(scene):
        print(f"(b) mitsuba reference: {note}")
    start = time.perf_counter()
    frame()
    print(f"(b) mitsuba {variant} first call (kernel compile): {time.perf_counter() - start:.3f} s")
    results = {}

    def castline_frame():
        results["last"] = render(scene, prepared=prepared)

    medians = interleaved_medians({
        "castline": castline_frame,
        "embreex": lambda: embree.scene.run(origins, directions, output=1),
        "mitsuba": frame,
    }, args.repeats)
    t_castline, t_embree, t_mitsuba = medians["castline"], medians["embreex"], medians["mitsuba"]
    stages = ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in results["last"].timings.items())
    print(f"timed round-robin, {args.repeats} repeats each; medians:")
    print(f"castline frame            {t_castline * 1e3:8.1f} ms  ({n_rays / t_castline / 1e6:5.1f} Mrays/s; "
          f"last: {stages})")
    print(f"(a) embreex scene.run 1T  {t_embree * 1e3:8.1f} ms  ({n_rays / t_embree / 1e6:5.1f} Mrays/s)")
    print(f"(b) mitsuba {variant:<12}  {t_mitsuba * 1e3:8.1f} ms  (diffuse, 1 directional, direct, 1 spp)")
    print(f"ratio castline / (a) embreex 1T: {t_castline / t_embree:.2f}  (goal <= 1)")
    print(f"ratio castline / (b) mitsuba:    {t_castline / t_mitsuba:.2f}  (goal <= 1.5)")


if __name__ == "__main__":
    main()
