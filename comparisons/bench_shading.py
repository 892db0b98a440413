"""Benchmark: ns per shaded hit, the scalar reference against the vectorised clones, one core.

The shading pass over the hits of one ray-cast frame (an icosphere, classic
Phong, two directional lights + ambient: the ``bench_raycast.py`` scene) is
run on the calling thread (``Shader.shade_range``: one core) under each
shading clone this CPU runs (``castline._core.shading_clones()``):

* ``reference``: the lanes' body compiled one lane at a time
  (``-fno-tree-vectorize``), the tested scalar reference;
* ``sse2``, ``avx2``, ``avx512f``: the same body auto-vectorised for 2, 4 or
  8 doubles (src/core/shading/simd/).

Three stages are timed per clone, all round-robin in one run, medians of
``--repeats``, in the calling thread's CPU time (``time.thread_time``: on a
shared machine the time the thread waits for a core does not count):

* ``pass``: the whole of ``_core.shade_samples`` (the tile gather, the
  lanes, the scatter into the output; scalar code outside the lanes, the
  same in every clone);
* ``lanes``: the kernel alone over the same hits, gathered into its lanes
  once beforehand (``_core.phong_batch``), which is the code the clones
  vectorise (its reads of the mesh's normals and of the lanes still come
  from memory);
* ``hot``: as many kernel calls, each on the lanes of the fullest call (64
  lanes where a tile is all sphere), so the lanes and the mesh rows they
  read stay in cache: the arithmetic alone (per hit of those calls).

The same frame is then shaded with a Blinn-Phong, a GGX and a Disney material
(``MODELS``): ``lanes`` and ``hot`` of each (``lanes ggx`` and so on), in the
same round-robin.  Each clone's colours are checked to be the reference's bit
for bit before any timing, for every model.  The printed ratios are
reference / clone per hit.

Run: ``nice -n -10 python comparisons/bench_shading.py [--repeats 7] [--size 512] [--json FILE]``.
"""

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import icosphere_scene, interleaved_medians, machine_line  # noqa: E402

from castline import _core, render  # noqa: E402
from castline.render import Prepared  # noqa: E402
from castline.shading.models import MODEL_IDS  # noqa: E402
from castline.shading.shader import Shader  # noqa: E402

# The BRDF models timed beside the classic one: the material's keys (TOML values) on the same sphere.
MODELS = {
    "blinn_phong": {"model": '"blinn_phong"', "kd": "[0.15, 0.25, 0.5]", "ks": "[0.5, 0.5, 0.5]", "exponent": "32"},
    "ggx": {"model": '"ggx"', "roughness": "0.3", "eta": "[0.143036, 0.375307, 1.44205]",
            "k": "[3.983, 2.38556, 1.60336]"},
    "disney": {"model": '"disney"', "base_color": "[0.82, 0.67, 0.16]", "roughness": "0.4", "metallic": "0.2",
               "specular": "0.5", "sheen": "0.3", "clearcoat": "0.5", "anisotropic": "0.3"},
}


def shading_pass(shader, samples, out, clone):
    """A callable shading every sample of ``samples`` into ``out`` on this thread with ``clone``."""
    def run():
        _core.set_shading_clone(clone)
        shader.shade_range(samples, out, 0, samples.count)
    return run


def lanes_only(batch, shader, clone, hot=False):
    """A callable running ``clone``'s kernel over every lane of ``batch`` (``hot``: its first lanes again)."""
    return lambda: batch.shade(shader.mesh, shader.lighting, clone, hot)


def frame(tmp, args, material=None):
    """The benchmark frame's samples and its shader (``material``: MODELS' keys, or classic Phong)."""
    scene = icosphere_scene(tmp, subdivisions=args.subdivisions, size=args.size, material=material)
    prepared = Prepared(scene)
    return scene, prepared, render(scene, prepared=prepared).samples, Shader(scene, prepared.world)


def check_clones(shader, samples, clones, name):
    """Shade ``samples`` under every clone; exit unless each gives the reference's bits."""
    outputs = {c: np.empty((samples.count, 3)) for c in clones}
    for clone in clones:
        shading_pass(shader, samples, outputs[clone], clone)()
    for clone in clones:
        if not np.array_equal(outputs[clone].view(np.uint64), outputs["reference"].view(np.uint64)):
            raise SystemExit(f"{name}: the {clone} clone's colours differ from the reference's")
    return outputs


