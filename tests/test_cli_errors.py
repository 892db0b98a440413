"""CLI crashes found by review and by the fuzz test: each ends in one error line naming file, field and value.

Each test failed before its fix (a traceback, a wrong field, a silent render or a hang); the
garbage-mesh matrix and the grid/centre cases of the --spp pattern test also guard what already worked.
"""

import importlib
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from castline.cli import main
from conftest import camera_toml

ROOT = Path(__file__).resolve().parents[1]

BODY = """
[[lights]]
type = "directional"
direction = [0, 0, -1]
color = [1, 1, 1]
[materials.m]
shading = "phong"
"""

SPHERE = BODY + '[[objects]]\nprimitive = "sphere"\nmaterial = "m"\nsubdivisions = 1\n'


def cli_error(capsys, *argv):
    """Run ``castline`` in-process; assert exit 2 and one ``castline: error:`` line; return that line."""
    status = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert status == 2, err
    assert err.startswith("castline: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err
    return err


def render_error(capsys, path, *flags, out=None):
    return cli_error(capsys, "render", path, "--no-progress", "--width", 8, "--height", 6,
                     "-o", out or path.with_suffix(".exr"), *flags)


def stop_rendering(monkeypatch, module):
    """Make rendering through ``module`` (castline.render or castline.commands.compare) a test failure."""

    def fail(*args, **kwargs):
        raise AssertionError("rendering started before the output path was checked")

    name = "render" if module == "castline.render" else "compare_pipelines"
    monkeypatch.setattr(importlib.import_module(module), name, fail)


@pytest.mark.parametrize("pipeline, target", [("raycast", "castline.render"), ("both", "castline.commands.compare")])
def test_01_output_below_a_regular_file_fails_before_rendering(write_scene, tmp_path, capsys, monkeypatch,
                                                              pipeline, target):
    stop_rendering(monkeypatch, target)
    (tmp_path / "somefile").write_text("not a directory")
    out = tmp_path / "somefile" / "x.png"
    err = render_error(capsys, write_scene(camera_toml() + SPHERE), "--pipeline", pipeline, out=out)
    assert f"-o {out}" in err and "somefile" in err and "not a directory" in err


def test_02_output_with_an_unsupported_suffix_names_it(write_scene, tmp_path, capsys, monkeypatch):
    stop_rendering(monkeypatch, "castline.commands.compare")
    err = render_error(capsys, write_scene(camera_toml() + SPHERE), "--pipeline", "both", out=tmp_path / "x.jpg")
    assert "x.jpg" in err and "'.jpg'" in err and ".png" in err


def test_03_output_that_is_a_directory(write_scene, tmp_path, capsys, monkeypatch):
    stop_rendering(monkeypatch, "castline.render")
    (tmp_path / "x.exr").mkdir()
    err = render_error(capsys, write_scene(camera_toml() + SPHERE), out=tmp_path / "x.exr")
    assert "x.exr" in err and "is a directory" in err


@pytest.mark.parametrize("near, far, value", [("1e-300", "10.0", "1e-300"), ("1e-5", "100.0", "far/near"),
                                              ("1.0", "1e300", "1e+300")])
def test_04_pinhole_near_far_are_bounded(write_scene, capsys, near, far, value):
    path = write_scene(camera_toml(projection="pinhole", extra=f"near = {near}\nfar = {far}") + SPHERE)
    err = render_error(capsys, path)
    assert str(path) in err and "camera.near" in err and value in err


def test_05_scipy_and_charset_normalizer_are_dependencies():
    # trimesh computes vertex normals through scipy.sparse (and logs a traceback without it) and
    # decodes non-UTF-8 text through charset_normalizer (garbage .obj files said "No module named ...").
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    names = {dep.split(">")[0].split("=")[0].strip().lower() for dep in project["dependencies"]}
    assert {"scipy", "charset-normalizer"} <= names


GARBAGE = {
    "binary": bytes(range(256)) * 3,
    "empty": b"",
    "text": b"this is not a mesh\n" * 4,
    "overflow": b"v 0 0 1e400\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "huge": b"v 0 0 1e200\nv 1e200 0 0\nv 0 1e200 0\nf 1 2 3\n",
}


def _truncated(suffix):
    import trimesh

    data = trimesh.creation.box().export(file_type=suffix[1:])
    data = data if isinstance(data, bytes) else data.encode()
    return data[: len(data) // 2]


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".stl", ".asc"])
@pytest.mark.parametrize("kind", [*GARBAGE, "truncated"])
def test_06_garbage_mesh_files_are_one_line_errors(write_scene, tmp_path, capsys, suffix, kind):
    if kind == "truncated":
        data = (ROOT / "scenes" / "pyramid.asc").read_bytes()[:300] if suffix == ".asc" else _truncated(suffix)
    else:
        data = GARBAGE[kind]
    (tmp_path / f"bad{suffix}").write_bytes(data)
    path = write_scene(camera_toml() + BODY + f'[[objects]]\nmesh = "bad{suffix}"\nmaterial = "m"\n')
    err = render_error(capsys, path)
    assert f"bad{suffix}" in err and "objects[0].mesh" in err


