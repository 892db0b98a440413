"""Real meshes (../shared/data): watertight coverage on Spot, cross-pipeline agreement on the bunny,
and determinism across NUMBA_NUM_THREADS in fresh processes."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from castline.compare import compare_pipelines
from castline.raster.pipeline import traverse
from castline.render import Prepared
from conftest import camera_toml

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
needs_data = pytest.mark.skipif(not (DATA / "spot.obj").is_file(), reason=f"shared meshes not found in {DATA}")

MESH = """
[render]
spp = {spp}
[[lights]]
type = "directional"
direction = [-0.3, 0.6, -0.7]
color = [0.9, 0.9, 0.9]
space = "world"
[materials.m]
shading = "phong"
[[objects]]
mesh = "{mesh}"
material = "m"
closed = {closed}
transform = [{transform}]
"""

SPOT = dict(mesh=DATA / "spot.obj", transform="{ scale = 3.5 }, { rotate_y = 140 }")
BUNNY = dict(mesh=DATA / "stanford-bunny.obj", transform="{ scale = 38 }, { translate = [0.017, -0.11, 0] }")


def mesh_scene(scene_from, *, mesh, transform, closed="false", spp=1, **camera):
    return scene_from(camera_toml(**camera) + MESH.format(mesh=mesh, transform=transform, closed=closed, spp=spp))


@needs_data
@pytest.mark.parametrize("algorithm", ["scanline", "lee"])
def test_01_spot_is_watertight_every_sample_is_covered_an_even_number_of_times(scene_from, algorithm):
    # Spot is closed (genus 0): every ray enters as often as it leaves, so without culling each
    # sample is covered 0, 2, 4, ... times; a crack or a double-drawn shared edge makes it odd.
    scene = mesh_scene(scene_from, **SPOT, width=120, height=90, spp=4, pixel_center="half")
    counts, _ = traverse(Prepared(scene).triangles, scene.camera, scene.render.pattern,
                         algorithm=algorithm, count=True)
    assert (counts % 2 == 0).all()
    assert (counts >= 2).sum() > 5000 and counts.max() >= 4  # non-convex: several layers somewhere


@needs_data
@pytest.mark.slow
@pytest.mark.parametrize("pixel_center", ["integer", "half"])
def test_02_bunny_visibility_agrees_with_embree_except_edge_ties(scene_from, pixel_center):
    scene = mesh_scene(scene_from, **BUNNY, width=160, height=120, pixel_center=pixel_center)
    comparison = compare_pipelines(scene)
    a = comparison.raycast.samples
    assert a.hit.mean() > 0.3
    assert comparison.differing_samples == comparison.tie_samples
    # 69k triangles at 160x120: about 3.6 triangles per hit pixel, so many samples lie near edges.
    assert comparison.differing_samples < 0.01 * a.count


RUN = """
import json, sys, hashlib, numpy as np
from castline import load_scene, render
scene = load_scene(sys.argv[1])
out = {}
for pipeline, raster in (("scanline", "lee"), ("scanline", "scanline"), ("raycast", "scanline")):
    r = render(scene.with_overrides(raster=raster), pipeline=pipeline)
    s = r.samples
    h = hashlib.sha256()
    for array in (s.prim_id, s.object_id, s.screen_z, s.bary, r.image):
        h.update(np.ascontiguousarray(array).tobytes())
    out[pipeline + "-" + raster] = h.hexdigest()
print(json.dumps(out))
"""


@needs_data
@pytest.mark.slow
def test_03_identical_results_with_numba_num_threads_1_and_2(write_scene):
    path = write_scene(camera_toml(width=96, height=72) + MESH.format(spp=4, closed="true", **SPOT))
    digests = []
    for threads in ("1", "2"):
        env = dict(os.environ, NUMBA_NUM_THREADS=threads)
        done = subprocess.run([sys.executable, "-c", RUN, str(path)], env=env, capture_output=True, text=True,
                              check=True)
        digests.append(json.loads(done.stdout.strip().splitlines()[-1]))
    assert digests[0] == digests[1]
