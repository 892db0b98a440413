"""Textures against Mitsuba 3: the bitmap and checkerboard translations, the notes, and rendered comparisons.

The fast tests evaluate Mitsuba's textures directly at (u, v) points; the slow
ones render castline and Mitsuba (``direct``, one directional light, Lambert:
both compute albedo(u, v) / pi * E * N.L with E = pi Le) and compare images.
"""

import textwrap
from pathlib import Path

import numpy as np
import pytest

from castline import load_scene, render
from castline.reference.materials import bsdf_dict, material_notes, texture_dict
from castline.reference.mitsuba import load_mitsuba, mesh_objects, render_mitsuba
from castline.render import Prepared
from castline.shading.procedural import procedural_values
from castline.shading.texture_slots import ImageTexture, ProceduralTexture
from castline.shading.textures import load_texture, lookup
from castline.world import build_world

slow = pytest.mark.slow
DATA = Path(__file__).parent / "data"
W, H = 5, 4  # odd and unequal sides: (w - 1)/w and (h - 1)/h differ, and no power of two hides an off-by-one
WRAPS, ADDRESSES, FILTERS = ("repeat", "clamp", "mirror"), ("gz", "gl"), ("nearest", "bilinear")
# A quad facing the camera (-z), uvs from -1.5 to 2.5: four periods, negative texel indices included
# (the file's v is flipped on load, 1 - v, which maps this range onto itself).
QUAD = """v -2 -1.5 0
v 2 -1.5 0
v 2 1.5 0
v -2 1.5 0
vt -1.5 -1.5
vt 2.5 -1.5
vt 2.5 2.5
vt -1.5 2.5
f 1/1 3/3 2/2
f 1/1 4/4 3/3
"""
CAMERA = """
[camera]
position = {position}
look_at = {look_at}
up = [0, 1, 0]
fov = {fov}
width = 96
height = 72
projection = "gz"
pixel_center = "half"
[render]
lighting_space = "world"
pattern = "grid"
spp = {spp}
[[lights]]
type = "directional"
direction = {light}
color = [1.0, 1.0, 1.0]
space = "world"
"""
PLANE_VIEW = dict(position="[1.2, 0.8, -3.6]", look_at="[0.2, 0.1, 0]", fov=50, light="[0.3, 0.4, -0.8]")


@pytest.fixture(scope="module")
def mi():
    module, variant = load_mitsuba()
    print(f"Mitsuba variant: {variant}")
    return module


def write_png(path, texels):
    """Write (h, w, 3) uint8 texels as an 8-bit PNG."""
    import OpenImageIO as oiio

    out = oiio.ImageOutput.create(str(path))
    out.open(str(path), oiio.ImageSpec(texels.shape[1], texels.shape[0], texels.shape[2], oiio.UINT8))
    out.write_image(np.ascontiguousarray(texels))
    out.close()
    return path


@pytest.fixture
def small_png(tmp_path):
    return write_png(tmp_path / "small.png", np.random.default_rng(7).integers(0, 256, (H, W, 3)).astype(np.uint8))


