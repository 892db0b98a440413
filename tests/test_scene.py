"""Scene files: the documented keys load; each kind of bad input names file, field and value."""

import numpy as np
import pytest

from castline import SceneError, load_scene
from castline.hw6 import shifted_geometry
from castline.meshes import read_asc
from conftest import camera_toml

BODY = """
[[lights]]
type = "directional"
direction = [0, 0, -1]
color = [1, 1, 1]
[materials.m]
shading = "phong"
[[objects]]
primitive = "sphere"
material = "m"
"""


def test_01_the_issue_example_loads_with_its_meanings(write_scene, tmp_path):
    (tmp_path / "pot.asc").write_text("triangle\n0 0 0 0 0 -1 0 0\n1 0 0 0 0 -1 1 0\n0 1 0 0 0 -1 0 1\n")
    scene = load_scene(write_scene("""
    [camera]
    position = [0, 0, -10]
    look_at = [0, 0, 0]
    up = [0, 1, 0]
    fov = 35.0
    width = 256
    height = 256
    projection = "gz"
    pixel_center = "integer"
    depth = "int"
    [render]
    pipeline = "raycast"
    spp = 1
    [[lights]]
    type = "directional"
    direction = [-0.7071, 0.7071, 0]
    color = [0.5, 0.5, 0.9]
    [[lights]]
    type = "ambient"
    color = [0.3, 0.3, 0.3]
    [materials.pot]
    model = "classic"
    ka = [0.1, 0.1, 0.1]
    kd = [0.7, 0.7, 0.7]
    ks = [0.3, 0.3, 0.3]
    spec = 32
    shading = "phong"
    eye = "per_point"
    [[objects]]
    mesh = "pot.asc"
    material = "pot"
    closed = false
    transform = [ { scale = 3.25 }, { rotate_y = -30 }, { translate = [0, -3.25, 3.5] }, { matrix = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]] } ]
    """))
    obj = scene.objects[0]
    # scale pushed first = leftmost: M = S R T, so translate acts first, then rotate, then scale.
    c, s = np.cos(np.radians(-30)), np.sin(np.radians(-30))
    p = np.array([0.0, 0.0, 0.0]) + [0, -3.25, 3.5]
    p = np.array([c * p[0] + s * p[2], p[1], -s * p[0] + c * p[2]]) * 3.25
    np.testing.assert_allclose(obj.world_positions()[0], p, atol=1e-12)
    # Image-space light (default) becomes a world direction through the camera rotation (identity here).
    np.testing.assert_allclose(scene.lights[0].direction, np.array([-0.7071, 0.7071, 0]) / np.hypot(0.7071, 0.7071))
    np.testing.assert_allclose(scene.ambient, [0.3, 0.3, 0.3])
    assert scene.camera.depth == "int" and scene.camera.pixel_center == "integer"


def test_02_asc_reader_accepts_cr_line_ends(tmp_path):
    path = tmp_path / "tri.asc"
    path.write_bytes(b"triangle\r0 0 0 0 0 -1 0 0\r1 0 0 0 0 -1 1 0\r0 1 0 0 0 -1 0 1\rtriangle\r\n"
                     b"0 0 1 0 0 -1 0 0\r\n1 0 1 0 0 -1 1 0\r\n0 1 1 0 0 -1 0 1\r\n")
    mesh = read_asc(path)
    assert mesh.faces.shape == (2, 3)
    np.testing.assert_allclose(mesh.uvs[4], [1, 0])


BAD_INPUTS = [
    ("unknown top-level key", "[colour]\nx = 1\n", "colour", "unknown key"),
    ("unknown camera key", None, "camera.zoom", "unknown key"),
    ("wrong type", camera_toml(width="64").replace("width = 64", 'width = "wide"'), "camera.width", "'wide'"),
    ("fov 180", camera_toml(fov=180), "camera.fov", "180"),
    ("fov 0", camera_toml(fov=0), "camera.fov", "0"),
    ("zero width", camera_toml(width=0), "camera.width", "0"),
    ("zero height", camera_toml(height=0), "camera.height", "0"),
    ("up parallel", camera_toml(position="[0, 5, 0]", look_at="[0, 0, 0]"), "camera.up", "parallel"),
]