def test_07_face_index_beyond_the_vertices(write_scene, tmp_path, capsys):
    # Found by the fuzz (a byte flipped in a binary PLY): trimesh's vertex normals raised IndexError.
    (tmp_path / "bad.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99\n")
    path = write_scene(camera_toml() + BODY + '[[objects]]\nmesh = "bad.ply"\nmaterial = "m"\n')
    err = render_error(capsys, path)
    assert "bad.ply" in err and "objects[0].mesh" in err and "face index 99" in err


def test_08_trimesh_log_records_do_not_reach_the_terminal(tmp_path):
    # Without scipy (a fresh install before it was a dependency) trimesh logged a traceback per mesh;
    # an empty cache, so trimesh builds the meshes
    code = ("import sys; sys.modules['scipy'] = None; from castline.cli import main; "
            f"sys.exit(main(['plan', {str(ROOT / 'scenes' / 'default.toml')!r}]))")
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env)
    assert run.returncode == 0 and run.stderr == "", run.stderr


@pytest.mark.parametrize("seed", [-1, 2**63])
def test_09_seed_is_checked_under_render_seed(write_scene, capsys, seed):
    path = write_scene(camera_toml() + f'[render]\npattern = "jitter"\nspp = 4\nseed = {seed}\n' + SPHERE)
    err = render_error(capsys, path)
    assert str(path) in err and "render.seed" in err and str(seed) in err


@pytest.mark.parametrize("flag", ["--width", "--height"])
def test_10_width_and_height_flags_are_capped_like_the_file(write_scene, capsys, flag):
    path = write_scene(camera_toml() + SPHERE)
    err = cli_error(capsys, "render", path, "--no-progress", "--width", 2, "--height", 2, flag, 40000,
                    "-o", path.with_suffix(".exr"))
    assert str(path) in err and flag in err and "40000" in err and "32768" in err


def test_11_overrides_are_validated_not_ignored(write_scene):
    from castline import SceneError, load_scene

    scene = load_scene(write_scene(camera_toml() + SPHERE))
    for flag, value in [("width", 0), ("height", -3), ("spp", 0), ("pipeline", "fast")]:
        with pytest.raises(SceneError, match=f"--{flag}.*{value}"):
            scene.with_overrides(**{flag: value})


def test_12_transform_overflow_is_rejected(write_scene, capsys):
    path = write_scene(camera_toml() + SPHERE + "transform = [{ scale = 1e300 }, { scale = 1e300 }]\n")
    err = render_error(capsys, path)
    assert str(path) in err and "objects[0].transform" in err and "inf" in err and "1e+12" in err


def test_13_world_positions_beyond_the_coordinate_bound_are_rejected(write_scene, capsys):
    path = write_scene(camera_toml() + SPHERE + "transform = [{ translate = [1e200, 0, 0] }]\n")
    err = render_error(capsys, path)
    assert "objects[0].transform" in err and "1e+200" in err and "1e+12" in err


