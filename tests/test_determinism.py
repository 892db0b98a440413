"""Determinism: every shipped scene, every pipeline, identical bytes with 1 and 2 threads in fresh processes.

Identical bytes of the samples (ids, depth, barycentrics, world points), the
image, and the PNG and EXR files written from it.

Each run is a fresh interpreter (nothing cached in memory), with numba's pool
and the ray caster's worker threads both set to 1 or both to 2.  The ray
caster is given chunks small enough that every scene is split into several,
so the thread count really changes who traces what.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

SCENES = Path(__file__).resolve().parents[1] / "scenes"

RUN = """
import dataclasses, hashlib, json, sys
import numpy as np
import tempfile
from pathlib import Path
import castline.raycast.trace as trace
from castline import load_scene, render
from castline.film import write_image

threads = int(sys.argv[1])
chunks, calls = trace.run_chunks, []


def small_chunks(task, n, **kw):  # several chunks per frame, so threads share the work
    calls.append(n)
    return chunks(task, n, **{**kw, "chunk": 4096})


trace.run_chunks = small_chunks
out = {}
for path in sys.argv[2:]:
    scene = load_scene(path).with_overrides(width=96, height=72)
    scene = dataclasses.replace(scene, render=dataclasses.replace(scene.render, threads=threads))
    for pipeline, raster in (("scanline", "lee"), ("scanline", "scanline"), ("raycast", "scanline")):
        r = render(scene.with_overrides(raster=raster), pipeline=pipeline)
        s = r.samples
        h = hashlib.sha256()
        for array in (s.prim_id, s.object_id, s.screen_z, s.bary, s.world_position, r.image):
            h.update(np.ascontiguousarray(array).tobytes())
        with tempfile.TemporaryDirectory() as folder:  # and the files a user gets
            for suffix in (".png", ".exr"):
                write_image(Path(folder) / f"image{suffix}", r.image)
                h.update((Path(folder) / f"image{suffix}").read_bytes())
        out[f"{path}:{pipeline}-{raster}"] = h.hexdigest()
assert calls and min(calls) > 4096, calls
print(json.dumps(out))
"""


def digests(threads, paths):
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
    done = subprocess.run([sys.executable, "-c", RUN, str(threads), *map(str, paths)], env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_01_every_scene_and_pipeline_gives_identical_bytes_with_1_and_2_threads_in_fresh_processes():
    paths = sorted(SCENES.glob("*.toml"))
    assert len(paths) >= 8
    one, two, again = digests(1, paths), digests(2, paths), digests(2, paths)
    assert len(one) == 3 * len(paths)
    assert one == two == again
