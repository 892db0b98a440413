"""Benchmark: this machine's ceilings, and castline's visibility as a share of Embree's own rate.

In the same run, round-robin, medians:

* memory bandwidth: a large numpy copy (bytes read plus bytes written per second);
* Embree's bare rate: the primary rays of the benchmark frame (an
  icosphere(subdivisions=6), 81,920 triangles, filling most of a 1024x1024
  frame, as ``bench_raycast.py``), generated once, then only intersected:
  ``rtcIntersect1`` per ray in a tight C++ loop of castline's extension
  (``_core.count_hits``), robust mode as castline builds its scenes, the same
  thread count, no rebuild, no shading;
* castline's visibility: the SurfaceSamples of the same frame (rays generated,
  intersected, hits rebuilt in float64), as ``render`` runs it, with the ray
  caster's widest clone (``_core.raycast_clone()``), and again with its scalar
  reference clone: what the vectorised batch kernels buy.

Prints each median, the rates in rays per second, and castline's visibility
rate as "N % of the bare Embree rate" (goal, issue 25: at least 85 %): the
median over rounds of bare time / castline time, each round timing the two
back to back, so that a host whose speed drifts between rounds moves both.
Run: ``python comparisons/bench_limits.py [--repeats 7] [--size 1024] [--json FILE]``.
"""

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import frame_rays, icosphere_scene, interleaved_times, machine_line, medians_of, paired_ratio  # noqa: E402

from castline import _core  # noqa: E402
from castline.render import Prepared, visibility  # noqa: E402
from castline.threads import thread_count  # noqa: E402

COPY_BYTES = 256 << 20  # per array: well beyond every cache level


def bandwidth_copy():
    """A callable copying COPY_BYTES between two numpy arrays, and the bytes it moves (read + write)."""
    source = np.ones(COPY_BYTES // 8)
    target = np.empty_like(source)
    return (lambda: np.copyto(target, source)), 2 * COPY_BYTES


def with_clone(clone, run):
    """``run`` under the ray caster's clone ``clone``, the clone in use restored after."""
    def timed():
        before = _core.raycast_clone()
        _core.set_raycast_clone(clone)
        try:
            run()
        finally:
            _core.set_raycast_clone(before)
    return timed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--subdivisions", type=int, default=6)
    parser.add_argument("--json", metavar="FILE", help="also write the medians and rates as JSON")
    args = parser.parse_args()
    print(machine_line())
    with tempfile.TemporaryDirectory() as tmp:
        scene = icosphere_scene(tmp, subdivisions=args.subdivisions, size=args.size)
    prepared = Prepared(scene)
    embree = prepared.embree
    if embree.direct is None:
        raise SystemExit(f"castline's direct Embree path is unavailable here ({embree.path}): no bare rate to take")
    origins, directions = frame_rays(scene, embree.origin)
    rays = len(origins)
    threads = thread_count()
    copy, moved = bandwidth_copy()
    hits = _core.count_hits(embree.direct.scene, origins, directions, threads)
    ours = visibility(scene, prepared, "raycast")
    if int(ours.hit.sum()) != hits:
        raise SystemExit(f"castline's visibility hit {int(ours.hit.sum())} samples, the bare loop {hits}: not the "
                         "same rays")
    print(f"scene: icosphere({args.subdivisions}), {len(prepared.world.faces):,} triangles, {args.size}x{args.size}, "
          f"{rays:,} primary rays, {hits / rays:.0%} hit; {threads} threads; Embree robust mode")
    print(f"ray caster clone: {_core.raycast_clone()} (of {', '.join(_core.raycast_clones())})")
    times = interleaved_times({
        "memory copy": copy,
        "bare Embree (rtcIntersect1)": lambda: _core.count_hits(embree.direct.scene, origins, directions, threads),
        "castline visibility": lambda: visibility(scene, prepared, "raycast"),
        "castline visibility, reference": with_clone("reference", lambda: visibility(scene, prepared, "raycast")),
    }, args.repeats)
    medians = medians_of(times)
    print(f"medians of {args.repeats}, round-robin:")
    for name, seconds in medians.items():
        print(f"  {name:<31} {seconds * 1e3:8.1f} ms")
    bandwidth = moved / medians["memory copy"] / 1e9
    bare = rays / medians["bare Embree (rtcIntersect1)"]
    castline = rays / medians["castline visibility"]
    share = paired_ratio(times, "bare Embree (rtcIntersect1)", "castline visibility")
    print(f"memory bandwidth (numpy copy, read + write): {bandwidth:.1f} GB/s")
    print(f"bare Embree rate: {bare / 1e6:.2f} M rays/s; castline visibility: {castline / 1e6:.2f} M rays/s")
    print(f"castline visibility: {share:.1%} of the bare Embree rate (goal: at least 85 %; the median of the "
          f"{args.repeats} rounds' ratios, each round timing both back to back)")
    scalar = paired_ratio(times, "bare Embree (rtcIntersect1)", "castline visibility, reference")
    print(f"with the scalar reference clone: {scalar:.1%} of the bare Embree rate")
    if args.json:
        Path(args.json).write_text(json.dumps({
            "machine": machine_line(), "repeats": args.repeats, "threads": threads, "rays": rays,
            "medians_s": medians, "bandwidth_GBps": bandwidth, "bare_rays_per_s": bare,
            "castline_rays_per_s": castline, "share_of_bare": share, "raycast_clone": _core.raycast_clone(),
            "share_of_bare_reference_clone": scalar}, indent=2))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
