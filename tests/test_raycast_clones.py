"""The ray caster's vectorised batch kernels (src/core/raycast/simd/) under every clone this CPU runs.

A batch's primary rays and the rebuild of its hits are one body each, compiled as the scalar reference
(one lane at a time, ``-fno-tree-vectorize``) and as the SSE2, AVX2 and AVX-512 clones
(``castline._core.raycast_clones()`` lists the ones this CPU runs; ``set_raycast_clone`` or the
``CASTLINE_RAYCAST_CLONE`` variable picks one).  Each lane keeps the scalar order of operations, there is
no FMA (``-ffp-contract=off``), and division and square root are correctly rounded in every lane, so the
bound is 0 ulp: every clone gives the reference's ids and doubles, bit for bit (the golden outputs pin the
reference itself).  A clone this CPU lacks is skipped with its reason.
"""

import os
import subprocess
import sys

import pytest

from castline import _core, load_scene
from castline.render import Prepared, render, visibility
from conftest import ALL_CLONES, assert_clone_choice, camera_toml, clone_params, clone_switch

SUPPORTED = _core.raycast_clones()
use_clone = clone_switch(_core.raycast_clone, _core.set_raycast_clone)

# Far from the origin (origins relative to the frame), seen from an oblique, rolled camera (every matrix
# entry in play), with a jittered pattern, so no two lanes of a batch share a ray.
OBJECTS = """
[render]
pattern = "jitter"
spp = 4
[[lights]]
type = "directional"
direction = [-0.4, 0.5, -1]
color = [1, 1, 1]
[materials.m]
shading = "phong"
[[objects]]
primitive = "sphere"
material = "m"
transform = [{ translate = [1000.3, -499.8, 2000.1] }]
[[objects]]
primitive = "box"
material = "m"
transform = [{ translate = [1000, -501, 2000] }, { rotate_y = 25 }, { scale = [3, 0.5, 3] }]
"""
SAMPLE_FIELDS = ("hit", "object_id", "prim_id", "bary", "world_position", "z")


@pytest.fixture(scope="module", params=["int", "float"])
def oblique_scene(request, tmp_path_factory):
    path = tmp_path_factory.mktemp("raycast") / "oblique.toml"
    path.write_text(camera_toml(position="[1002.6, -498.0, 1995.6]", look_at="[1000.2, -500.4, 2000.0]",
                                width=53, height=37, fov=38.0, depth=request.param).replace(
                                    "up = [0, 1, 0]", "up = [0.3, 1, 0.2]") + OBJECTS)
    return load_scene(path)


def samples_of(result):
    return {name: getattr(result, name).copy() for name in SAMPLE_FIELDS if getattr(result, name, None) is not None}


@pytest.mark.parametrize("clone", clone_params(SUPPORTED))
def test_01_every_clone_traces_and_shades_the_references_bits(oblique_scene, clone, use_clone):
    prepared = Prepared(oblique_scene)
    ours = render(oblique_scene, pipeline="raycast", prepared=prepared)  # chunks, shaded as they come
    alone = visibility(oblique_scene, prepared, "raycast")  # visibility alone: the frame's tiles on the pool
    _core.set_raycast_clone("reference")
    reference = render(oblique_scene, pipeline="raycast", prepared=prepared)
    reference_alone = visibility(oblique_scene, prepared, "raycast")
    assert 0.2 < reference.samples.hit.mean() < 0.9  # hits and misses in most batches
    for name, expected in samples_of(reference.samples).items():
        assert getattr(ours.samples, name).tobytes() == expected.tobytes(), name
        assert getattr(alone, name).tobytes() == getattr(reference_alone, name).tobytes(), name
    assert ours.image.tobytes() == reference.image.tobytes()


def test_02_a_clone_the_cpu_does_not_run_is_refused_in_one_line():
    assert_clone_choice("raycast", "CASTLINE_RAYCAST_CLONE", "raycast_clone")
    env = dict(os.environ)
    env.pop("CASTLINE_RAYCAST_CLONE", None)  # unset: the widest clone this CPU runs
    done = subprocess.run([sys.executable, "-c", "import castline._core as c; print(c.raycast_clone())"], env=env,
                          capture_output=True, text=True)
    assert done.stdout.strip() == SUPPORTED[-1] and SUPPORTED[:2] == ["reference", "sse2"]
    assert set(SUPPORTED) <= set(ALL_CLONES)