def load(tmp_path, text, name="scene.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return load_scene(path)


def plane_scene(tmp_path, material, *, model="lambert", spp=1, view=PLANE_VIEW, name="plane.toml"):
    (tmp_path / "quad.obj").write_text(QUAD)
    return load(tmp_path, CAMERA.format(spp=spp, **view) + f"""
[materials.m]
model = "{model}"
shading = "phong"
{material}
[[objects]]
mesh = "quad.obj"
material = "m"
transform = [{{ scale = 2.0 }}, {{ rotate_y = 20 }}]
""", name)


def texture_eval(mi, texture, uv):
    """Mitsuba's texture dict evaluated at (n, 2) uvs (float32): (n, 3)."""
    import drjit as dr

    si = dr.zeros(mi.SurfaceInteraction3f, len(uv))
    si.uv = mi.Point2f(uv[:, 0].astype(np.float32), uv[:, 1].astype(np.float32))
    return np.array(mi.load_dict(texture).eval(si)).T


def texel_coordinates(uv, address, w, h):
    """castline's (s, t) (shading/textures.py)."""
    if address == "gl":
        return uv[:, 0] * w - 0.5, uv[:, 1] * h - 0.5
    return uv[:, 0] * (w - 1), uv[:, 1] * (h - 1)


def near_nearest_tie(uv, address, w, h, eps=1e-4):
    """Where nearest's floor(s + 1/2) or floor(t + 1/2) is within eps texels of changing."""
    s, t = texel_coordinates(uv, address, w, h)
    return np.array([np.abs(x + 0.5 - np.round(x + 0.5)) < eps for x in (s, t)]).any(axis=0)


def sample_uvs(world, samples):
    """castline's (u, v) at each hit sample (perspective-correct barycentric blend): (n, 2), NaN on a miss."""
    uv = np.full((samples.count, 2), np.nan)
    hit = samples.hit
    corners = world.faces[world.global_face(samples.object_id[hit], samples.prim_id[hit])]
    uv[hit] = np.einsum("nk,nkc->nc", samples.bary[hit], world.uvs[corners])
    return uv


# --- translation (no render) ---------------------------------------------------------------------------


def test_01_a_gz_bitmap_gets_the_affine_to_uv_that_gives_castlines_texel_coordinates(tmp_path, small_png, mi):
    scene = plane_scene(tmp_path, 'texture = { file = "small.png", wrap = "mirror", filter = "nearest", '
                                  'srgb = false }')
    reflectance = bsdf_dict(scene.materials["m"])["bsdf"]["reflectance"]
    # u' = u (w - 1)/w + 1/(2w): Mitsuba's s = u' w - 1/2 is then castline's gz s = u (w - 1)
    expected = [[4 / 5, 0, 0, 1 / 10], [0, 3 / 4, 0, 1 / 8], [0, 0, 1, 0], [0, 0, 0, 1]]
    assert reflectance == {"type": "bitmap", "filename": str(small_png), "raw": True, "filter_type": "nearest",
                           "wrap_mode": "mirror", "to_uv": expected}
    to_uv = bsdf_dict(scene.materials["m"], mi)["bsdf"]["reflectance"]["to_uv"]
    np.testing.assert_allclose(np.array(to_uv.matrix), expected, rtol=0, atol=1e-7)  # scale, then translate
    u = np.array([-1.5, 0.0, 0.3, 1.0, 2.5])
    mapped = np.array([to_uv @ mi.ScalarPoint3f(x, x, 0.0) for x in u])
    np.testing.assert_allclose(mapped[:, 0] * W - 0.5, u * (W - 1), atol=1e-6)
    np.testing.assert_allclose(mapped[:, 1] * H - 0.5, u * (H - 1), atol=1e-6)


@pytest.mark.parametrize("options, fields", [
    ("", dict(raw=False, filter_type="bilinear", wrap_mode="repeat")),  # the short form's defaults
    ('srgb = false, wrap = "clamp"', dict(raw=True, wrap_mode="clamp")),
    ('filter = "trilinear"', dict(filter_type="bilinear")),
    ('filter = "sat", address = "gl"', dict(filter_type="bilinear",
                                            to_uv=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])),
])
def test_02_bitmap_fields_follow_the_texture_keys(tmp_path, small_png, options, fields):
    scene = plane_scene(tmp_path, f'texture = {{ file = "small.png"{", " + options if options else ""} }}')
    reflectance = bsdf_dict(scene.materials["m"])["bsdf"]["reflectance"]
    assert {k: reflectance[k] for k in fields} == fields


@pytest.mark.parametrize("wrap", WRAPS)
@pytest.mark.parametrize("address", ADDRESSES)
@pytest.mark.parametrize("filter", FILTERS)
def test_03_mitsubas_bitmap_lookups_are_castlines_for_every_wrap_address_and_filter(small_png, mi, wrap, address,
                                                                                   filter):
    uv = np.random.default_rng(2).uniform(-1.5, 2.5, (4000, 2)).astype(np.float32).astype(np.float64)
    texture = ImageTexture(small_png, wrap=wrap, filter=filter, srgb=False, address=address)
    theirs = texture_eval(mi, texture_dict(texture, mi), uv)
    ours = lookup(load_texture(small_png, srgb=False), uv, filter=filter, wrap=wrap, address=address)
    # The same texel indices through the same wrap: nearest is the same texel (k/255 in float32), bilinear
    # differs by Mitsuba's float32 s = u' w - 1/2, a few 1e-7 texels here (|s| <= 12.5).
    keep = ~near_nearest_tie(uv, address, W, H) if filter == "nearest" else np.full(len(uv), True)
    assert keep.mean() > 0.99
    assert np.abs(theirs - ours)[keep].max() <= (1e-7 if filter == "nearest" else 5e-6)


