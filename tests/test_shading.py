"""The classic model: known answers, sign rules, spaces and shading modes."""

import numpy as np
import pytest

from castline import SceneError, render
from castline.raycast import camera_rays
from castline.sampling import pixel_centres
from conftest import camera_toml
from naive import classic_color, ray_sphere

SPHERE = """
[render]
lighting_space = "{space}"
[[lights]]
type = "directional"
direction = [-0.5, 0.6, -0.62]
color = [0.9, 0.7, 0.5]
space = "world"
[[lights]]
type = "ambient"
color = [0.2, 0.25, 0.3]
[materials.m]
ka = [0.3, 0.3, 0.3]
kd = [0.6, 0.5, 0.4]
ks = [0.3, 0.3, 0.3]
spec = {spec}
shading = "{shading}"
eye = "{eye}"
[[objects]]
primitive = "sphere"
radius = 1.0
subdivisions = {subdivisions}
material = "m"
transform = {transform}
"""


def sphere_scene(scene_from, *, space="world", spec=10, shading="phong", eye="per_point", subdivisions=5,
                 transform="[]", **camera):
    return scene_from(camera_toml(width=48, height=48, fov=25, **camera)
                      + SPHERE.format(space=space, spec=spec, shading=shading, eye=eye,
                                      subdivisions=subdivisions, transform=transform))


@pytest.mark.parametrize("projection", ["gz", "pinhole"])
def test_01_phong_sphere_matches_the_formula_on_the_exact_sphere(scene_from, projection):
    extra = "near = 1.0\nfar = 30.0" if projection == "pinhole" else ""
    scene = sphere_scene(scene_from, projection=projection, extra=extra)
    result = render(scene)
    camera = scene.camera
    centres = pixel_centres(48, 48, "integer").reshape(-1, 2)
    origins, directions = camera_rays(camera, centres)
    light = (scene.lights[0].direction, scene.lights[0].color)
    # Tessellation bound: an icosphere of subdivision 5 has edges spanning theta <= 0.04 rad;
    # interpolated normals deviate from the true normal by O(theta^2), and the colour moves by at
    # most (Kd + 2 s Ks) Le per radian of normal error.
    theta = 0.04
    tolerance = (0.6 + 2 * 10 * 0.3) * 0.9 * theta**2
    checked = 0
    for k in np.flatnonzero(result.samples.hit):
        t = ray_sphere(origins[k], directions[k], np.zeros(3), 1.0)
        p = origins[k] + t * directions[k]
        n = p / np.linalg.norm(p)
        e = (camera.eye_world - p) / np.linalg.norm(camera.eye_world - p)
        if np.dot(n, e) < 0.3:  # keep away from the silhouette, where mesh and sphere part ways
            continue
        expected = classic_color(p, n, camera.eye_world, [light], scene.ambient, [0.3] * 3, [0.6, 0.5, 0.4],
                                 [0.3] * 3, 10)
        row, col = divmod(k, 48)
        np.testing.assert_allclose(result.image[row, col], expected, atol=tolerance)
        checked += 1
    assert checked > 150


def test_02_kernel_equals_the_naive_formula_on_the_same_inputs(scene_from):
    scene = sphere_scene(scene_from, spec=3)
    result = render(scene)
    from castline.world import build_world

    world = build_world(scene)
    s = result.samples
    for k in np.flatnonzero(s.hit)[::13]:
        face = world.faces[world.global_face(s.object_id[k:k + 1], s.prim_id[k:k + 1])[0]]
        n = s.bary[k] @ world.normals[face]
        n /= np.linalg.norm(n)
        expected = classic_color(s.world_position[k], n, scene.camera.eye_world,
                                 [(scene.lights[0].direction, scene.lights[0].color)], scene.ambient,
                                 [0.3] * 3, [0.6, 0.5, 0.4], [0.3] * 3, 3)
        row, col = divmod(k, 48)
        np.testing.assert_allclose(result.image[row, col], expected, atol=1e-6)  # float32 image


