"""Textures rendered: perspective-correct uvs, the hookup per shading mode, footprints, filters, bump and normal maps.

Known answers come from the geometry (a ray meets the plane y = 0, whose uv
is an affine function of the hit point) and from the texture files the tests
write (EXR: exact floats).
"""

from pathlib import Path

import numpy as np
import pytest

from castline.camera import MAXINT
from castline.film import write_image
from castline.plan import build_plan
from castline.render import Prepared, render, visibility
from castline.scene import load_scene
from castline.shading.shader import Shader
from castline.shading.textures import lookup, mip_pyramid, pyramid_bytes
from conftest import camera_toml

DATA = Path(__file__).parent / "data"
FLOOR_SIZE = 8.0  # the plane primitive: x = (u - 1/2) S, z = (1/2 - v) S on y = 0
# A camera looking down at the floor at a grazing angle, rotated about all axes (no axis-aligned shortcuts).
GRAZING = camera_toml(position="[1.3, 0.55, -3.4]", look_at="[-0.6, -0.05, 2.5]", fov=50.0, width=96, height=64,
                      projection="pinhole", pixel_center="half", depth="float",
                      extra="up = [0.12, 1, 0.05]\nnear = 0.05\nfar = 100").replace("up = [0, 1, 0]\n", "")


def _texture_file(tmp_path, texels, name="tex.exr"):
    path = tmp_path / name
    write_image(path, np.asarray(texels, np.float32))
    return path.name


PHONG_FLOOR = 'ka = [1, 1, 1]\nkd = [0, 0, 0]\nks = [0, 0, 0]\nshading = "phong"'


def _floor_scene(tmp_path, texture, *, render_extra="", camera=GRAZING, material='ka = [1, 1, 1]\nkd = [0, 0, 0]\n'
                 'ks = [0, 0, 0]', lights='[[lights]]\ntype = "ambient"\ncolor = [1, 1, 1]', size=FLOOR_SIZE):
    text = f"""{camera}
[render]
{render_extra}
{lights}
[materials.floor]
{material}
texture = {texture}
[[objects]]
primitive = "plane"
size = [{size}, {size}]
material = "floor"
"""
    path = tmp_path / "scene.toml"
    path.write_text(text)
    return load_scene(path)


def _screen_rays(scene, shift=(0.0, 0.0)):
    """Per sample (k, h, w order), moved by ``shift`` pixels: world origin and direction, from the camera's matrices."""
    from castline.sampling import sample_positions

    camera = scene.camera
    xy = sample_positions(scene.render.pattern, camera.width, camera.height, camera.pixel_center).reshape(-1, 2)
    xy = xy + np.asarray(shift)
    inverse = camera.screen_from_world.inverse
    ends = []
    for z in (0.0, MAXINT / 2.0):
        h = np.c_[xy, np.full(len(xy), z), np.ones(len(xy))] @ inverse.T
        ends.append(h[:, :3] / h[:, 3:])
    return ends[0], ends[1] - ends[0], xy


def _analytic_floor_uv(scene, shift=(0.0, 0.0)):
    """uv of each sample's ray on y = 0 (NaN where it misses the floor square), and its samples' screen positions."""
    origin, direction, _ = _screen_rays(scene, shift)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -origin[:, 1] / direction[:, 1]
    hit = origin + t[:, None] * direction
    u = hit[:, 0] / FLOOR_SIZE + 0.5
    v = 0.5 - hit[:, 2] / FLOOR_SIZE
    inside = (t > 0) & (u > 0) & (u < 1) & (v > 0) & (v < 1)
    uv = np.c_[u, v]
    uv[~inside] = np.nan
    return uv


def _uv_jacobian(scene, h=1e-4):
    """Central differences of the analytic uv in screen x and y: (n, 4) du/dx, dv/dx, du/dy, dv/dy."""
    dx = (_analytic_floor_uv(scene, (h, 0.0)) - _analytic_floor_uv(scene, (-h, 0.0))) / (2 * h)
    dy = (_analytic_floor_uv(scene, (0.0, h)) - _analytic_floor_uv(scene, (0.0, -h))) / (2 * h)
    return np.c_[dx, dy]


