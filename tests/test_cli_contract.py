"""The contract of the commands and of what a scene key reaches: defaults, names and formats the README states.

Each value here is typed from the README (and docs/), not read from the code,
so a changed default, a reordered column, a dropped seed or a switched decode
fails here.  ``tests/mutations.py`` ("the contract layer") applies the
alternatives one at a time.
"""

import os
import subprocess
import sys

import numpy as np
import OpenImageIO as oiio
import pytest

from castline import cli
from castline.commands import sweep
from castline.film import write_image
from castline.metrics import HALF_STEP
from castline.scene import load_scene
from castline.shading.texture_table import PROBES, TextureTable


SCENE = """
[camera]
position = [0.4, 0.6, -6.0]
look_at = [0.0, 0.0, 0.0]
width = 24
height = 16
[render]
spp = 4
pattern = "jitter"
seed = 7
[[lights]]
type = "directional"
direction = [-0.4, 0.6, -0.7]
color = [0.8, 0.8, 0.8]
[materials.m]
shading = "phong"
{material}
[[objects]]
primitive = "sphere"
subdivisions = 2
material = "m"
{extra}
"""


def write_scene(tmp_path, material="", extra=""):
    path = tmp_path / "s.toml"
    path.write_text(SCENE.format(material=material, extra=extra))
    return path