@pytest.mark.parametrize("name, text, field, value", BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS])
def test_03_bad_camera_and_keys(write_scene, name, text, field, value):
    if text is None:
        text = camera_toml(extra="zoom = 2")
    elif not text.lstrip().startswith("[camera]"):
        text = camera_toml() + text
    path = write_scene(text + BODY)
    with pytest.raises(SceneError) as error:
        load_scene(path)
    message = str(error.value)
    assert str(path) in message and field in message and value in message, message


def _object(**keys):
    body = BODY.split("[[objects]]")[0] + "[[objects]]\nmaterial = \"m\"\n"
    return body + "".join(f"{k} = {v}\n" for k, v in keys.items())


def test_04_missing_mesh_file(write_scene):
    path = write_scene(camera_toml() + _object(mesh='"nowhere.obj"'))
    with pytest.raises(SceneError, match=r"nowhere\.obj.*objects\[0\]\.mesh.*not found"):
        load_scene(path)


def test_05_non_finite_vertex(write_scene, tmp_path):
    (tmp_path / "bad.asc").write_text("triangle\n0 0 0 0 0 -1 0 0\nnan 0 0 0 0 -1 1 0\n0 1 0 0 0 -1 0 1\n")
    path = write_scene(camera_toml() + _object(mesh='"bad.asc"'))
    with pytest.raises(SceneError, match=r"bad\.asc.*vertex 1 is not finite.*nan"):
        load_scene(path)


@pytest.mark.parametrize("suffix, text", [(".asc", ""), (".obj", "# nothing\n")])
def test_06_empty_mesh(write_scene, tmp_path, suffix, text):
    (tmp_path / f"empty{suffix}").write_text(text)
    path = write_scene(camera_toml() + _object(mesh=f'"empty{suffix}"'))
    with pytest.raises(SceneError, match=rf"empty\{suffix}.*objects\[0\]\.mesh.*(no vertices|no triangles|cannot read)"):
        load_scene(path)


def test_07_bad_transform_entry_names_its_index(write_scene):
    path = write_scene(camera_toml() + _object(primitive='"box"', transform='[{ scale = 2 }, { shear = 1 }]'))
    with pytest.raises(SceneError, match=r"objects\[0\]\.transform\[1\]\.shear.*unknown transform"):
        load_scene(path)


def test_08_undefined_material(write_scene):
    path = write_scene(camera_toml() + BODY.replace('material = "m"', 'material = "gold"'))
    with pytest.raises(SceneError, match=r"objects\[0\]\.material.*'gold'"):
        load_scene(path)


def test_09_invalid_toml(write_scene):
    path = write_scene("[camera\n")
    with pytest.raises(SceneError, match="not valid TOML"):
        load_scene(path)


def test_10_bad_choice_lists_the_choices(write_scene):
    path = write_scene(camera_toml(projection="fisheye") + BODY)
    with pytest.raises(SceneError, match=r"camera\.projection.*'fisheye'.*'gz', 'pinhole'"):
        load_scene(path)


def test_11_spp_must_fit_the_pattern(write_scene):
    path = write_scene(camera_toml() + "[render]\nspp = 5\n" + BODY)
    with pytest.raises(SceneError, match=r"render\.spp.*square.*5"):
        load_scene(path)


def test_12_two_ambient_lights(write_scene):
    extra = '[[lights]]\ntype = "ambient"\ncolor = [1, 1, 1]\n'
    path = write_scene(camera_toml() + extra + extra + BODY)
    with pytest.raises(SceneError, match=r"lights\[1\]\.type.*at most one ambient"):
        load_scene(path)


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".stl", ".glb"])
def test_13_mesh_files_load_through_trimesh(write_scene, tmp_path, suffix):
    import trimesh

    box = trimesh.creation.box(extents=[1.0, 2.0, 3.0])
    box.export(tmp_path / f"box{suffix}")
    path = write_scene(camera_toml() + _object(mesh=f'"box{suffix}"', transform="[{ translate = [1, 0, 0] }]"))
    obj = load_scene(path).objects[0]
    positions = obj.world_positions()
    np.testing.assert_allclose(positions.min(axis=0), [0.5, -1.0, -1.5], atol=1e-6)
    np.testing.assert_allclose(positions.max(axis=0), [1.5, 1.0, 1.5], atol=1e-6)
    assert len(obj.mesh.faces) == 12