def _away_from_texel_edges(uv, jacobian, shape):
    """Samples whose nearest texel cannot change under the rasterizer's 1/256-pixel vertex snapping.

    A snapped corner moves the interpolated uv by at most about 1/256 pixel
    times the uv's screen derivatives, so a sample closer than that (plus
    float32 noise, 1e-5 texels) to a nearest-texel boundary is left out.
    """
    h, w = shape
    scale = np.array([w - 1, h - 1])  # gz addressing
    st = uv * scale
    band = (np.abs(jacobian[:, [0, 1]]) + np.abs(jacobian[:, [2, 3]])) * scale / 256.0 + 1e-5
    edge = np.abs((st + 0.5) - np.round(st + 0.5))
    return np.all(edge > band, axis=1) & np.isfinite(uv).all(axis=1)


@pytest.mark.parametrize("pipeline", ["raycast", "scanline"])
def test_01_a_grazing_textured_floor_shows_the_analytic_texel_of_every_sample(tmp_path, pipeline):
    """Perspective-correct uv: each sample's colour is the texel its ray-plane hit picks (nearest, gz, clamp)."""
    texels = np.random.default_rng(1).random((16, 16, 3))
    scene = _floor_scene(tmp_path, f'{{ file = "{_texture_file(tmp_path, texels)}", filter = "nearest", '
                                   f'wrap = "clamp" }}')
    uv = _analytic_floor_uv(scene)
    usable = _away_from_texel_edges(uv, _uv_jacobian(scene), texels.shape[:2])
    assert usable.sum() > 0.3 * len(uv)  # most of the frame is floor
    expected = texels[np.floor(uv[usable, 1] * 15 + 0.5).astype(int), np.floor(uv[usable, 0] * 15 + 0.5).astype(int)]
    image = render(scene, pipeline=pipeline).image.reshape(-1, 3)
    np.testing.assert_allclose(image[usable], expected, atol=1e-6)  # float32 image of exact texels


def test_02_screen_linear_interpolation_shows_other_texels_and_by_how_much(tmp_path):
    """``interpolation = "screen"`` blends uv linearly on screen: on a grazing floor most samples pick other texels."""
    texels = np.random.default_rng(1).random((16, 16, 3))
    scene = _floor_scene(tmp_path, f'{{ file = "{_texture_file(tmp_path, texels)}", filter = "nearest", '
                                   f'wrap = "clamp" }}', render_extra='interpolation = "screen"')
    uv = _analytic_floor_uv(scene)
    usable = _away_from_texel_edges(uv, _uv_jacobian(scene), texels.shape[:2])
    expected = texels[np.floor(uv[usable, 1] * 15 + 0.5).astype(int), np.floor(uv[usable, 0] * 15 + 0.5).astype(int)]
    for pipeline in ("raycast", "scanline"):
        image = render(scene, pipeline=pipeline).image.reshape(-1, 3)[usable]
        wrong = np.any(np.abs(image - expected) > 1e-6, axis=1).mean()
        # the floor is two triangles spanning the whole view: screen-linear uv is off by many texels
        assert wrong > 0.5, f"{pipeline}: only {wrong:.1%} of the samples differ"


def test_02b_footprints_keep_the_rasterizer_from_streaming_its_shading_but_not_the_ray_caster(tmp_path):
    def streamed(scene, pipeline):
        stage = next(s for s in build_plan(scene.with_overrides(pipeline=pipeline)).stages
                     if s.name == "streamed shading")
        return stage.runs, stage.why

    texture = f'{{ file = "{_texture_file(tmp_path, np.ones((4, 4, 3)))}", filter = "%s" }}'
    footprint = _floor_scene(tmp_path, texture % "trilinear", material=PHONG_FLOOR)
    assert streamed(footprint, "scanline") == (False, "texture footprints need every sample's derivatives first")
    assert streamed(footprint, "raycast")[0]
    assert "not the rasterizer's" in streamed(footprint, "both")[1]
    assert "texture footprints" in build_plan(footprint.with_overrides(pipeline="both")).format()
    point = _floor_scene(tmp_path, texture % "bilinear", material=PHONG_FLOOR)
    assert streamed(point, "scanline")[0]
    result = render(point.with_overrides(pipeline="scanline"))
    assert "visibility+shading" in result.timings and np.isfinite(result.image).all()