def lanes_batch(shader, samples, hits, model=0):
    """``_core.phong_batch`` of model ``model``'s lanes; exit unless it holds every hit."""
    batch = _core.phong_batch(shader.mesh, shader.lighting, samples.object_id, samples.prim_id, samples.bary,
                              samples.world_position, model)
    if batch.hits != hits:
        raise SystemExit(f"the lanes hold {batch.hits:,} hits, the frame {hits:,}")
    return batch


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--size", type=int, default=512, help="frame width and height in pixels")
    parser.add_argument("--subdivisions", type=int, default=6, help="icosphere subdivisions")
    parser.add_argument("--json", metavar="FILE", help="also write the medians as JSON")
    args = parser.parse_args()
    print(machine_line())
    clones = _core.shading_clones()
    before = _core.shading_clone()
    with tempfile.TemporaryDirectory() as tmp:
        scene, prepared, samples, shader = frame(tmp, args)
        models = {name: frame(tmp, args, keys)[2:] for name, keys in MODELS.items()}
    hits = int((samples.object_id >= 0).sum())
    print(f"scene: icosphere({args.subdivisions}), {len(prepared.world.faces):,} triangles, {args.size}x{args.size}, "
          f"classic Phong, 2 directional lights + ambient; {hits:,} hits of {samples.count:,} samples; "
          f"then the same frame with a {', a '.join(MODELS)} material")
    outputs = check_clones(shader, samples, clones, "classic")
    for name, (model_samples, model_shader) in models.items():
        check_clones(model_shader, model_samples, clones, name)
    print(f"clones this CPU runs: {', '.join(clones)}; colours bit for bit the reference's: yes (every model)")
    batch = lanes_batch(shader, samples, hits)
    batches = {name: (lanes_batch(model_shader, model_samples, hits, MODEL_IDS[name]), model_shader)
               for name, (model_samples, model_shader) in models.items()}
    functions, counted = {}, {}
    for clone in clones:
        functions[f"pass {clone}"] = shading_pass(shader, samples, outputs[clone], clone)
        functions[f"lanes {clone}"] = lanes_only(batch, shader, clone)
        functions[f"hot {clone}"] = lanes_only(batch, shader, clone, hot=True)
        counted.update({f"pass {clone}": hits, f"lanes {clone}": hits, f"hot {clone}": batch.hot_hits})
        for name, (model_batch, model_shader) in batches.items():
            functions[f"lanes {name} {clone}"] = lanes_only(model_batch, model_shader, clone)
            functions[f"hot {name} {clone}"] = lanes_only(model_batch, model_shader, clone, hot=True)
            counted.update({f"lanes {name} {clone}": hits, f"hot {name} {clone}": model_batch.hot_hits})
    start = time.perf_counter()
    medians = interleaved_medians(functions, args.repeats, clock=time.thread_time)
    _core.set_shading_clone(before)
    print(f"medians of {args.repeats}, round-robin, one core, thread CPU time ({time.perf_counter() - start:.1f} s); "
          f"load average {', '.join(f'{x:.1f}' for x in os.getloadavg())}:")
    ns = {name: seconds / counted[name] * 1e9 for name, seconds in medians.items()}
    stages = list(dict.fromkeys(name.rsplit(" ", 1)[0] for name in medians))
    for stage in stages:
        for clone in clones:
            name = f"{stage} {clone}"
            print(f"  {name:<28} {medians[name] * 1e3:8.2f} ms  {ns[name]:6.1f} ns per hit  "
                  f"reference / this: {ns[f'{stage} reference'] / ns[name]:.2f}x")
    widest = clones[-1]
    for stage in stages:
        print(f"{stage}: the widest clone ({widest}) {ns[f'{stage} reference'] / ns[f'{stage} {widest}']:.2f}x "
              f"faster per hit than the scalar reference")
    if args.json:
        Path(args.json).write_text(json.dumps({
            "machine": machine_line(), "size": args.size, "subdivisions": args.subdivisions, "hits": hits,
            "hot_hits": batch.hot_hits, "repeats": args.repeats, "medians_s": medians, "ns_per_hit": ns},
            indent=2))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