def srgb_decode(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def write_png8(path, codes):
    codes = np.asarray(codes, np.uint8)
    out = oiio.ImageOutput.create(str(path))
    out.open(str(path), oiio.ImageSpec(codes.shape[1], codes.shape[0], codes.shape[2], oiio.UINT8))
    out.write_image(codes)
    out.close()


@pytest.mark.parametrize("argv, flag, documented", [
    (["validate", "s.toml", "i.png"], "pipeline", "scanline"),  # "--pipeline scanline|raycast", scanline first
    (["compare"], "integrator", "local"),  # castline's own local integrator in Mitsuba unless named
    (["sweep"], "quick", False),
])
def test_01_command_defaults_are_the_documented_ones(argv, flag, documented):
    assert getattr(cli._parser().parse_args(argv), flag) == documented
    assert getattr(cli._parser(argv[0]).parse_args(argv), flag) == documented  # as main() builds it


def options(parser, command):
    """Every option of ``parser``'s ``command``: (option strings, dest, default, choices, nargs)."""
    (sub,) = [action for action in parser._actions if action.dest == "command"]
    return [(tuple(a.option_strings), a.dest, a.default, a.choices, a.nargs) for a in sub.choices[command]._actions]


@pytest.mark.parametrize("columns", ["57", "133", "", "x"])
def test_01c_help_is_argparses_own_at_the_terminals_width(monkeypatch, columns):
    import argparse
    import shutil

    monkeypatch.setenv("COLUMNS", columns)
    ours = [cli._parser().format_help(), cli._parser("render")._subparsers._group_actions[0].choices["render"]
            .format_help()]
    monkeypatch.setattr(cli, "_HelpFormatter", argparse.HelpFormatter)  # argparse's, through shutil
    theirs = [cli._parser().format_help(), cli._parser("render")._subparsers._group_actions[0].choices["render"]
              .format_help()]
    assert ours == theirs and cli._terminal_columns() == shutil.get_terminal_size().columns


def test_01b_a_command_parsed_alone_has_every_option_it_has_among_all():
    whole = cli._parser()
    for command in cli.COMMANDS:
        assert options(cli._parser(command), command) == options(whole, command), command
    assert len(options(whole, "render")) > 10 and options(cli._parser("render"), "render")
    # usage lines and errors name every command, whichever one the parser was built for
    assert cli._parser("render").format_usage() == whole.format_usage()
    (sub,) = [action for action in cli._parser("plan")._actions if action.dest == "command"]
    assert list(sub.choices) == list(cli.COMMANDS)


def test_02_a_single_pipeline_render_writes_out_scene_pipeline_png(tmp_path, monkeypatch):
    """README: ``-o`` defaults to out/<scene>-<pipeline>.png."""
    scene = write_scene(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert cli.main(["render", str(scene), "--pipeline", "raycast", "--no-progress"]) == 0
    assert (tmp_path / "out" / "s-raycast.png").is_file()
    assert not (tmp_path / "out" / "s.png").exists()


def test_03_the_sweep_runs_the_documented_sample_counts_against_a_4096_spp_reference():
    """README: both pipelines over 1..64 spp, Mitsuba direct and path over 1..1024, a 4096-spp path reference;
    --quick: 64 x 48 pixels, one repeat."""
    full, quick = sweep.FULL, sweep.QUICK
    assert (min(full.castline_spp), max(full.castline_spp)) == (1, 64)
    assert (min(full.mitsuba_spp), max(full.mitsuba_spp)) == (1, 1024)
    assert full.reference_spp == 4096
    assert (quick.size, quick.repeats) == ((64, 48), 1)


def test_04_sweep_csv_columns_are_in_the_documented_order():
    assert list(sweep.COLUMNS) == ["renderer", "pattern", "filter", "texture", "spp", "seconds", "rmse", "flip",
                                   "nonfinite"]


def test_05_spp_on_the_command_line_keeps_the_scenes_jitter_seed(tmp_path):
    scene = load_scene(write_scene(tmp_path))
    override = scene.with_overrides(spp=9).render.pattern
    assert (override.name, override.count, override.seed) == ("jitter", 9, 7)


def test_06_threads_0_means_one_per_core():
    """README, render.threads: 0 = one per core (in a process without CASTLINE_THREADS)."""
    env = {k: v for k, v in os.environ.items() if k != "CASTLINE_THREADS"}
    child = "import os; from castline.threads import thread_count; print(thread_count(0), thread_count(3), os.cpu_count())"
    zero, three, cores = subprocess.run([sys.executable, "-c", child], env=env, capture_output=True, text=True,
                                        check=True).stdout.split()
    assert (int(zero), int(three)) == (int(cores), 3)


def test_07_a_pixel_differs_when_it_is_more_than_half_an_8_bit_step_away():
    assert HALF_STEP == 0.5 / 255


def test_08_ppm_files_are_binary_p6_with_8_bit_codes_round_255_c_clamped(tmp_path):
    image = np.array([[[0.0, 0.5, 1.0], [2.0, -1.0, 0.2]]], np.float32)
    path = tmp_path / "i.ppm"
    write_image(path, image)
    data = path.read_bytes()
    header = b"P6\n2 1\n255\n"
    assert data.startswith(header), data[:20]
    expected = np.round(np.clip(image, 0.0, 1.0) * 255).astype(np.uint8)
    assert np.frombuffer(data[len(header):], np.uint8).tolist() == expected.ravel().tolist()


def test_09_max_anisotropy_reaches_the_texture_table(tmp_path):
    write_png8(tmp_path / "t.png", np.full((8, 8, 3), 200))
    for cap in (4, 16):
        scene = load_scene(write_scene(
            tmp_path, f'texture = {{ file = "t.png", filter = "anisotropic", max_anisotropy = {cap} }}'))
        assert {int(row[PROBES]) for row in TextureTable(scene).info} == {cap}


def test_10_an_8_bit_environment_map_is_srgb_decoded_and_an_exr_is_not(tmp_path):
    write_png8(tmp_path / "env.png", np.full((4, 8, 3), [64, 128, 255]))
    scene = load_scene(write_scene(tmp_path, extra='[environment]\nlatlong = "env.png"'))
    texels, = scene.environment.texels
    np.testing.assert_allclose(texels, np.broadcast_to(srgb_decode(np.array([64, 128, 255]) / 255), (4, 8, 3)),
                               atol=3e-5)  # OpenImageIO's sRGB curve
    write_image(tmp_path / "env.exr", np.full((4, 8, 3), 0.25, np.float32))
    scene = load_scene(write_scene(tmp_path, extra='[environment]\nlatlong = "env.exr"'))
    np.testing.assert_array_equal(scene.environment.texels[0], 0.25)


def test_11_normal_and_bump_maps_are_read_linear_unless_a_file_says_srgb(tmp_path):
    write_png8(tmp_path / "t.png", np.full((8, 8, 3), 128))
    scene = load_scene(write_scene(tmp_path, 'normal_map = { file = "t.png" }'))
    assert scene.materials["m"].textures.normal_map.srgb is False
    scene = load_scene(write_scene(tmp_path, 'bump = { file = "t.png" }'))
    assert scene.materials["m"].textures.bump.texture.srgb is False
    scene = load_scene(write_scene(tmp_path, 'texture = { file = "t.png" }'))
    assert scene.materials["m"].textures.color.srgb is True