def test_03_both_pipelines_give_the_same_footprint_and_the_analytic_one(tmp_path):
    """Screen derivatives of uv: rasterizer (analytic per triangle) = ray caster (ray differentials) = d(ray-plane uv)."""
    scene = _floor_scene(tmp_path, f'{{ file = "{_texture_file(tmp_path, np.ones((4, 4, 3)))}", '
                                   f'filter = "trilinear" }}', render_extra='pattern = "jitter"\nspp = 4')
    prepared = Prepared(scene)
    ray = visibility(scene, prepared, "raycast", derivatives=True)
    raster = visibility(scene, prepared, "scanline", derivatives=True)
    world = prepared.world
    same = ray.hit & raster.hit & (ray.prim_id == raster.prim_id)
    assert same.mean() > 0.3

    def uv_derivatives(samples):
        uv = world.uvs[world.faces[samples.prim_id[same]]]  # one object: face = prim
        e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
        d = samples.bary_derivatives[same]
        return np.c_[d[:, [0]] * e1 + d[:, [1]] * e2, d[:, [2]] * e1 + d[:, [3]] * e2]

    a, b = uv_derivatives(ray), uv_derivatives(raster)
    scale = np.abs(a).max(axis=1, keepdims=True)
    # float64 in both; the ray caster's hit point carries Embree's float32 barycentrics (rel. 1e-7 x condition)
    assert np.all(np.abs(a - b) <= 1e-5 * scale)
    analytic = _uv_jacobian(scene)[same]
    ok = np.isfinite(analytic).all(axis=1)
    # central differences with h = 1e-4 px: truncation h^2 |d3 uv| is far below 1e-4 relative here
    assert np.all(np.abs(a[ok] - analytic[ok]) <= 1e-4 * scale[ok])
    # the same mip level: log2 of the longer footprint axis in texels (4 x 4, gz: 3 texels per unit uv)
    lod_a = np.log2(3 * np.maximum(np.hypot(a[:, 0], a[:, 1]), np.hypot(a[:, 2], a[:, 3])))
    lod_b = np.log2(3 * np.maximum(np.hypot(b[:, 0], b[:, 1]), np.hypot(b[:, 2], b[:, 3])))
    assert np.abs(lod_a - lod_b).max() < 1e-5


def _repeating_floor(tmp_path, filter_name, *, spp=1, pattern="centre", texels):
    """A floor whose uvs run to 24 (the texture repeats 24 times), seen at a grazing angle."""
    obj = tmp_path / "floor.obj"
    if not obj.exists():  # OBJ uvs have v up: castline flips them on load
        obj.write_text("v -20 0 -4\nv 20 0 -4\nv 20 0 36\nv -20 0 36\n"
                       "vt 0 0\nvt 24 0\nvt 24 24\nvt 0 24\nf 1/1 3/3 2/2\nf 1/1 4/4 3/3\n")
    name = _texture_file(tmp_path, texels)
    camera = camera_toml(position="[0.7, 1.0, -3.5]", look_at="[-0.3, 0.1, 6]", fov=45.0, width=64, height=48,
                         projection="pinhole", pixel_center="half", depth="float", extra="near = 0.1\nfar = 200")
    text = f"""{camera}
[render]
pattern = "{pattern}"
spp = {spp}
[[lights]]
type = "ambient"
color = [1, 1, 1]
[materials.floor]
ka = [1, 1, 1]
kd = [0, 0, 0]
ks = [0, 0, 0]
texture = {{ file = "{name}", filter = "{filter_name}", address = "gl" }}
[[objects]]
mesh = "floor.obj"
material = "floor"
"""
    path = tmp_path / f"{filter_name}-{spp}.toml"
    path.write_text(text)
    return load_scene(path)


