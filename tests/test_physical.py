"""Physically based materials rendered: both pipelines against Mitsuba's local integrator and each other."""

import json
from pathlib import Path

import numpy as np
import pytest

from castline import render
from castline.errors import SceneError
from castline.plan import build_plan
from castline.reference.mitsuba import load_mitsuba, render_mitsuba, translation_notes
from castline.render import Prepared
from conftest import camera_toml

LIGHTS = """
[render]
lighting_space = "world"
{render}
[[lights]]
type = "directional"
direction = [-0.4, 0.5, -0.75]
color = [0.8, 0.7, 0.6]
space = "world"
[[lights]]
type = "directional"
direction = [0.7, 0.3, -0.3]
color = [0.3, 0.4, 0.5]
space = "world"
[[lights]]
type = "directional"
direction = [0.1, 0.9, 0.4]
color = [0.2, 0.2, 0.3]
space = "world"
"""

SPHERES = """
[materials.gold]
model = "disney"
variant = "mitsuba"
base_color = [0.82, 0.67, 0.16]
metallic = 0.6
roughness = 0.45
specular = 0.6
specular_tint = 0.3
sheen = 0.4
clearcoat = 0.5
clearcoat_gloss = 0.7
subsurface = 0.3
[materials.copper]
model = "ggx"
roughness = 0.35
eta = [0.201005, 0.92375, 1.10222]
k = [3.91326, 2.45305, 2.14209]
[[objects]]
primitive = "sphere"
radius = 1.2
subdivisions = 4
material = "gold"
transform = [{ translate = [-1.3, 0, 0] }]
[[objects]]
primitive = "sphere"
radius = 1.2
subdivisions = 4
material = "copper"
transform = [{ translate = [1.3, 0, 0] }]
"""


@pytest.fixture(scope="module")
def mi():
    module, variant = load_mitsuba()
    print(f"Mitsuba variant: {variant}")
    return module


def normal_gap(world, a, b):
    """Angle (rad) between two pipelines' interpolated shading normals at each sample of the same face."""
    def normals(samples):
        face = world.global_face(samples.object_id, samples.prim_id)
        n = np.einsum("sk,skc->sc", samples.bary, world.normals[world.faces[np.maximum(face, 0)]])
        return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    return np.linalg.norm(normals(a) - normals(b), axis=1)


def assert_shared_shading(images, samples, world, alpha_min):
    """The shading is shared, so the pipelines' images differ only through their hit points (Embree's float32
    barycentrics against the rasterizer's float64 ones): a shading normal turned by d rad changes a GGX-like
    lobe of roughness alpha by at most about 2 / alpha per radian of half vector (half of d) in log, so
    |df| / f <= 1e-6 (float32 images) + 2 d / alpha, with a factor 2 to spare."""
    a, b = samples
    same = (a.object_id == b.object_id) & (a.prim_id == b.prim_id) & a.hit
    assert same.sum() > 300
    relative = (np.abs(images[0] - images[1]) / np.maximum(np.abs(images[1]), 1.0)).max(axis=1)
    bound = 1e-6 + 2.0 * 2.0 * normal_gap(world, a, b) / alpha_min
    assert (relative[same] <= bound[same]).all(), np.max(relative[same] - bound[same])


def reference_faces(mi, scene, prepared):
    """Mitsuba's global face per pixel (-1: miss), from its AOVs."""
    aov = render_mitsuba(mi, scene, prepared.world, integrator={"type": "aov", "aovs": "pi:prim_index,si:shape_index"})
    face = prepared.world.face_offset[np.maximum(aov[..., 1].astype(np.int64) - 1, 0)] + aov[..., 0].astype(np.int64)
    return np.where(aov[..., 1] > 0, face, -1).ravel()


