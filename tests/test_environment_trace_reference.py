"""The ray caster's traced glass against Mitsuba's ``dielectric`` under ``path``, and what the refraction map costs.

A glass ball (ior 1.5, Schlick Fresnel between reflect = refract = 1) in
the procedural sky, 64 x 48 pixels at 4 spp.  Mitsuba's path tracer picks
reflection or refraction at random at each interface, so its image
converges as 1 / sqrt(spp) to the exact two-interface (and more) sum,
which castline's trace computes deterministically (every branch, up to 8
bounces).  What remains between them:

* Schlick against the exact dielectric Fresnel: at most 0.036 in F (at
  cos = 0.09, a thin rim), times the contrast between the reflected and
  the refracted radiance (below 1 in this sky) -- the largest term;
* the sample positions (castline's regular 2 x 2 grid, Mitsuba's jittered
  strata), which move edges of the sky's checks within a pixel: 2e-3 RMSE
  on the background alone (measured) and more behind the lens, which magnifies;
* Mitsuba's noise at 1024 spp: sigma about F (1 - F) |L_R - L_T| ~ 0.1 per
  sample, so 0.003 per pixel.

Together these stay below 0.02 RMSE over the ball's interior pixels; the
single-lookup refraction map (one interface) is off by 0.18 there.
"""

import dataclasses

import numpy as np
import pytest

from castline import load_scene
from castline.reference.cache import mitsuba_reference
from castline.render import Prepared, render

pytest.importorskip("mitsuba")


@pytest.fixture(scope="module", autouse=True)
def llvm():
    from castline.reference.mitsuba import load_mitsuba

    if not load_mitsuba()[1].startswith("llvm"):
        pytest.skip("castline_local and 1024-spp path references need an llvm variant of Mitsuba")

ROOT = __import__("pathlib").Path(__file__).resolve().parent.parent


@pytest.fixture(autouse=True)
def reference_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def glass():
    scene = load_scene(ROOT / "scenes" / "glass-sphere.toml").with_overrides(width=64, height=48, spp=4,
                                                                              pipeline="raycast")
    materials = dict(scene.materials)
    g = materials["glass"]
    materials["glass"] = dataclasses.replace(g, environment=dataclasses.replace(g.environment, ior=np.full(3, 1.5)))
    return dataclasses.replace(scene, materials=materials)


def rmse(a, b, mask):
    return float(np.sqrt(np.mean((np.asarray(a, np.float64) - b)[mask] ** 2)))


@pytest.mark.slow
def test_01_traced_glass_converges_toward_mitsubas_dielectric_and_the_map_does_not():
    scene = glass()
    prepared = Prepared(scene)
    traced = render(scene.with_overrides(environment="trace"), pipeline="raycast", prepared=prepared)
    mapped = render(scene, pipeline="raycast", prepared=prepared).image
    interior = (traced.samples.object_id.reshape(4, 48, 64) >= 0).all(axis=0)  # pixels the ball fully covers
    assert interior.sum() > 1000
    errors = {}
    for spp in (16, 1024):
        reference = mitsuba_reference(scene.with_overrides(environment="trace"), prepared.world, integrator="path",
                                      spp=spp).image
        errors[spp] = (rmse(traced.image, reference, interior), rmse(mapped, reference, interior))
    trace_16, _ = errors[16]
    trace_1024, map_1024 = errors[1024]
    assert trace_1024 < trace_16  # Mitsuba's noise shrinks towards castline's exact sum
    assert trace_1024 < 0.02  # the budget of the module docstring
    assert map_1024 > 8 * trace_1024  # the single-lookup map's error is the one interface it leaves out


def test_02_deeper_traces_approach_the_reference():
    scene = glass()
    prepared = Prepared(scene)
    reference = mitsuba_reference(scene.with_overrides(environment="trace"), prepared.world, integrator="path",
                                  spp=256).image
    errors = []
    for depth in (1, 2, 8):
        traced = scene.with_overrides(environment="trace")
        traced = dataclasses.replace(traced, render=dataclasses.replace(traced.render, trace_depth=depth))
        result = render(traced, pipeline="raycast", prepared=prepared)
        interior = (result.samples.object_id.reshape(4, 48, 64) >= 0).all(axis=0)
        errors.append(rmse(result.image, reference, interior))
    # depth 1 stops inside the glass (the refracted share is lost); depth 2 gets it out
    assert errors[0] > errors[1] > errors[2] * 0.99 and errors[0] > 5 * errors[2]


def test_03_the_refraction_map_is_castline_locals_one_interface_dielectric():
    # castline_local samples the dielectric once and looks the map up: one interface, as the map; the
    # same budget as test_01 (Schlick, sample positions, noise) holds.  Without undoing the 1 / eta^2 of
    # entering the glass the reference would be 2.25 x darker behind the lens (0.17 RMSE).
    scene = glass()
    prepared = Prepared(scene)
    mapped = render(scene, pipeline="raycast", prepared=prepared)
    interior = (mapped.samples.object_id.reshape(4, 48, 64) >= 0).all(axis=0)
    reference = mitsuba_reference(scene, prepared.world, integrator="local", spp=1024).image
    assert rmse(mapped.image, reference, interior) < 0.02