@pytest.mark.slow
@pytest.mark.parametrize("pipeline", ["raycast", "scanline"])
def test_04_filters_against_a_256_spp_reference_fall_in_the_expected_order(tmp_path, pipeline):
    """At 1 spp: anisotropic < trilinear < bilinear in RMSE against 256 bilinear samples per pixel (a box-filtered pixel).

    Bilinear point samples alias where texels shrink below a pixel;
    trilinear removes the aliasing but blurs the grazing direction (its level
    follows the footprint's long axis); anisotropic probes follow the long
    axis at the short axis's level, so they blur least.  The summed-area box
    (axis-aligned, bounding the footprint) also beats bilinear.
    """
    texels = np.random.default_rng(5).random((32, 32, 3))
    reference = render(_repeating_floor(tmp_path, "bilinear", spp=256, pattern="grid", texels=texels),
                       pipeline=pipeline).image
    errors = {f: np.sqrt(np.mean((render(_repeating_floor(tmp_path, f, texels=texels), pipeline=pipeline).image
                                  - reference) ** 2))
              for f in ("bilinear", "trilinear", "anisotropic", "sat")}
    assert errors["anisotropic"] < errors["trilinear"] < errors["bilinear"], errors
    assert errors["sat"] < errors["bilinear"], errors


def _constant_texture(tmp_path, color, name):
    return f'{{ file = "{_texture_file(tmp_path, np.broadcast_to(color, (2, 2, 3)), name)}", filter = "nearest" }}'


# Dim enough that no corner shaded with K = 1 reaches the classic model's clamp at 1 (1 x 0.3 + 1 x 0.3 + 0.2),
# which the note's Gouraud hookup applies before the texture multiplies.
LIT = """[[lights]]
type = "directional"
direction = [0.3, 0.8, -0.5]
color = [0.3, 0.28, 0.25]
space = "world"
[[lights]]
type = "ambient"
color = [0.15, 0.18, 0.2]"""
VIEW = camera_toml(position="[0.5, 2.5, -3]", look_at="[0.2, 0, 0.4]", width=48, height=32, fov=60.0)


@pytest.mark.parametrize("shading, textured, plain", [
    # Phong shading: the texture replaces Kd and Ka (Ks stays)
    ("phong", "ka = [0.9, 0.1, 0.3]\nkd = [0.2, 0.9, 0.4]\nks = [0.3, 0.2, 0.1]\nspec = 12",
     "ka = [0.6, 0.5, 0.4]\nkd = [0.6, 0.5, 0.4]\nks = [0.3, 0.2, 0.1]\nspec = 12"),
    # Gouraud shading: corners shaded with K = 1, times the texture per sample = every K set to the texture
    ("gouraud", "ka = [0.9, 0.1, 0.3]\nkd = [0.2, 0.9, 0.4]\nks = [0.3, 0.2, 0.1]\nspec = 12",
     "ka = [0.6, 0.5, 0.4]\nkd = [0.6, 0.5, 0.4]\nks = [0.6, 0.5, 0.4]\nspec = 12"),
    ("flat", "ka = [0.9, 0.1, 0.3]\nkd = [0.2, 0.9, 0.4]\nks = [0.3, 0.2, 0.1]\nspec = 12",
     "ka = [0.6, 0.5, 0.4]\nkd = [0.6, 0.5, 0.4]\nks = [0.6, 0.5, 0.4]\nspec = 12"),
    ("phong", 'model = "lambert"\nalbedo = [0.1, 0.1, 0.1]', 'model = "lambert"\nalbedo = [0.6, 0.5, 0.4]'),
    ("phong", 'model = "disney"\nbase_color = [0.1, 0.9, 0.1]\nroughness = 0.4\nmetallic = 0.3',
     'model = "disney"\nbase_color = [0.6, 0.5, 0.4]\nroughness = 0.4\nmetallic = 0.3'),
    # other models under Gouraud: corners with the colour parameter 1, times the texture (ks = 0 to compare)
    ("gouraud", 'model = "phong"\nkd = [0.1, 0.9, 0.1]\nks = [0, 0, 0]',
     'model = "phong"\nkd = [0.6, 0.5, 0.4]\nks = [0, 0, 0]'),
])
def test_05_a_constant_texture_is_the_material_with_that_colour_per_shading_mode(tmp_path, shading, textured, plain):
    color = (0.6, 0.5, 0.4)
    tex = _constant_texture(tmp_path, color, "c.exr")
    sphere = (f'[[objects]]\nprimitive = "sphere"\nradius = 0.8\nsubdivisions = 2\nmaterial = "m"\n'
              f'transform = [{{ translate = [0, 0.8, 0] }}]')
    for pipeline in ("raycast", "scanline"):
        images = []
        for body in (f"{textured}\ntexture = {tex}", plain):
            path = tmp_path / "s.toml"
            path.write_text(f"{VIEW}\n{LIT}\n[materials.m]\n{body}\nshading = \"{shading}\"\n"
                            f"[[objects]]\nprimitive = \"plane\"\nmaterial = \"m\"\n{sphere}\n")
            images.append(render(load_scene(path), pipeline=pipeline).image)
        # products in another order: a few float64 roundings, then float32
        np.testing.assert_allclose(images[0], images[1], atol=1e-6, err_msg=f"{pipeline} {shading}")