@pytest.mark.parametrize("projection", ["gz", pytest.param("pinhole", marks=pytest.mark.slow)])
def test_01_disney_and_ggx_spheres_equal_the_local_integrator_and_each_other(scene_from, mi, projection):
    from castline.reference.local import local_integrator

    extra = "near = 1.0\nfar = 40.0" if projection == "pinhole" else ""
    scene = scene_from(camera_toml(position="[1.5, 2.5, -7]", look_at="[0, 0, 0]", width=96, height=64,
                                   projection=projection, extra=extra) + LIGHTS.format(render="") + SPHERES)
    assert translation_notes(scene, "local") == []  # the Mitsuba variant and roughconductor: nothing approximated
    prepared = Prepared(scene)
    theirs = render_mitsuba(mi, scene, prepared.world, integrator=local_integrator(mi, scene))[..., :3].reshape(-1, 3)
    face = reference_faces(mi, scene, prepared)
    images, samples = [], []
    for pipeline in ("raycast", "scanline"):
        result = render(scene, pipeline=pipeline, prepared=prepared)
        s = result.samples
        ours = result.image.reshape(-1, 3).astype(np.float64)
        same = (prepared.world.global_face(s.object_id, s.prim_id) == face) & s.hit
        assert same.mean() > 0.2 and ours.max() > 1.0  # specular peaks above 1: not clamped
        # Mitsuba works in float32 (hit point, normal, frame, BSDF): relative 1e-4 of each value (1 when < 1)
        error = (np.abs(ours[same] - theirs[same]) / np.maximum(np.abs(theirs[same]), 1.0)).max()
        assert error <= 1e-4, (pipeline, error)
        images.append(ours)
        samples.append(s)
    # the narrowest lobe: the clearcoat's GTR1 of alpha = mix(0.1, 0.001, 0.7)
    assert_shared_shading(images, samples, prepared.world, alpha_min=0.1 * 0.3 + 0.001 * 0.7)


LAMBERT_VS_CLASSIC = """
[[lights]]
type = "ambient"
color = [0.2, 0.25, 0.3]
[materials.m]
{material}
[[objects]]
primitive = "torus"
material = "m"
transform = [{{ rotate_x = 60 }}]
"""


@pytest.mark.parametrize("pipeline", ["raycast", "scanline"])
def test_02_lambert_with_albedo_kd_is_the_classic_diffuse_and_ambient_term(scene_from, pipeline):
    """Radiometry: irradiance pi c per light and albedo x ambient make Lambert the classic Kd (N.L) + Ka La."""
    lambert, classic = (scene_from(camera_toml(position="[1, 2, -6]") + LIGHTS.format(render="")
                                   + LAMBERT_VS_CLASSIC.format(material=text), name=f"{k}.toml")
                        for k, text in enumerate(['model = "lambert"\nalbedo = [0.5, 0.4, 0.3]',
                                                  'ka = [0.5, 0.4, 0.3]\nkd = [0.5, 0.4, 0.3]\nks = [0, 0, 0]']))
    a, b = render(lambert, pipeline=pipeline).image, render(classic, pipeline=pipeline).image
    assert b.max() < 1.0 and b.mean() > 0.02  # below the classic clamp: the same numbers
    np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-7)


EXTREMES = [
    'model = "disney"\nroughness = 0.0\nanisotropic = 1.0\nclearcoat = 1.0\nclearcoat_gloss = 1.0\nmetallic = 1.0',
    'model = "disney"\nvariant = "2012"\nroughness = 0.0\nsubsurface = 1.0\nsheen = 1.0\nspecular = 1.0',
    'model = "disney"\nvariant = "mitsuba"\nroughness = 0.0\nspecular = 0.0\nclearcoat = 1.0\nanisotropic = 1.0',
    'model = "ggx"\nalpha = 0.0001',
    'model = "phong"\nexponent = 1e6',
    'model = "blinn_phong"\nexponent = 1e6\nnormalization = "approx"',
    'model = "mirror"',
]


@pytest.mark.parametrize("material", EXTREMES)
@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_03_stiff_materials_render_finite_at_grazing_angles_in_both_pipelines(scene_from, material, shading):
    # a plane seen at 89.5 deg and a sphere's silhouette: N.V -> 0 everywhere along them
    text = camera_toml(position="[0, 0.05, -6]", look_at="[0, 0, 0]", width=48, height=32) + LIGHTS.format(
        render="") + f"""
    [materials.m]
    {material}
    shading = "{shading}"
    [[objects]]
    primitive = "sphere"
    material = "m"
    transform = [{{ translate = [0, 1, 0] }}]
    [[objects]]
    primitive = "plane"
    size = [20, 20]
    material = "m"
    """
    scene = scene_from(text)
    images = [render(scene, pipeline=p).image for p in ("raycast", "scanline")]
    for image in images:
        assert np.isfinite(image).all() and (image >= 0).all()