WALL = """
[[lights]]
type = "directional"
direction = {light}
color = [0.8, 0.6, 0.4]
space = "world"
[[lights]]
type = "ambient"
color = [0.5, 0.5, 0.5]
[materials.m]
ka = [0.2, 0.2, 0.2]
kd = [0.5, 0.5, 0.5]
ks = [0.4, 0.4, 0.4]
spec = 4
shading = "{shading}"
eye = "{eye}"
[[objects]]
primitive = "quad"
size = [8, 8]
segments = 3
material = "m"
transform = {transform}
"""


def wall(scene_from, light, *, transform="[]", shading="phong", eye="per_point"):
    return scene_from(camera_toml(width=32, height=32)
                      + WALL.format(light=light, transform=transform, shading=shading, eye=eye))


def test_03_sign_rule_flip_when_light_and_eye_are_both_behind_the_normal(scene_from):
    # The quad's normal is -z (towards the camera); rotating it 180 deg about y turns it away.
    back = wall(scene_from, "[0, 0, -1]", transform="[{ rotate_y = 180 }]")
    front = wall(scene_from, "[0, 0, -1]")
    a, b = render(back).image, render(front).image
    assert render(back).samples.hit[16 * 32 + 16]
    np.testing.assert_allclose(a, b, atol=1e-6)  # flipped N shades exactly like the front
    assert a[16, 16, 0] > 0.2 * 0.5 + 0.1  # more than ambient: the light counted


def test_04_sign_rule_skip_when_light_and_eye_are_on_opposite_sides(scene_from):
    scene = wall(scene_from, "[0, 0, 1]")  # light behind the quad, eye in front
    image = render(scene).image
    np.testing.assert_allclose(image[16, 16], [0.2 * 0.5] * 3, atol=1e-7)  # ambient only


TILTED = "[{ translate = [0.5, -0.3, 2] }, { rotate_y = 35 }, { rotate_x = -20 }, { scale = 1.7 }]"