@pytest.mark.parametrize("model, textured, plain", [
    ("disney", 'roughness = {file}', "roughness = 0.35"),
    ("ggx", 'roughness = {file}', f"alpha = {0.35 ** 2}"),  # alpha = roughness^2
])
def test_06_a_constant_roughness_texture_is_that_roughness(tmp_path, model, textured, plain):
    tex = f'{{ file = "{_texture_file(tmp_path, np.full((2, 2, 3), 0.35), "r.exr")}", filter = "nearest" }}'
    images = []
    for body in (textured.format(file=tex), plain):
        path = tmp_path / "s.toml"
        path.write_text(f"{VIEW}\n{LIT}\n[materials.m]\nmodel = \"{model}\"\n{body}\n"
                        f"[[objects]]\nprimitive = \"sphere\"\nmaterial = \"m\"\n")
        images.append(render(load_scene(path), pipeline="raycast").image)
    np.testing.assert_allclose(images[0], images[1], atol=1e-6)


def test_07_gouraud_samples_are_the_k_equal_1_colours_times_the_texture_at_their_uv(tmp_path):
    texels = np.random.default_rng(2).random((8, 8, 3))
    tex = f'{{ file = "{_texture_file(tmp_path, texels)}", filter = "bilinear" }}'
    material = "ka = [0.2, 0.3, 0.4]\nkd = [0.5, 0.1, 0.9]\nks = [0.7, 0.2, 0.3]\nspec = 8\nshading = \"gouraud\""
    unit = "ka = [1, 1, 1]\nkd = [1, 1, 1]\nks = [1, 1, 1]\nspec = 8\nshading = \"gouraud\""
    textured = _floor_scene(tmp_path, tex, camera=VIEW, material=material, lights=LIT, size=2.0)
    result = render(textured, pipeline="scanline")
    (tmp_path / "scene.toml").write_text((tmp_path / "scene.toml").read_text().replace(material, unit)
                                         .replace(f"texture = {tex}\n", ""))
    plain = render(load_scene(tmp_path / "scene.toml"), pipeline="scanline").image.reshape(-1, 3)
    s = result.samples
    hit = s.hit
    world = Prepared(textured).world
    uv = np.einsum("nk,nkc->nc", s.bary[hit], world.uvs[world.faces[s.prim_id[hit]]])
    expected = plain[hit] * lookup(texels, uv, filter="bilinear")
    np.testing.assert_allclose(result.image.reshape(-1, 3)[hit], expected, atol=2e-6)


BUMP_LIGHT = '[[lights]]\ntype = "directional"\ndirection = {d}\ncolor = [1, 1, 1]\nspace = "world"'
TOP = camera_toml(position="[0.3, 6, -0.4]", look_at="[0, 0, 0]", width=40, height=40,
                  fov=18.0).replace("up = [0, 1, 0]", "up = [0.2, 0, 1]")