def test_04_the_uv_checker_is_mitsubas_checkerboard_scaled_by_one_half(mi):
    checker = ProceduralTexture("checker", scale=(3.0, 2.0), colors=((0.9, 0.7, 0.2), (0.1, 0.3, 0.6)))
    d = texture_dict(checker)
    assert d["color0"]["value"] == [0.9, 0.7, 0.2] and d["color1"]["value"] == [0.1, 0.3, 0.6]
    assert d["to_uv"] == [[1.5, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    uv = np.random.default_rng(4).uniform(-1.5, 2.5, (4000, 2)).astype(np.float32).astype(np.float64)
    t = procedural_values("checker", uv, scale=checker.scale)
    ours = np.where(t[:, None] == 0, checker.colors[0], checker.colors[1])
    theirs = texture_eval(mi, texture_dict(checker, mi), uv)
    # Mitsuba: color0 where frac(u s_u/2) > 1/2 and frac(v s_v/2) > 1/2 agree, i.e. floor(u s_u) and
    # floor(v s_v) of equal parity; ties only on the check edges
    edge = (np.abs(uv * checker.scale - np.round(uv * checker.scale)) < 1e-5).any(axis=1)
    assert edge.mean() < 0.01
    np.testing.assert_allclose(theirs[~edge], ours[~edge], atol=1e-7)


def test_05_mesh_objects_give_textured_objects_their_texture_space_uvs(tmp_path, small_png, mi):
    scene = plane_scene(tmp_path, 'texture = "small.png"')
    world = build_world(scene)
    mesh = mesh_objects(mi, world, scene)["shape0"]
    uvs = np.array(mi.traverse(mesh)["vertex_texcoords"]).reshape(-1, 2)
    assert mesh.has_vertex_texcoords()
    np.testing.assert_array_equal(uvs, world.uvs.astype(np.float32))
    assert uvs[:, 1].min() == -1.5 and uvs[:, 1].max() == 2.5  # flipped on load: 1 - v maps the range onto itself
    plain = plane_scene(tmp_path, 'albedo = [0.5, 0.5, 0.5]', name="plain.toml")
    assert not mesh_objects(mi, build_world(plain), plain)["shape0"].has_vertex_texcoords()


@pytest.mark.parametrize("model, material, slot, words, kept", [
    ("lambert", 'texture = { file = "small.png", filter = "trilinear" }', "texture", ["'trilinear'", "bilinear"],
     None),
    ("lambert", 'texture = { file = "small.png", filter = "anisotropic" }', "texture",
     ["'anisotropic'", "bilinear"], None),
    ("lambert", 'albedo = [0.2, 0.4, 0.6]\ntexture = { procedural = "perlin", frequency = 4.0 }', "texture",
     ["perlin", "no Mitsuba counterpart", "albedo [0.2, 0.4, 0.6]"], ("reflectance", [0.2, 0.4, 0.6])),
    ("lambert", 'albedo = [0.2, 0.4, 0.6]\ntexture = { procedural = "checker", space = "object" }', "texture",
     ["checker", "object space", "no Mitsuba counterpart"], ("reflectance", [0.2, 0.4, 0.6])),
    ("ggx", 'alpha = 0.3\nroughness = { file = "spot_texture.png" }', "roughness",
     ["GGX", "alpha = r^2", "alpha 0.3"], ("alpha", 0.3)),
    ("disney", 'roughness = { file = "spot_texture.png" }', "roughness", ["luminance", "first channel"], None),
    ("lambert", 'bump = { file = "small.png", scale = 0.02 }', "bump", ["central differences", "unbumped"], None),
    ("lambert", 'normal_map = { file = "small.png" }', "normal_map", ["above both", "back face"], None),
])
def test_06_what_the_texture_translation_approximates_is_noted(tmp_path, small_png, model, material, slot, words,
                                                               kept):
    (tmp_path / "spot_texture.png").write_bytes((DATA / "spot_texture.png").read_bytes())
    scene = plane_scene(tmp_path, material, model=model)
    m = scene.materials["m"]
    notes = [n for n in material_notes("m", m, scene, "direct") if n.startswith(f"materials.m.{slot}")]
    assert len(notes) == 1 and all(w in notes[0] for w in words), notes
    inner = bsdf_dict(m)["bsdf"]
    if kept:  # the plain value stays in the reference
        key, value = kept
        assert (inner[key]["value"] if isinstance(inner[key], dict) else inner[key]) == pytest.approx(value)
    if slot == "roughness" and m.model == "disney":  # Disney's roughness texture is a raw bitmap
        assert inner["roughness"]["type"] == "bitmap" and inner["roughness"]["raw"] is True
    if slot == "normal_map":  # without terminator softening and normal flipping (test_10 renders it)
        assert inner["type"] == "normalmap" and inner["normalmap"]["raw"] is True
        assert inner["use_shadowing_function"] is False and inner["flip_invalid_normals"] is False
    if slot == "bump":
        assert inner["type"] == "diffuse"


def test_07_a_textured_classic_material_has_no_ka_note_a_texture_replaces_ka_and_kd(tmp_path, small_png):
    scene = load(tmp_path, CAMERA.format(spp=1, **PLANE_VIEW) + """
[[lights]]
type = "ambient"
color = [0.2, 0.2, 0.2]
[materials.m]
ka = [0.1, 0.1, 0.1]
kd = [0.7, 0.5, 0.3]
ks = [0, 0, 0]
texture = "small.png"
[[objects]]
primitive = "plane"
material = "m"
""")
    assert material_notes("m", scene.materials["m"], scene, "local") == []


# --- rendered comparisons ------------------------------------------------------------------------------


@slow
@pytest.mark.parametrize("wrap", WRAPS)
@pytest.mark.parametrize("address", ADDRESSES)
@pytest.mark.parametrize("filter", FILTERS)
def test_08_a_plane_with_uvs_beyond_the_unit_square_renders_as_in_mitsuba(tmp_path, small_png, mi, wrap,
                                                                          address, filter):
    scene = plane_scene(tmp_path, f'texture = {{ file = "small.png", wrap = "{wrap}", filter = "{filter}", '
                                  f'address = "{address}", srgb = false }}')
    prepared = Prepared(scene)
    theirs = render_mitsuba(mi, scene, prepared.world)[..., :3].reshape(-1, 3)
    result = render(scene, pipeline="raycast", prepared=prepared)
    hit = result.samples.hit  # 1 spp at pixel centres: a pixel is a sample
    uv = sample_uvs(prepared.world, result.samples)
    assert hit.mean() > 0.5 and np.nanmin(uv) < -1.0 and np.nanmax(uv) > 2.0  # beyond [0, 1] both ways
    keep = hit & ~near_nearest_tie(np.nan_to_num(uv), address, W, H) if filter == "nearest" else hit
    assert keep.sum() > 0.99 * hit.sum()
    # texel x (N.L) in float32 (nearest); bilinear adds Mitsuba's float32 uv interpolation, a few 1e-6
    # texels here (|u| <= 2.5, w = 5), against texel steps below 1
    error = np.abs(result.image.reshape(-1, 3) - theirs)
    assert error[keep].max() <= (1e-6 if filter == "nearest" else 2e-5)
    assert error[~hit].max() == 0.0  # black where both miss


@slow
def test_09_the_checker_renders_as_mitsubas_checkerboard_except_on_check_edges(tmp_path, mi):
    scene = plane_scene(tmp_path, 'texture = { procedural = "checker", scale = [3, 2], '
                                  'colors = [[0.9, 0.7, 0.2], [0.1, 0.3, 0.6]] }')
    prepared = Prepared(scene)
    theirs = render_mitsuba(mi, scene, prepared.world)[..., :3].reshape(-1, 3)
    result = render(scene, pipeline="raycast", prepared=prepared)
    hit = result.samples.hit
    scaled = sample_uvs(prepared.world, result.samples)[hit] * [3.0, 2.0]
    edge = np.full(hit.shape, False)
    edge[hit] = (np.abs(scaled - np.round(scaled)) < 1e-4).any(axis=1)  # 1e-4 of a check from an edge
    # Allowed: a sample within 1e-4 check widths of an edge may take the other colour (float32 uvs, and
    # Mitsuba's frac > 1/2 against castline's floor at the edge itself); there are at most 0.5 % of them.
    assert edge.sum() <= 0.005 * hit.sum()
    error = np.abs(result.image.reshape(-1, 3) - theirs).max(axis=1)
    assert hit.mean() > 0.5 and error[hit & ~edge].max() <= 1e-6
    colors = np.unique(np.round(result.image.reshape(-1, 3)[hit] / [0.9, 0.7, 0.2], 4), axis=0)
    assert len(colors) == 2  # both colours are seen (one N.L: a plane under a directional light)


@slow
@pytest.mark.parametrize("filter", FILTERS)
def test_10_a_normal_map_on_a_front_face_renders_as_mitsubas_normalmap(tmp_path, mi, filter):
    rng = np.random.default_rng(3)
    theta, phi = rng.uniform(0, 0.35, (H, W)), rng.uniform(0, 2 * np.pi, (H, W))  # tilts up to 20 degrees
    n = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], axis=-1)
    write_png(tmp_path / "normals.png", np.round((n + 1) / 2 * 255).astype(np.uint8))
    scene = plane_scene(tmp_path, f'albedo = [0.8, 0.8, 0.8]\nnormal_map = {{ file = "normals.png", '
                                  f'filter = "{filter}" }}')
    prepared = Prepared(scene)
    theirs = render_mitsuba(mi, scene, prepared.world)[..., :3].reshape(-1, 3)
    result = render(scene, pipeline="raycast", prepared=prepared)
    hit = result.samples.hit
    uv = np.nan_to_num(sample_uvs(prepared.world, result.samples))
    keep = hit & ~near_nearest_tie(uv, "gz", W, H) if filter == "nearest" else hit
    ours = result.image.reshape(-1, 3)
    # The light is 47 degrees and the eye at most 68 degrees from the plane's normal, so with tilts of at most
    # 20 degrees both are above every mapped normal (where Mitsuba's normalmap is castline's, see the notes):
    # the frame X = dp/du made normal to N, Y = N x X, N and n = 2 rgb - 1 are then all that is compared.
    assert keep.sum() > 0.99 * hit.sum()
    assert np.abs(ours - theirs)[keep].max() <= (1e-6 if filter == "nearest" else 2e-5)
    flat = plane_scene(tmp_path, 'albedo = [0.8, 0.8, 0.8]', name="flat.toml")
    assert np.abs(render(flat, pipeline="raycast").image.reshape(-1, 3) - ours)[hit].max() > 0.1  # it matters