def test_04_anisotropic_materials_get_one_tangent_frame_in_both_pipelines(scene_from):
    text = camera_toml(position="[2.2, 0.8, 0.2]", look_at="[0, 0.1, 0.2]", width=64, height=48) + LIGHTS.format(render="") + """
    [materials.brushed]
    model = "disney"
    metallic = 1.0
    roughness = 0.4
    anisotropic = 0.9
    [[objects]]
    mesh = "{mesh}"
    material = "brushed"
    transform = [{{ rotate_y = 30 }}]
    """
    spot = Path(__file__).parent / "data" / "spot.obj"
    scene = scene_from(text.replace("{mesh}", str(spot)).replace("{{", "{").replace("}}", "}"))
    plan = build_plan(scene)
    assert plan.runs("tangent frames")
    results = [render(scene, pipeline=p) for p in ("raycast", "scanline")]
    # the narrowest axis: ay = r^2 sqrt(1 - 0.9 anisotropic)
    assert_shared_shading([r.image.reshape(-1, 3).astype(np.float64) for r in results],
                          [r.samples for r in results], Prepared(scene).world, alpha_min=0.16 * np.sqrt(0.19))
    # the tangent matters: the same material isotropic renders differently
    iso = scene_from(text.replace("{mesh}", str(spot)).replace("anisotropic = 0.9", "anisotropic = 0.0")
                     .replace("{{", "{").replace("}}", "}"), name="iso.toml")
    assert not build_plan(iso).runs("tangent frames")
    assert np.abs(render(iso, pipeline="raycast").image - results[0].image).max() > 0.05


def test_05_the_plan_lists_each_materials_lobes_and_why_the_others_do_not_run(scene_from):
    scene = scene_from(camera_toml() + LIGHTS.format(render="") + """
    [materials.metal]
    model = "disney"
    metallic = 1.0
    [materials.coated]
    model = "disney"
    clearcoat = 0.5
    sheen = 0.2
    [materials.spare]
    model = "lambert"
    [[objects]]
    primitive = "sphere"
    material = "metal"
    [[objects]]
    primitive = "sphere"
    material = "coated"
    transform = [{ translate = [3, 0, 0] }]
    """)
    plan = build_plan(scene)
    metal, coated, spare = plan.lobes("metal"), plan.lobes("coated"), plan.lobes("spare")
    assert metal.runs == ("specular", "clearcoat")[:1] and dict(metal.skips)["diffuse"] == "metallic = 1"
    assert dict(metal.skips)["clearcoat"] == "clearcoat = 0"
    assert set(coated.runs) == {"diffuse", "specular", "sheen", "clearcoat"}
    assert dict(coated.skips) == {"subsurface": "subsurface = 0"}
    assert not spare.used and spare.runs == ("diffuse",)
    text = plan.format()
    assert "metal (disney 2014): runs specular; leaves out diffuse (metallic = 1)" in text
    assert "spare (lambert, no object uses it)" in text


@pytest.mark.parametrize("lines, field, words", [
    ('model = "disney"\nroughness = 1.5\nmetallic = -0.5', None, "roughness 1.5 -> 1 (range [0, 1])"),
    ('model = "ggx"\nalpha = 0.0', None, "alpha 0 -> 0.0001"),
    ('model = "ggx"\nroughness = 0.5\nalpha = 0.1', "materials.m.roughness", "not both"),
    ('model = "velvet"', "materials.m.model", "velvet"),
    ('model = "disney"\nbase_color = [1, 2]', "materials.m.base_color", "list of 3 numbers"),
    ('model = "disney"\nvariant = "2020"', "materials.m.variant", "2020"),
    ('model = "lambert"\nkd = [0.5, 0.5, 0.5]', "materials.m.kd", "unknown key"),
    ('model = "phong"\nexponent = nan', "materials.m.exponent", "finite"),
])
def test_06_bad_material_values_are_clamped_with_one_warning_or_named_errors(scene_from, lines, field, words):
    text = camera_toml() + f"[materials.m]\n{lines}\n[[objects]]\nprimitive = \"sphere\"\nmaterial = \"m\"\n"
    if field is None:
        scene = scene_from(text)
        assert len(scene.warnings) == 1 and "materials.m" in scene.warnings[0] and words in scene.warnings[0]
        image = render(scene).image
        assert np.isfinite(image).all()
    else:
        with pytest.raises(SceneError, match=field.replace(".", r"\.")) as error:
            scene_from(text)
        assert words in str(error.value)