@pytest.mark.parametrize("scale", [0.5, -2.0])
def test_08_a_height_ramp_tilts_the_normal_by_its_slope(tmp_path, scale):
    """H(u) = u (a ramp in s, exact under bilinear, gz, clamp) on the floor of side S: N' ~ (-k, S, 0) for k = scale.

    p' = p + k H N has dp'/du = (S, k, 0) and dp'/dv = (0, 0, -S), so under the
    light L = (1, 1, 0) / sqrt 2 Lambert's albedo 1 shows (S - k) / (sqrt 2 sqrt(k^2 + S^2)).
    """
    size = 2.0
    ramp = np.broadcast_to((np.arange(9) / 8.0)[None, :, None], (9, 9, 3))
    bump = f'{{ file = "{_texture_file(tmp_path, ramp, "h.exr")}", scale = {scale}, wrap = "clamp" }}'
    path = tmp_path / "s.toml"
    path.write_text(f"{TOP}\n{BUMP_LIGHT.format(d='[1, 1, 0]')}\n[materials.m]\nmodel = \"lambert\"\n"
                    f"albedo = [1, 1, 1]\nbump = {bump}\n[[objects]]\nprimitive = \"plane\"\nsize = [{size}, {size}]\n"
                    f"material = \"m\"\n")
    scene = load_scene(path)
    for pipeline in ("raycast", "scanline"):
        result = render(scene, pipeline=pipeline)
        s = result.samples
        u = (s.world_position[:, 0] / size + 0.5)
        inner = s.hit & (u > 1 / 8) & (u < 7 / 8)  # central differences reach half a texel past the border
        assert inner.sum() > 200
        expected = (size - scale) / (np.sqrt(2.0) * np.hypot(scale, size))
        np.testing.assert_allclose(result.image.reshape(-1, 3)[inner], expected, rtol=1e-6)


@pytest.mark.parametrize("encoded, light, expected", [
    # n = (sin a, 0, cos a) along X = dp/du = +x: N' = (sin a, cos a, 0) on the floor (N = +y)
    ((np.sin(0.5), 0.0, np.cos(0.5)), "[1, 1, 0]", (np.sin(0.5) + np.cos(0.5)) / np.sqrt(2)),
    ((np.sin(0.5), 0.0, np.cos(0.5)), "[-1, 1, 0]", (np.cos(0.5) - np.sin(0.5)) / np.sqrt(2)),
    # n = (0, sin a, cos a) along Y = N x X = -z: N' = (0, cos a, -sin a)
    ((0.0, np.sin(0.5), np.cos(0.5)), "[0, 1, -1]", (np.sin(0.5) + np.cos(0.5)) / np.sqrt(2)),
])
def test_09_a_tangent_space_normal_map_bends_the_normal_in_the_uv_frame(tmp_path, encoded, light, expected):
    rgb = (np.array(encoded) + 1.0) / 2.0
    normals = _texture_file(tmp_path, np.broadcast_to(rgb, (4, 4, 3)), "n.exr")
    path = tmp_path / "s.toml"
    path.write_text(f"{TOP}\n{BUMP_LIGHT.format(d=light)}\n[materials.m]\nmodel = \"lambert\"\nalbedo = [1, 1, 1]\n"
                    f"normal_map = {{ file = \"{normals}\" }}\n[[objects]]\nprimitive = \"plane\"\nmaterial = \"m\"\n")
    scene = load_scene(path)
    for pipeline in ("raycast", "scanline"):
        result = render(scene, pipeline=pipeline)
        hit = result.samples.hit
        np.testing.assert_allclose(result.image.reshape(-1, 3)[hit], expected, rtol=1e-6)


def test_10_the_checkerboard_is_the_analytic_check_of_every_sample(tmp_path):
    """The note's perspective demo: checks of 8 x 8 per unit uv, colors[0] where floor(8u) + floor(8v) is even."""
    scene = _floor_scene(tmp_path, '{ procedural = "checker", scale = [8, 8], colors = [[0.9, 0.8, 0.7], '
                                   '[0.1, 0.2, 0.3]] }')
    uv = _analytic_floor_uv(scene)
    # a check boundary sits where 8u is an integer: the same band as a nearest texel boundary of a 9 x 9 gz texture
    usable = _away_from_texel_edges(uv - 0.5 / 8, _uv_jacobian(scene), (9, 9))
    odd = (np.floor(8 * uv[usable, 0]) + np.floor(8 * uv[usable, 1])) % 2 == 1
    expected = np.where(odd[:, None], [0.1, 0.2, 0.3], [0.9, 0.8, 0.7])
    for pipeline in ("raycast", "scanline"):
        image = render(scene, pipeline=pipeline).image.reshape(-1, 3)
        np.testing.assert_allclose(image[usable], expected, atol=1e-6)


