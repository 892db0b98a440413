"""CLI: renders write images, errors are one line; the plan leaves out unneeded stages."""

import numpy as np
import pytest

from castline import build_plan, cli, load_scene, render
from castline.film import read_image, resolve
from castline.gzpixel import to_gz12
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
    # What the CLI prints is the plan: one line per stage with its mark and its reason.
    plan = build_plan(load_scene(path))
    lines = out.splitlines()
    for stage in plan.stages:
        mark = "[run ]" if stage.runs else "[skip]"
        assert any(line.strip().startswith(mark) and stage.name in line and stage.why in line for line in lines), stage
    # ... and it says what this scene needs: no ambient light, only flat faces, no supersampling.
    assert not plan.runs("ambient term") and plan.runs("directional lights")
    assert plan.runs("flat shading (per face)") and not plan.runs("phong shading (per sample)")
    assert not plan.runs("resolve") and not plan.runs("textures") and not plan.runs("shadow rays")
    # 64 x 48 pixels: rgba8 + Z = 8 B, gz12 = 12 B, float RGB + Z = 16 B per pixel.
    for size in (64 * 48 * 8, 64 * 48 * 12, 64 * 48 * 16):
        assert f"{size:,} B" in out


PLAN_SCENE = """
[render]
pipeline = "{pipeline}"
{render}
[[lights]]
type = "directional"
direction = [-0.3, 0.5, -0.8]
color = [1, 1, 1]
[materials.a]
shading = "{first}"
[materials.b]
shading = "{second}"
[[objects]]
primitive = "box"
material = "a"
closed = {closed}
transform = [{{ translate = [-0.8, 0, 0] }}, {{ rotate_y = 30 }}, {{ rotate_x = 20 }}]
[[objects]]
primitive = "sphere"
subdivisions = 2
radius = 0.7
material = "b"
transform = [{{ translate = [0.9, 0.2, 0.3] }}]
"""

PLAN_CASES = {
    "flat-raycast": dict(pipeline="raycast", render="", first="flat", second="flat", closed="false"),
    "phong-raycast-4spp-closed": dict(pipeline="raycast", render="spp = 4", first="phong", second="phong",
                                      closed="true"),
    "gouraud-flat-scanline-screen-gz6-overlay": dict(
        pipeline="scanline", render='interpolation = "screen"\npattern = "gz6"\nwireframe = "overlay"',
        first="gouraud", second="flat", closed="false"),
    "phong-scanline-wireframe-only": dict(pipeline="scanline", render='wireframe = "only"', first="phong",
                                          second="phong", closed="true"),
    "both-phong-flat-closed": dict(pipeline="both", render="spp = 4", first="phong", second="flat", closed="true"),
    "both-phong": dict(pipeline="both", render="", first="phong", second="phong", closed="false"),
}


@pytest.mark.parametrize("case", PLAN_CASES)
def test_06_the_render_runs_exactly_the_stages_the_plan_runs(scene_from, monkeypatch, case):
    """Every stage with a Python entry point is spied on: a stage the plan runs must be called, a stage it
    leaves out is replaced by a function that raises."""
    import importlib

    import castline.raster
    import castline.raycast
    import castline.shading.shader as shader_module

    render_module = importlib.import_module("castline.render")  # castline.render is also the function
    from castline.commands.compare import compare_pipelines

    scene = scene_from(camera_toml(width=40, height=30) + PLAN_SCENE.format(**PLAN_CASES[case]))
    plan = build_plan(scene)
    spies = {
        "raycast": (castline.raycast, "trace_primary"),
        "rasterize": (castline.raster, "rasterize"),
        "screen-linear weights": (shader_module, "clip_w"),
        "shading": (render_module, "Shader"),
        "streamed shading": (shader_module.Shader, "shade_range"),
        "flat shading (per face)": (shader_module, "_flat_colors"),
        "gouraud shading (per corner)": (shader_module, "_corner_colors"),
        "wireframe": (render_module, "overlay_wireframe"),
    }
    names = {stage.name for stage in plan.stages}
    assert set(spies) | {"resolve", "back-face culling", "difference"} <= names  # a renamed stage fails here
    calls = {name: 0 for name in spies}

    def spy(name, original):
        if not plan.runs(name):
            def forbidden(*args, **kwargs):
                raise AssertionError(f"stage {name!r} ran although the plan leaves it out")
            return forbidden

        def recorded(*args, **kwargs):
            calls[name] += 1
            return original(*args, **kwargs)
        return recorded

    for name, (owner, attribute) in spies.items():
        monkeypatch.setattr(owner, attribute, spy(name, getattr(owner, attribute)))
    shade_calls, resolved, closed_seen = [], [], []
    original_shade, original_resolve = shader_module.Shader.shade, render_module.resolve

    def shade(self, *args, **kwargs):
        shade_calls.append(1)
        return original_shade(self, *args, **kwargs)

    def resolve_spy(colors, pattern, shape, reconstruction=None):
        resolved.append(shape[0] > 1 or (reconstruction is not None and reconstruction.name != "box"))
        return original_resolve(colors, pattern, shape, reconstruction)

    monkeypatch.setattr(shader_module.Shader, "shade", shade)
    monkeypatch.setattr(render_module, "resolve", resolve_spy)
    # Culling: which objects the pipelines are told to cull.
    import castline.world as world_module

    original_dropped = world_module.dropped_faces

    def dropped(world, camera, closed):
        closed_seen.append(np.asarray(closed, bool).copy())
        return original_dropped(world, camera, closed)

    for module in (world_module, castline.raster.clip, castline.raycast.embree):
        if hasattr(module, "dropped_faces"):
            monkeypatch.setattr(module, "dropped_faces", dropped)

    if scene.render.pipeline == "both":
        comparison = compare_pipelines(scene)
        images = [comparison.raycast.image, comparison.raster.image]
    else:
        images = [render(scene).image]
    for name in spies:
        assert (calls[name] > 0) == plan.runs(name), (name, calls[name])
    if plan.runs("streamed shading") and scene.render.pipeline != "both":
        assert not shade_calls  # streamed: no second shading pass after visibility
    if plan.runs("shading") and not plan.runs("streamed shading"):
        assert shade_calls
    assert resolved and all(blends == plan.runs("resolve") for blends in resolved)
    assert closed_seen and all(c.any() == plan.runs("back-face culling") for c in closed_seen)
    for image in images:
        assert np.isfinite(image).all() and image.max() > 0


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
    for name in ("raycast", "scanline"):  # both pipelines' timings, stage by stage
        line = next(line for line in out.splitlines() if line.startswith(f"{name}: "))
        assert "visibility" in line and "shading" in line and line.endswith(" ms"), line
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # no scenes/ here: the shipped default scene renders all the same
    assert cli.main([]) == 0
    assert {p.name for p in (elsewhere / "out").iterdir()} >= {f"default-{n}.png" for n in ("raycast", "scanline")}
