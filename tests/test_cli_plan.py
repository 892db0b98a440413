"""CLI: renders write images, errors are one line; the plan leaves out unneeded stages."""

import numpy as np
import pytest

from castline import build_plan, cli, render
from castline.film import read_image, resolve, to_gz12
from castline.sampling import make_pattern
from conftest import camera_toml

SCENE = """
[[lights]]
type = "directional"
direction = [0, 0, -1]
color = [1, 1, 1]
[materials.m]
shading = "flat"
[[objects]]
primitive = "box"
material = "m"
transform = [{ rotate_y = 30 }, { rotate_x = 20 }]
"""


@pytest.mark.parametrize("suffix", [".png", ".ppm", ".exr"])
def test_01_render_writes_the_image(write_scene, tmp_path, capsys, suffix):
    path = write_scene(camera_toml() + SCENE)
    out = tmp_path / f"img{suffix}"
    assert cli.main(["render", str(path), "-o", str(out), "--width", "40", "--height", "30", "--no-progress"]) == 0
    image = read_image(out)
    assert image.shape == (30, 40, 3)
    assert image.max() > 0.3 and image[0, 0].max() == 0.0  # box lit at the centre, background corner
    assert "40x30" in capsys.readouterr().out


def test_02_errors_are_one_line_without_traceback(write_scene, capsys):
    path = write_scene(camera_toml(fov=200) + SCENE)
    assert cli.main(["render", str(path), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "camera.fov" in err and "200" in err and str(path) in err


def test_03_missing_scene_file(capsys, tmp_path):
    assert cli.main(["plan", str(tmp_path / "none.toml")]) == 2
    assert "scene file not found" in capsys.readouterr().err


def test_04_bad_flag_value(write_scene, capsys):
    path = write_scene(camera_toml() + SCENE)
    assert cli.main(["render", str(path), "--spp", "3", "--no-progress"]) == 2
    assert "render.spp" in capsys.readouterr().err


def test_05_plan_prints_stages_and_frame_buffer_sizes(write_scene, capsys):
    path = write_scene(camera_toml(width=64, height=48) + SCENE)
    assert cli.main(["plan", str(path)]) == 0
    out = capsys.readouterr().out
    assert "[skip] ambient term" in out and "no ambient light" in out
    assert "[skip] phong shading" in out and "[run ] flat shading" in out
    assert "[skip] textures" in out and "[skip] shadow rays" in out
    # 64 x 48 pixels: rgba8 + Z = 8 B, gz12 = 12 B, float RGB + Z = 16 B per pixel.
    for size in (64 * 48 * 8, 64 * 48 * 12, 64 * 48 * 16):
        assert f"{size:,} B" in out


def test_06_a_stage_left_out_is_not_called(scene_from, monkeypatch):
    import castline.film as film
    import castline.shading.classic as classic

    def forbidden(*args, **kwargs):
        raise AssertionError("a stage the plan left out was called")

    flat = scene_from(camera_toml() + SCENE)
    plan = build_plan(flat)
    assert not plan.runs("phong shading (per sample)") and not plan.runs("resolve")
    monkeypatch.setattr(film.np, "tensordot", forbidden)  # 1 spp: no resolve
    assert render(flat).image.max() > 0
    phong = scene_from(camera_toml() + SCENE.replace('"flat"', '"phong"'), name="phong.toml")
    plan = build_plan(phong)
    assert not plan.runs("flat shading (per face)") and not plan.runs("gouraud shading (per corner)")
    monkeypatch.setattr(classic, "_visible_faces", forbidden)  # no per-face or per-corner shading
    monkeypatch.setattr(classic, "_corner_colors", forbidden)
    assert render(phong).image.max() > 0


def test_07_resolve_blends_weighted_samples():
    pattern = make_pattern("gz6")
    np.testing.assert_allclose(pattern.weights.sum(), 1.0)
    colors = np.zeros((6 * 2 * 2, 3))
    colors[:4] = 1.0  # sample 0 of every pixel sees white, the rest see black
    image = resolve(colors, pattern, (6, 2, 2))
    np.testing.assert_allclose(image, pattern.weights[0], rtol=1e-6)


def test_08_gz12_matches_ctoi():
    np.testing.assert_array_equal(to_gz12(np.array([0.0, 0.5, 1.0, 2.0])), [0, 2047, 4095, 4095])


def test_09_unsupported_output_format_fails_before_rendering(write_scene, capsys):
    path = write_scene(camera_toml() + SCENE)
    assert cli.main(["render", str(path), "-o", "picture.gif", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "picture.gif" in err and "unsupported image format" in err and ".png" in err


def test_10_bare_castline_renders_the_default_comparison(tmp_path, monkeypatch, capsys):
    import shutil
    from pathlib import Path

    (tmp_path / "scenes").mkdir()
    shutil.copy(Path(__file__).resolve().parents[1] / "scenes" / "default.toml", tmp_path / "scenes")
    monkeypatch.chdir(tmp_path)
    assert cli.main([]) == 0
    for name in ("raycast", "scanline", "diff", "sheet"):
        assert (tmp_path / "out" / f"default-{name}.png").is_file()
    out = capsys.readouterr().out
    assert "samples differ in visibility" in out and "0 unexplained)" in out
    monkeypatch.chdir(tmp_path / "out")  # no scenes/ here: a clear error, not a traceback
    assert cli.main([]) == 2
    assert "scenes/default.toml not found" in capsys.readouterr().err