def test_14_every_cap_accepts_its_boundary(write_scene):
    # The caps reject only what lies beyond them: each value here sits exactly on one.
    from castline import render

    camera = camera_toml(width=1, height=1, fov=179.0, projection="pinhole", extra="near = 2e-5\nfar = 20.0")
    path = write_scene(camera + '[render]\npattern = "jitter"\nspp = 4096\nseed = 9223372036854775807\n'
                       "threads = 1024\nbackground = [1e12, 0, 0]\n" + BODY
                       + "radius = 1e-12\ntransform = [{ scale = 1e12 }, { translate = [0, 0, 1e-12] }]\n")
    scene = load_scene(path)
    assert scene.render.pattern.count == 4096 and scene.render.threads == 1024
    assert np.isfinite(scene.camera.screen_from_world.matrix).all()
    assert np.isfinite(render(scene, pipeline="scanline").image).all()
    assert load_scene(write_scene(camera_toml(fov=0.01) + BODY)).camera.width == 64


@pytest.mark.parametrize("near, far", [(1e-13, 1e-8), (1.0, 1.01e6), (1e6, 1.1e12), (2.0, 2.0)])
def test_15_pinhole_near_far_beyond_the_bounds(write_scene, near, far):
    path = write_scene(camera_toml(projection="pinhole", extra=f"near = {near}\nfar = {far}") + BODY)
    with pytest.raises(SceneError, match=r"camera\.near: need 1e-12 <= near < far <= 1e\+12 and far/near <= 1e\+06"):
        load_scene(path)


def test_16_overrides_give_the_same_scene_as_the_file(write_scene):
    # --width/--height/--spp through with_overrides equal the same values written in the file.
    base = load_scene(write_scene(camera_toml() + '[render]\npattern = "jitter"\nspp = 4\nseed = 3\n' + BODY))
    direct = load_scene(write_scene(camera_toml(width=32, height=24) + '[render]\npattern = "jitter"\nspp = 9\n'
                                    "seed = 3\n" + BODY, "direct.toml"))
    over = base.with_overrides(width=32, height=24, spp=9)
    np.testing.assert_array_equal(over.camera.screen_from_world.matrix, direct.camera.screen_from_world.matrix)
    np.testing.assert_array_equal(over.render.pattern.offsets, direct.render.pattern.offsets)
    assert over.render.pattern.name == "jitter" and over.render.seed == 3


def test_16b_overrides_of_anything_but_the_size_keep_the_scene_s_camera(write_scene):
    # a camera moved after loading (castline.hw6's shifted geometry) is not rebuilt from the file's settings
    base = load_scene(write_scene(camera_toml() + BODY))
    moved = shifted_geometry(base, 0.25, -0.5)
    for over in (moved.with_overrides(pipeline="raycast"), moved.with_overrides(spp=4, visibility="painter")):
        assert over.camera is moved.camera
    resized = moved.with_overrides(width=48)
    assert resized.camera.width == 48 and resized.camera.height == base.camera.height


def test_matrix_transforms_are_judged_singular_by_condition_not_by_size(scene_from):
    from castline.errors import SceneError

    def scene(rows):
        return scene_from(camera_toml() + f"""
        [materials.m]
        [[objects]]
        primitive = "sphere"
        material = "m"
        transform = [{{ matrix = {rows} }}]
        """)

    tiny = scene("[[1e-5, 0, 0, 0], [0, 1e-5, 0, 0], [0, 0, 1e-5, 0], [0, 0, 0, 1]]")  # like scale = 1e-5
    np.testing.assert_allclose(tiny.objects[0].world_from_model.matrix[:3, :3], 1e-5 * np.eye(3))
    with pytest.raises(SceneError, match=r"objects\[0\]\.transform\[0\]\.matrix: matrix is singular"):
        scene("[[1, 2, 3, 0], [2, 4, 6, 0], [0, 0, 1, 0], [0, 0, 0, 1]]")
