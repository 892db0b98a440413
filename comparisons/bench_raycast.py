"""Benchmark: castline's ray-cast frame against bare embreex and Mitsuba 3.

An icosphere(subdivisions=6) (81,920 triangles) fills most of a 1024x1024
frame, classic Phong with two lights.  In the same run:

* castline: the whole frame (ray generation, intersection on all cores,
  shading, resolve), through each Embree path: Embree's C API from castline's
  compiled core (the default where it loads) and embreex's ``run``;
* castline visibility alone (the SurfaceSamples of the frame), both paths;
* (a) one ``embreex`` ``scene.run`` over the same rays on one thread;
* (b) Mitsuba 3 (llvm_ad_rgb where usable, else scalar_rgb) rendering the same
  view: diffuse BSDF, one directional light, ``direct`` integrator, 1 spp;
* (c) Mitsuba's ``aov`` integrator (positions only: visibility alone).

Prints medians of several runs, timed round-robin so all see the same
machine load; first-call (compile) times separately; every ratio.
Run: ``python comparisons/bench_raycast.py [--repeats 7] [--size 1024] [--json FILE]``.
"""

import argparse
import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import frame_rays, icosphere_scene, interleaved_times, machine_line, medians_of, paired_ratio  # noqa: E402

from castline import _core, render  # noqa: E402
from castline.render import Prepared, visibility  # noqa: E402


def mitsuba_frame(scene, world):
    """A callable rendering the same view in Mitsuba (diffuse, the first light only), and the variant."""
    from castline.reference.mitsuba import build_mitsuba_scene, load_mitsuba, render_mitsuba

    mi, variant = load_mitsuba()
    one_light = dataclasses.replace(scene, lights=scene.lights[:1])
    mi_scene = build_mitsuba_scene(mi, one_light, world)
    aov = build_mitsuba_scene(mi, one_light, world, integrator={"type": "aov", "aovs": "p:position"})
    return ((lambda: render_mitsuba(mi, one_light, world, mi_scene=mi_scene)),
            (lambda: render_mitsuba(mi, one_light, world, mi_scene=aov)), variant)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--subdivisions", type=int, default=6)
    parser.add_argument("--json", metavar="FILE", help="also write the medians and ratios as JSON")
    args = parser.parse_args()
    print(machine_line())
    print(f"ray caster clone: {_core.raycast_clone()} (of {', '.join(_core.raycast_clones())}); "
          f"shading clone: {_core.shading_clone()}")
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

    embreex_prepared = Prepared(scene, world=world, embree_path="embreex")
    embreex_prepared.embree  # noqa: B018
    paths = {"direct": prepared, "embreex": embreex_prepared}
    print(f"castline Embree path: {prepared.embree.path}")
    for name, p in paths.items():
        start = time.perf_counter()
        first = render(scene, prepared=p)
        print(f"castline first frame, {name} path (includes the one-time costs): "
              f"{time.perf_counter() - start:.3f} s, {first.samples.hit.mean():.0%} of samples hit")
    embree = embreex_prepared.embree
    origins, directions = frame_rays(scene, embree.origin)
    frame, aov, variant = mitsuba_frame(scene, world)
    from castline.reference.mitsuba import translation_notes

    for note in translation_notes(scene):
        print(f"(b) mitsuba reference: {note}")
    for name, call in (("direct", frame), ("aov", aov)):
        start = time.perf_counter()
        call()
        print(f"mitsuba {variant} {name} first call (kernel compile): {time.perf_counter() - start:.3f} s")
    results = {}

    def castline_frame(p, key):
        results[key] = render(scene, prepared=p)

    times = interleaved_times({
        "castline": lambda: castline_frame(prepared, "castline"),
        "castline (embreex path)": lambda: castline_frame(embreex_prepared, "castline (embreex path)"),
        "visibility": lambda: visibility(scene, prepared, "raycast"),
        "visibility (embreex path)": lambda: visibility(scene, embreex_prepared, "raycast"),
        "embreex run 1T": lambda: embree.scene.run(origins, directions, output=1),
        "mitsuba direct": frame,
        "mitsuba aov": aov,
    }, args.repeats)
    medians = medians_of(times)
    print(f"timed round-robin, {args.repeats} repeats each; medians:")
    for name, seconds in medians.items():
        stages = ""
        if name in results:
            stages = "; last: " + ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in results[name].timings.items())
        print(f"  {name:<26} {seconds * 1e3:8.1f} ms  ({n_rays / seconds / 1e6:5.1f} Mrays/s{stages})")
    # each ratio: the median over rounds of the two times taken in the same round (a drifting host moves both)
    ratios = {
        "castline / mitsuba direct (goal <= 0.8)": paired_ratio(times, "castline", "mitsuba direct"),
        "castline / embreex run 1T (goal <= 0.5)": paired_ratio(times, "castline", "embreex run 1T"),
        "visibility / mitsuba aov (goal <= 1.0)": paired_ratio(times, "visibility", "mitsuba aov"),
        "castline direct / embreex path": paired_ratio(times, "castline", "castline (embreex path)"),
        "visibility direct / embreex path": paired_ratio(times, "visibility", "visibility (embreex path)"),
    }
    for name, ratio in ratios.items():
        print(f"ratio {name}: {ratio:.2f} (median of the rounds' ratios)")
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": machine_line(), "variant": variant, "size": args.size,
                                               "triangles": int(len(world.faces)), "repeats": args.repeats,
                                               "medians_s": medians, "ratios": ratios}, indent=2))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