def test_14_camera_whose_view_vector_overflows_is_rejected(write_scene, capsys):
    path = write_scene(camera_toml(position="[1e308, 0, 0]", look_at="[-1e308, 0, 0]") + SPHERE)
    err = render_error(capsys, path)
    assert str(path) in err and "camera.position" in err and "1e+308" in err


def test_15_projective_matrix_rows_are_rejected(write_scene, capsys):
    matrix = "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.5, 1]]"
    path = write_scene(camera_toml() + SPHERE + f"transform = [{{ scale = 2 }}, {{ matrix = {matrix} }}]\n")
    err = render_error(capsys, path)
    assert "objects[0].transform[1].matrix" in err and "[0.0, 0.0, 0.5, 1.0]" in err


GZ6_SCENE = ROOT / "scenes" / "gzrender-asc.toml"


def test_16_spp_flag_on_a_gz6_scene_needs_6(tmp_path, capsys):
    err = render_error(capsys, GZ6_SCENE, "--spp", 4, out=tmp_path / "x.exr")
    assert str(GZ6_SCENE) in err and "--spp" in err and "gz6" in err and "spp = 4" in err


@pytest.mark.parametrize("pattern, spp, expected", [("gz6", 6, "gz6"), ("jitter", 9, "jitter"), ("grid", 16, "grid"),
                                                    ("centre", 4, "grid"), ("centre", 1, "centre")])
def test_17_spp_flag_keeps_a_compatible_pattern(write_scene, pattern, spp, expected):
    from castline import load_scene
    from castline.sampling import make_pattern

    path = write_scene(camera_toml() + f'[render]\npattern = "{pattern}"\nseed = 7\n' + SPHERE)
    got = load_scene(path).with_overrides(spp=spp).render.pattern
    want = make_pattern(expected, spp, seed=7)
    assert got.name == expected and (got.offsets == want.offsets).all() and (got.weights == want.weights).all()


def test_18_spp_is_capped(write_scene, capsys):
    path = write_scene(camera_toml(width=1, height=1) + "[render]\nspp = 1000000\n" + SPHERE)
    err = cli_error(capsys, "plan", path)
    assert str(path) in err and "render.spp" in err and "1000000" in err and "4096" in err
    # The flag: found by the fuzz, --spp 1000000 at 24 x 18 went to the kernel's OOM killer.
    path = write_scene(camera_toml() + SPHERE, "flag.toml")
    err = cli_error(capsys, "render", path, "--no-progress", "--width", 1, "--height", 1, "--spp", 1000000,
                    "-o", path.with_suffix(".exr"))
    assert "--spp" in err and "1000000" in err and "4096" in err


def test_19_output_pixels_are_capped_before_allocating(write_scene, capsys):
    path = write_scene(camera_toml(width=16384, height=16384) + SPHERE)
    err = cli_error(capsys, "plan", path)
    assert "camera.width x camera.height" in err and "268435456" in err and "67108864" in err
    small = write_scene(camera_toml(width=64, height=64) + "[render]\nspp = 4096\n" + SPHERE, "small.toml")
    err = cli_error(capsys, "render", small, "--no-progress", "--width", 16384, "--height", 8192,
                    "-o", small.with_suffix(".exr"))
    assert "--width x --height" in err and "16384 x 8192" in err


def test_20_threads_are_capped(write_scene, capsys):
    path = write_scene(camera_toml() + "[render]\nthreads = 100000\n" + SPHERE)
    err = cli_error(capsys, "plan", path)
    assert "render.threads" in err and "100000" in err and "1024" in err


@pytest.mark.parametrize("primitive, key, value, words", [
    ("sphere", "subdivisions", "9", ["9", "0..8"]),
    ("sphere", "subdivisions", "2.5", ["2.5", "integer"]),
    ("cylinder", "sections", "100000", ["100000", "3..65536"]),
    ("cone", "sections", "2", ["2", "3..65536"]),
    ("plane", "segments", "2000", ["2000", "1..1024"]),
    ("torus", "major_radius", "1e300", ["1e+300", "1e+10"]),
    ("torus", "minor_radius", "5.5e11", ["550000000000.0", "1e+10"]),  # fuzz: trimesh's int64 merge overflowed
])
def test_21_primitive_parameters_are_capped(write_scene, capsys, primitive, key, value, words):
    path = write_scene(camera_toml() + BODY + f'[[objects]]\nprimitive = "{primitive}"\nmaterial = "m"\n'
                       f"{key} = {value}\n")
    err = cli_error(capsys, "plan", path)
    assert f"objects[0].{key}" in err and all(w in err for w in words), err