SPOT = """
[materials.m]
model = "lambert"
shading = "phong"
{material}
[[objects]]
mesh = "{mesh}"
material = "m"
closed = true
transform = [{{ scale = 2.0 }}, {{ rotate_y = -30 }}]
"""
SPOT_VIEW = dict(position="[2.6, 1.8, -5.0]", look_at="[0.1, 0.15, 0]", fov=30, light="[-0.3, 0.5, -0.8]")
# Mitsuba interpolates uvs in float32: up to ~4 ulp(1) = 5e-7 in u, 5e-4 texels on a 1024-texel side,
# times at most 1 per texel of linear contrast: 5e-4; plus castline's sRGB decode (OpenImageIO, within
# 3e-5 of the exact curve Mitsuba uses) and float32 shading (1e-6).
SPOT_MAX = 5e-4 + 3e-5 + 1e-6
SPOT_RMSE = 5e-5  # the decode difference everywhere, the uv term only where neighbouring texels differ much


@slow
def test_11_the_textured_spot_renders_as_in_mitsuba_in_both_pipelines(tmp_path, mi):
    # 4 x 4 samples per pixel on both sides at the same positions (a regular grid, box filter).  Mitsuba's
    # direct integrator casts shadow rays, castline none: the same scene with a white albedo finds the
    # pixels where the two differ without the texture (shadows, the shadowed terminator, edge ties) and
    # they are left out; the texture does not move them.
    (tmp_path / "spot_texture.png").write_bytes((DATA / "spot_texture.png").read_bytes())
    view = CAMERA.format(spp=16, **SPOT_VIEW)
    mesh = DATA / "spot.obj"
    textured = load(tmp_path, view + SPOT.format(material='texture = "spot_texture.png"', mesh=mesh))
    white = load(tmp_path, view + SPOT.format(material="albedo = [1, 1, 1]", mesh=mesh), "white.toml")
    prepared, prepared_white = Prepared(textured), Prepared(white)
    theirs = render_mitsuba(mi, textured, prepared.world)[..., :3]
    theirs_white = render_mitsuba(mi, white, prepared_white.world)[..., :3]
    for pipeline in ("raycast", "scanline"):
        ours = render(textured, pipeline=pipeline, prepared=prepared).image
        ours_white = render(white, pipeline=pipeline, prepared=prepared_white).image
        hit = ours_white.max(axis=2) > 0
        explained = np.abs(ours_white - theirs_white).max(axis=2) > 1e-5
        keep = hit & ~explained
        assert hit.sum() > 1000 and keep.sum() > 0.8 * hit.sum(), (hit.sum(), keep.sum())
        error = np.abs(ours - theirs).max(axis=2)[keep]
        rmse = np.sqrt(np.mean(error ** 2))
        assert error.max() <= SPOT_MAX and rmse <= SPOT_RMSE, (pipeline, error.max(), rmse)
        assert np.std(ours[keep] / np.maximum(ours_white[keep], 1e-6)) > 0.1  # the texture shows