def test_11_the_plan_names_each_texture_stage_or_why_it_is_left_out(tmp_path):
    texels = np.random.default_rng(0).random((64, 32, 3))
    name = _texture_file(tmp_path, texels)
    plan = build_plan(_floor_scene(tmp_path, f'{{ file = "{name}", filter = "trilinear" }}'))
    assert plan.runs("textures") and plan.runs("mip pyramid") and plan.runs("uv derivatives")
    assert not plan.runs("summed-area tables") and not plan.runs("bump maps")
    mip = next(s for s in plan.stages if s.name == "mip pyramid")
    assert f"{pyramid_bytes(texels) / 2**20:.2f} MiB" in mip.why and "7 levels" in mip.why
    assert len(mip_pyramid(texels)) == 7
    plan = build_plan(_floor_scene(tmp_path, f'{{ file = "{name}", filter = "bilinear" }}'))
    assert not plan.runs("mip pyramid") and not plan.runs("uv derivatives")
    why = {s.name: s.why for s in plan.stages}
    assert "trilinear, anisotropic" in why["mip pyramid"] and "need no footprint" in why["uv derivatives"]
    sat = build_plan(_floor_scene(tmp_path, f'{{ file = "{name}", filter = "sat" }}'))
    assert sat.runs("summed-area tables") and sat.runs("uv derivatives") and not sat.runs("mip pyramid")


def test_12_an_untextured_scene_runs_no_texture_stage_and_no_derivatives(scene_from):
    scene = scene_from(camera_toml() + '[materials.m]\nkd = [1, 1, 1]\n[[objects]]\nprimitive = "sphere"\n'
                       'material = "m"\n')
    plan = build_plan(scene)
    for stage in ("textures", "mip pyramid", "summed-area tables", "uv derivatives", "bump maps", "normal maps"):
        assert not plan.runs(stage)
    assert render(scene, pipeline="raycast").samples.bary_derivatives.shape == (0, 4)


@pytest.mark.parametrize("entry, field, message", [
    ('texture = "missing.png"', "materials.m.texture", "texture file not found"),
    ('texture = { file = "tex.exr", filter = "cubic" }', "materials.m.texture.filter", "cubic"),
    ('texture = { file = "tex.exr", wrap = "tile" }', "materials.m.texture.wrap", "tile"),
    ('texture = { procedural = "voronoi" }', "materials.m.texture.procedural", "voronoi"),
    ('texture = { procedural = "perlin", octaves = 0 }', "materials.m.texture.octaves", "1..16"),
    ('texture = { file = "tex.exr", max_anisotropy = 0 }', "materials.m.texture.max_anisotropy", "1..64"),
    ('texture = { file = "tex.exr", blur = 1 }', "materials.m.texture.blur", "unknown key"),
    ('bump = { file = "tex.exr", scale = 0 }', "materials.m.bump.scale", "non-zero"),
    ('model = "ggx"\ntexture = "tex.exr"', "materials.m.texture", "no colour parameter"),
    ('model = "lambert"\nroughness = { file = "tex.exr" }', "materials.m.roughness", "no roughness"),
    ('normal_map = { procedural = "perlin" }', "materials.m.normal_map", "image file"),
    ('bump = { procedural = "perlin", space = "object" }', "materials.m.bump.space", "space must be"),
])
def test_13_bad_texture_keys_are_one_error_naming_file_field_and_value(tmp_path, entry, field, message):
    from castline.errors import SceneError

    _texture_file(tmp_path, np.ones((2, 2, 3)))
    path = tmp_path / "bad.toml"
    path.write_text(f"{camera_toml()}\n[materials.m]\n{entry}\n[[objects]]\nprimitive = \"plane\"\nmaterial = \"m\"\n")
    with pytest.raises(SceneError) as error:
        load_scene(path)
    assert error.value.field == field and message in error.value.message and str(path) in str(error.value)