def test_07_the_cli_prints_the_clamping_warning_as_one_line(write_scene, capsys):
    from castline.cli import main

    path = write_scene(camera_toml(width=16, height=12) + '[materials.m]\nmodel = "disney"\nsheen = 2.0\n'
                       '[[objects]]\nprimitive = "sphere"\nmaterial = "m"\n')
    assert main(["plan", str(path)]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("castline: warning: ") and "materials.m" in err[0]
    assert "sheen 2 -> 1 (range [0, 1])" in err[0]


BACKLIT = """
[render]
lighting_space = "world"
[[lights]]
type = "directional"
direction = [0, 0, -1]
color = [0.6, 0.5, 0.4]
space = "world"
[materials.m]
model = "lambert"
albedo = [0.5, 0.6, 0.7]
[[objects]]
primitive = "quad"
size = [8, 8]
material = "m"
transform = [{ rotate_y = 180 }]
"""


@pytest.mark.parametrize("pipeline", ["raycast", "scanline"])
def test_08_two_sided_a_quad_seen_and_lit_from_its_back_is_shaded(scene_from, pipeline):
    """The quad's front (-z, turned 180 deg) faces +z, away from the eye at -z; the light shines from the eye's
    side (towards it: -z).  Two-sided shading flips N towards the eye, so N.L = 1 and every covered pixel is
    albedo x colour (Lambert); one-sided shading would leave it black."""
    scene = scene_from(camera_toml(position="[0, 0, -10]") + BACKLIT)
    result = render(scene, pipeline=pipeline)
    hit = result.samples.hit.reshape(result.image.shape[:2])
    assert hit.mean() > 0.5
    expected = np.array([0.5, 0.6, 0.7]) * [0.6, 0.5, 0.4]
    np.testing.assert_allclose(result.image[hit], np.broadcast_to(expected, (hit.sum(), 3)), rtol=1e-6)


@pytest.mark.parametrize("material, albedo", [
    ('model = "lambert"\nalbedo = [0.5, 0.6, 0.7]', [0.5, 0.6, 0.7]),
    ('model = "phong"\nkd = [0.2, 0.3, 0.4]', [0.2, 0.3, 0.4]),
    ('model = "blinn_phong"\nkd = [0.2, 0.3, 0.4]', [0.2, 0.3, 0.4]),
    ('model = "disney"\nbase_color = [0.8, 0.6, 0.4]\nmetallic = 0.25', [0.6, 0.45, 0.3]),
    ('model = "ggx"', [0, 0, 0]),
    ('model = "mirror"', [0, 0, 0]),
])
def test_09_the_ambient_light_adds_each_models_diffuse_albedo(scene_from, material, albedo):
    """No directional light: every covered pixel is (diffuse albedo, as the README defines it) x ambient."""
    scene = scene_from(camera_toml() + f"""
    [[lights]]
    type = "ambient"
    color = [0.5, 0.4, 0.3]
    [materials.m]
    {material}
    [[objects]]
    primitive = "sphere"
    material = "m"
    """)
    result = render(scene, pipeline="scanline")
    hit = result.samples.hit.reshape(result.image.shape[:2])
    assert hit.sum() > 100
    expected = np.array(albedo) * [0.5, 0.4, 0.3]
    np.testing.assert_allclose(result.image[hit], np.broadcast_to(expected, (hit.sum(), 3)), rtol=1e-6, atol=1e-7)


SCENES = Path(__file__).resolve().parents[1] / "scenes"


@pytest.mark.slow
@pytest.mark.parametrize("name, exact", [("disney-balls", False), ("disney-rows", False), ("conductors", True),
                                         ("phong-blinn", False)])
def test_10_castline_compare_runs_on_every_models_scene(tmp_path, capsys, monkeypatch, name, exact):
    """Each shipped material scene goes through `castline compare`; the ones Mitsuba can express exactly
    (GGX conductors) agree with it to float32 precision, the others say what they approximate."""
    from castline import cli

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    code = cli.main(["compare", str(SCENES / f"{name}.toml"), "-o", str(tmp_path), "--width", "64", "--height",
                     "48", "--no-cache"])
    out = capsys.readouterr().out
    assert code == 0 and (tmp_path / f"{name}-compare.png").is_file()
    table = json.loads((tmp_path / f"{name}-compare.json").read_text())
    pairs = {(p["a"], p["b"]): p for p in table["pairs"]}
    assert pairs["raycast", "scanline"]["rmse"] < 1e-3
    if exact:
        assert pairs["raycast", "mitsuba"]["rmse"] < 1e-4 and "not in the reference" not in out
    else:
        assert "not in the reference" in out