@pytest.mark.parametrize("camera", ["axis", "oblique"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_05_image_model_and_world_space_lighting_agree(scene_from, shading, camera):
    view = {} if camera == "axis" else dict(position="[3.1, 2.3, -7.4]", look_at="[0.2, -0.3, 0.4]")
    images = [render(sphere_scene(scene_from, space=space, shading=shading, transform=TILTED,
                                  subdivisions=3, **view)).image for space in ("image", "model", "world")]
    for image in images[1:]:
        np.testing.assert_allclose(image, images[0], atol=1e-6)
    assert images[0].max() > 0.5


def test_06_model_space_lighting_rejects_nonuniform_scale(scene_from):
    scene = sphere_scene(scene_from, space="model", transform="[{ scale = [1, 2, 1] }]", subdivisions=1)
    with pytest.raises(SceneError, match=r"objects\[0\]\.transform.*non-uniform"):
        render(scene)


def test_07_flat_gouraud_and_phong_agree_on_a_plane(scene_from):
    light = "[-0.3, 0.4, -0.8]"
    images = {mode: render(wall(scene_from, light, transform=TILTED, shading=mode, eye="constant")).image
              for mode in ("flat", "gouraud", "phong")}
    np.testing.assert_allclose(images["flat"], images["phong"], atol=1e-6)
    np.testing.assert_allclose(images["gouraud"], images["phong"], atol=1e-6)


def test_08_flat_shading_is_constant_per_face_while_phong_varies(scene_from):
    scene = sphere_scene(scene_from, shading="flat", subdivisions=1)
    result = render(scene)
    s = result.samples
    colors = result.image.reshape(-1, 3)
    for prim in np.unique(s.prim_id[s.hit]):
        face_colors = colors[s.prim_id == prim]
        assert np.ptp(face_colors, axis=0).max() < 1e-6
    phong = render(sphere_scene(scene_from, shading="phong", subdivisions=1)).image.reshape(-1, 3)
    biggest = np.bincount(s.prim_id[s.hit]).argmax()
    assert np.ptp(phong[s.prim_id == biggest], axis=0).max() > 1e-3


def test_09_huge_exponent_and_zero_exponent_stay_finite(scene_from):
    for spec in (0, 1e6):
        image = render(sphere_scene(scene_from, spec=spec, subdivisions=2)).image
        assert np.isfinite(image).all() and image.min() >= 0 and image.max() <= 1


def test_10_power_by_squaring_matches_pow():
    from castline.numerics import guarded_pow as power

    x = np.linspace(1e-3, 1.0, 257)
    for n in (0.0, 1.0, 2.0, 7.0, 32.0, 48.0, 1000.0, 1e6, 2.5, 31.7):
        got = np.array([power(v, n) for v in x])
        # Each squaring doubles the relative rounding error: within (n + 4) eps of pow (pow itself above 2^16).
        np.testing.assert_allclose(got, x**n, rtol=(min(n, 2.0**16) + 4) * np.finfo(float).eps, atol=1e-300)


def test_11_streamed_shading_equals_shading_after_visibility(scene_from):
    from castline.plan import build_plan
    from castline.shading.shader import Shader
    from castline.world import build_world

    scene = sphere_scene(scene_from, subdivisions=3)
    assert build_plan(scene).runs("streamed shading")
    result = render(scene)
    assert "visibility+shading" in result.timings
    colors = np.empty((result.samples.count, 3), np.float32)
    Shader(scene, build_world(scene)).shade(result.samples, colors)
    np.testing.assert_array_equal(result.image.reshape(-1, 3), colors)
    flat = sphere_scene(scene_from, shading="flat", subdivisions=3)
    assert not build_plan(flat).runs("streamed shading")


def test_11b_the_rasterizer_streams_its_shading_too_with_the_same_colours(scene_from):
    from castline.plan import build_plan
    from castline.raster.pipeline import SAMPLES_PER_CHUNK
    from castline.shading.shader import Shader
    from castline.world import build_world

    scene = sphere_scene(scene_from, subdivisions=3).with_overrides(pipeline="scanline", width=512, height=400)
    plan = build_plan(scene)
    stage = next(stage for stage in plan.stages if stage.name == "streamed shading")
    assert stage.runs and "as its samples are rebuilt" in stage.why
    result = render(scene)
    assert "visibility+shading" in result.timings and "shading" not in result.timings
    assert result.samples.count >= 3 * SAMPLES_PER_CHUNK  # several chunks, shaded on their own threads
    colors = np.empty((result.samples.count, 3), np.float32)
    Shader(scene, build_world(scene)).shade(result.samples, colors)
    np.testing.assert_array_equal(result.image.reshape(-1, 3), colors)
    np.testing.assert_array_equal(result.samples.hit, result.samples.object_id >= 0)


@pytest.mark.parametrize("scale, equal", [("1.7", True), ("[2.5, 1, 0.4]", False)])
def test_12_hw4_normal_shortcut_is_right_only_for_uniform_scale(scene_from, scale, equal):
    base = SPHERE.format(space="world", spec=10, shading="phong", eye="per_point", subdivisions=3,
                         transform=f"[{{ rotate_z = 30 }}, {{ scale = {scale} }}]")
    correct = scene_from(camera_toml(width=48, height=48, fov=40) + base)
    hw4 = scene_from(camera_toml(width=48, height=48, fov=40) + base + 'normal_transform = "hw4"\n', name="hw4.toml")
    a, b = correct.objects[0], hw4.objects[0]
    # The correct normals stay perpendicular to the transformed surface: test against face edges.
    p = a.world_positions()
    faces = a.mesh.faces
    edge = p[faces[:, 1]] - p[faces[:, 0]]
    face_normal = np.cross(edge, p[faces[:, 2]] - p[faces[:, 0]])
    face_normal /= np.linalg.norm(face_normal, axis=1, keepdims=True)
    for obj, tolerance in ((a, 0.05), (b, 0.05)):
        mean = obj.world_normals()[faces].mean(axis=1)
        mean /= np.linalg.norm(mean, axis=1, keepdims=True)
        error = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", mean, face_normal), -1, 1))).max()
        if obj is a or equal:
            assert error < 5.0  # only tessellation: subdivision-3 faces span ~ 4.4 degrees
        else:
            assert error > 20.0  # the shortcut tilts normals under non-uniform scale
    images = [render(s).image for s in (correct, hw4)]
    assert np.allclose(images[0], images[1], atol=1e-6) == equal