def test_14b_a_bump_tables_scale_is_the_heights_and_footprint_filters_are_read_bilinear(tmp_path):
    name = _texture_file(tmp_path, np.ones((2, 2, 3)))
    path = tmp_path / "s.toml"
    path.write_text(f'{camera_toml()}\n[materials.m]\nmodel = "lambert"\n'
                    f'bump = {{ procedural = "perlin", scale = 0.05 }}\n'
                    f'normal_map = {{ file = "{name}", filter = "trilinear" }}\n'
                    f'[[objects]]\nprimitive = "plane"\nmaterial = "m"\n')
    scene = load_scene(path)
    textures = scene.materials["m"].textures
    assert textures.bump.scale == 0.05 and textures.bump.texture.scale == (8.0, 8.0)
    assert textures.normal_map.filter == "bilinear"
    assert any("normal_map.filter: 'trilinear' needs a footprint" in w for w in scene.warnings)
    plan = build_plan(scene)
    assert not plan.runs("mip pyramid") and not plan.runs("uv derivatives") and plan.runs("tangent frames")


def test_14_per_sample_textures_under_gouraud_shading_are_left_out_with_a_warning(tmp_path):
    name = _texture_file(tmp_path, np.ones((2, 2, 3)))
    path = tmp_path / "s.toml"
    path.write_text(f'{camera_toml()}\n[materials.m]\nshading = "gouraud"\nbump = {{ file = "{name}" }}\n'
                    f'[[objects]]\nprimitive = "plane"\nmaterial = "m"\n')
    scene = load_scene(path)
    assert any("bump and normal maps need shading" in w for w in scene.warnings)
    assert not build_plan(scene).runs("bump maps")


def test_15_a_samples_footprint_is_a_pixel_over_the_square_root_of_spp(tmp_path):
    """A 1-texel checker (mip levels >= 1 are exactly 1/2) seen at about 12.5 texels per pixel from above.

    At 1 spp the footprint (12.5 texels: lod 3.6) reads only levels of 1/2; at
    256 spp each sample's is 12.5 / 16 texel (lod 0): level 0 alone, whose
    bilinear blend of 0s and 1s at uniformly spread positions has standard
    deviation 1/6 (the mean square of (2a - 1)(2b - 1) / 2 is 1/36).
    """
    checker = ((np.arange(256)[:, None] + np.arange(256)[None, :]) % 2)[..., None] * np.ones(3)
    tex = f'{{ file = "{_texture_file(tmp_path, checker)}", filter = "trilinear" }}'
    for spp, check in ((1, lambda c: np.abs(c - 0.5).max() < 1e-6), (256, lambda c: c.std() > 0.12)):
        scene = _floor_scene(tmp_path, tex, camera=TOP, size=2.0, render_extra=f"spp = {spp}")
        for pipeline in ("raycast", "scanline"):
            result = render(scene, pipeline=pipeline)
            colors = np.empty((result.samples.count, 3))
            Shader(scene, Prepared(scene).world).shade(result.samples, colors)
            assert check(colors[result.samples.hit]), (spp, pipeline)


def test_16_a_flat_height_map_leaves_a_smooth_mesh_smooth(tmp_path):
    """Slope 0 everywhere: the bumped normal is the interpolated one (not the face's), so the image is unchanged."""
    flat = f'{{ file = "{_texture_file(tmp_path, np.full((4, 4, 3), 0.3), "h.exr")}", scale = 0.5 }}'
    images = []
    for extra in (f"bump = {flat}", ""):
        path = tmp_path / "s.toml"
        path.write_text(f"{VIEW}\n{LIT}\n[materials.m]\nmodel = \"lambert\"\n{extra}\n"
                        f"[[objects]]\nmesh = \"{DATA / 'spot.obj'}\"\nmaterial = \"m\"\n"
                        f"transform = [{{ rotate_y = 150 }}, {{ scale = 1.6 }}, {{ translate = [0, 0.8, 0] }}]\n")
        images.append(render(load_scene(path), pipeline="scanline").image)
    np.testing.assert_allclose(images[0], images[1], atol=1e-6)