@pytest.mark.parametrize("text, field", [("fov = 1" + "0" * 400, "camera.fov"), ("fov = 1e-300", "camera.fov")],
                         ids=["400-digit-int", "1e-300"])
def test_22_numbers_beyond_float64_or_useless_fov(write_scene, capsys, text, field):
    path = write_scene(camera_toml().replace("fov = 40.0", text) + SPHERE)
    err = cli_error(capsys, "plan", path)
    assert field in err


def test_23_light_direction_with_huge_components_is_normalised_without_overflow(write_scene, capsys):
    from castline import load_scene

    path = write_scene(camera_toml() + SPHERE.replace("direction = [0, 0, -1]", "direction = [1e308, 1e308, 0]"))
    direction = load_scene(path).lights[0].direction
    assert abs(direction[0] - 2**-0.5) < 1e-12 and abs(direction[1] - 2**-0.5) < 1e-12


def test_24_primitive_sizes_below_1e_12_are_rejected(write_scene, capsys):
    # Found by the fuzz: trimesh's icosphere divides by a radius of 1e-300 (0/0).
    path = write_scene(camera_toml() + SPHERE + "radius = 1e-300\n")
    err = cli_error(capsys, "plan", path)
    assert "objects[0].radius" in err and "1e-300" in err and "1e-12" in err


def test_25_asc_normals_with_huge_components_are_normalised_without_overflow(write_scene, tmp_path):
    # Found by the fuzz: a normal of (1e308, 1e308, 0) overflowed while being normalised.
    from castline import load_scene

    (tmp_path / "n.asc").write_text("triangle\n0 0 0 1e308 1e308 0 0 0\n1 0 0 0 0 -1 1 0\n0 1 0 0 0 -1e-300 0 1\n")
    path = write_scene(camera_toml() + BODY + '[[objects]]\nmesh = "n.asc"\nmaterial = "m"\n')
    normals = load_scene(path).objects[0].mesh.normals
    assert abs(normals[0, 0] - 2**-0.5) < 1e-12 and normals[2, 2] == -1.0


def test_26_tiny_overall_scale_is_rejected(write_scene, capsys):
    # A scale of 1e-200 made the normal matrix 1e200 and the world normals overflow while shading.
    path = write_scene(camera_toml() + SPHERE + "transform = [{ scale = 1e-200 }]\n")
    err = render_error(capsys, path)
    assert "objects[0].transform" in err and "1e+200" in err and "1e-12..1e12" in err


@pytest.mark.parametrize("key", ["background", "wire_color"])
def test_27_colours_that_overflow_float32_are_rejected(write_scene, capsys, key):
    # The background and the wire colour reach the float32 image unshaded: 1e300 made it inf.
    path = write_scene(camera_toml() + f'[render]\nwireframe = "overlay"\n{key} = [1e300, 0, 0]\n' + SPHERE)
    err = render_error(capsys, path, "--pipeline", "scanline")
    assert f"render.{key}" in err and "1e+300" in err and "1e+12" in err


@pytest.mark.slow
def test_28_default_render_prints_nothing_on_stderr(tmp_path):
    # From the repository root with the default scene, as the README says; stderr must be empty
    # (no traceback, no library warnings), both with scipy installed and without it.
    for block in ("", "sys.modules['scipy'] = None; "):
        code = f"import sys; {block}from castline.cli import main; sys.exit(main(sys.argv[1:]))"
        run = subprocess.run([sys.executable, "-c", code, "render", "--no-progress", "-o", str(tmp_path / "x.png")],
                             cwd=ROOT, capture_output=True, text=True, timeout=300)
        assert run.returncode == 0 and run.stderr == "", run.stderr
        assert (tmp_path / "x-sheet.png").is_file()
