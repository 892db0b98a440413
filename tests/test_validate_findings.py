"""`castline validate` on constructed pairs: a known mistake on top of an unrelated difference, non-finite pixels,
converted inputs, exit statuses and the words of its messages (issue 26).

The mistakes are made by array operations on castline's own render, not by castline with the mistake, so the
direction of a shift and the curve of a gamma are known answers: ``theirs[:, 1:] = ours[:, :-1]`` is their image
moved one pixel right (+x), ``theirs[1:] = ours[:-1]`` one pixel down (+y).
"""

import re
import textwrap

import numpy as np
import pytest

from castline import cli, load_scene, render
from castline.colour import srgb_encode
from castline.commands.mistakes import moved, signed
from castline.commands.validate import Measures, explains, report_lines, validate
from castline.film import write_image
from castline.metrics import ONE_STEP, image_metrics
from test_validate import scene_text

W, H = 64, 48


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    path = tmp_path_factory.mktemp("validate") / "scene.toml"
    path.write_text(textwrap.dedent(scene_text()))
    return load_scene(path)


@pytest.fixture(scope="module")
def ours(scene):
    return render(scene, pipeline="scanline").image.astype(np.float64)


def moved_right(image):
    """``image`` moved one pixel to the right (+x); column 0 keeps its own pixels."""
    out = image.copy()
    out[:, 1:] = image[:, :-1]
    return out


def lines_of(result, scene):
    return "\n".join(report_lines(result, "theirs.png", scene, "scanline"))


def test_01_a_shift_under_a_few_changed_pixels_is_named_and_what_remains_is_the_changed_pixels(scene, ours):
    theirs = moved_right(ours)
    rng = np.random.default_rng(7)
    changed = {(int(y), int(x)) for y, x in zip(rng.integers(0, H, 40), rng.integers(1, W, 40))}
    for y, x in changed:
        theirs[y, x] = [1.0, 0.0, 1.0]  # magenta: unrelated to any convention
    result = validate(scene, theirs)
    assert [d.name for d in result.diagnoses] == ["one-pixel shift"]
    shift = result.diagnoses[0]
    assert "moved by (+1, 0) px (+x right, +y down)" in shift.detail
    # the RMSE alone would not name it: the magenta pixels keep most of it
    assert shift.after.rmse > 0.5 * shift.before.rmse
    # what remains: the changed pixels and column 0 (castline's shifted render sees new scene there), no more
    corrected = result.corrected
    off = np.abs(theirs - corrected).max(axis=2) > ONE_STEP
    assert {(y, x) for y, x in changed if off[y, x]} == changed
    assert off[:, 1:].sum() == len(changed)
    assert shift.after.share == pytest.approx(off.mean(), abs=1e-12)
    assert result.remaining == image_metrics(corrected, theirs)
    text = lines_of(result, scene)
    assert re.search(r"remaining after correcting one-pixel shift: RMSE [0-9.]+, pixels over 1/255 [0-9.]+%", text)
    assert result.status == 1


def test_02_a_shift_down_is_plus_y(scene, ours):
    theirs = ours.copy()
    theirs[1:] = ours[:-1]
    result = validate(scene, theirs)
    assert result.diagnoses[0].name == "one-pixel shift"
    assert "moved by (0, +1) px" in result.diagnoses[0].detail
    assert "-0" not in lines_of(result, scene).replace(str(scene.source), "")  # no signed zero (the path may hold one)


def test_03_a_gamma_encoded_image_with_another_ambient_term_is_named_and_the_ambient_remains(scene, ours, tmp_path):
    other = tmp_path / "ambient.toml"
    other.write_text(textwrap.dedent(scene_text()).replace("color = [0.15, 0.15, 0.15]", "color = [0.3, 0.3, 0.3]"))
    brighter = render(load_scene(other), pipeline="scanline").image.astype(np.float64)
    theirs = srgb_encode(brighter)
    result = validate(scene, theirs)
    assert [d.name for d in result.diagnoses] == ["gamma mismatch"]
    assert "sRGB-encoded" in result.diagnoses[0].detail
    np.testing.assert_array_equal(result.corrected, srgb_encode(ours))
    remaining = result.remaining
    assert remaining == image_metrics(srgb_encode(ours), theirs)
    assert remaining["rmse"] > 0.01  # the ambient term is still there, and said
    assert remaining["rmse"] < 0.5 * result.metrics["rmse"]
    assert "remaining after correcting gamma mismatch" in lines_of(result, scene)


def test_04_a_shift_and_a_gamma_at_once_are_both_named(scene, ours):
    theirs = srgb_encode(moved_right(ours))
    result = validate(scene, theirs)
    assert sorted(d.name for d in result.diagnoses) == ["gamma mismatch", "one-pixel shift"]
    # only column 0 can remain: castline's shifted render sees there what their moved copy cannot
    assert (np.abs(theirs - result.corrected)[:, 1:] <= 1e-12).all()
    assert "+".join(sorted(d.name for d in result.diagnoses)) in "+".join(sorted(
        re.search(r"remaining after correcting (.*): RMSE", lines_of(result, scene)).group(1).split(" + ")))


def test_05_without_an_explanation_the_closest_candidate_is_named_with_its_rmse_before_and_after(scene, ours):
    theirs = ours + np.random.default_rng(0).normal(0.0, 0.01, ours.shape)  # noise: no convention makes it
    result = validate(scene, theirs)
    assert result.diagnoses == [] and result.closest is not None and result.status == 1
    c = result.closest
    assert c.before.rmse == pytest.approx(result.metrics["rmse"], rel=1e-12) and c.after != c.before
    assert f"closest: {c.name}: " in lines_of(result, scene)
    assert f"RMSE {c.before.rmse:.4g} -> {c.after.rmse:.4g}" in lines_of(result, scene)


def test_06_one_nan_and_one_inf_pixel_exit_1_and_are_named(scene, ours, tmp_path, capsys):
    theirs = ours.copy()
    theirs[5, 7] = [np.nan, 0.2, 0.2]
    theirs[30, 3, 1] = np.inf
    path = tmp_path / "theirs.exr"
    write_image(path, theirs.astype(np.float32))
    status = cli.main(["validate", str(scene.source), str(path), "-o", str(tmp_path), "--no-progress"])
    out = capsys.readouterr().out
    assert status == 1
    assert "non-finite: 2 pixels of their image (x, y): (7, 5) NaN, (3, 30) +inf" in out
    assert "no defect" not in out and not re.search(r"(RMSE|PSNR|max abs) nan", out)
    # the rest of the image is castline's own: the statistics of the finite pixels are those of a match
    assert "RMSE 0," in out and "max abs 0," in out


def test_07_the_heat_map_shows_the_non_finite_pixels_green(scene, ours):
    from castline.report.panels import NONFINITE
    from castline.report.sheets import signed_panel

    theirs = ours.copy()
    theirs[5, 7] = np.nan
    panel = signed_panel(ours, theirs, "t")
    factor = panel.image.shape[1] // W  # enlarged by a whole factor
    green = (panel.image == np.float32(NONFINITE)).all(axis=2)
    assert green[5 * factor, 7 * factor] and green.sum() == factor * factor


def test_08_a_matching_image_exits_0_and_a_differing_one_1(scene, ours, tmp_path, capsys):
    path = tmp_path / "same.exr"
    write_image(path, ours.astype(np.float32))
    assert cli.main(["validate", str(scene.source), str(path), "-o", str(tmp_path), "--no-progress"]) == 0
    assert "no defect" in capsys.readouterr().out
    write_image(path, (ours + 3 * ONE_STEP).astype(np.float32))
    assert cli.main(["validate", str(scene.source), str(path), "-o", str(tmp_path), "--no-progress"]) == 1


def test_09_a_grey_16_bit_png_is_converted_and_said_and_a_wrong_size_names_both(scene, ours, tmp_path, capsys):
    import OpenImageIO as oiio

    path = tmp_path / "grey.png"
    grey = np.round(ours.mean(axis=2, keepdims=True) * 65535).astype(np.uint16)
    out = oiio.ImageOutput.create(str(path))
    out.open(str(path), oiio.ImageSpec(W, H, 1, oiio.UINT16))
    out.write_image(grey)
    out.close()
    cli.main(["validate", str(scene.source), str(path), "-o", str(tmp_path), "--no-progress"])
    assert "read as RGB: 16-bit codes divided by 65535 (no transfer curve), grey copied to R, G and B" \
        in capsys.readouterr().out
    write_image(path, np.zeros((10, 12, 3)))
    assert cli.main(["validate", str(scene.source), str(path), "-o", str(tmp_path)]) == 2
    assert "the image is 12x10 pixels, the scene renders 64x48" in capsys.readouterr().err


def test_10_shifts_never_read_minus_zero():
    assert signed(-0.0) == "0" and signed(0.0) == "0" and signed(-0.5) == "-0.5" and signed(1.0) == "+1"
    assert moved(-0.0, 1.0) == "(0, +1) px (+x right, +y down)"


def test_11_a_correction_explains_by_the_share_or_the_median_never_by_making_either_worse():
    before = Measures(rmse=0.1, share=0.4, median=0.0, max_abs=1.0)
    assert explains(before, Measures(0.09, 0.02, 0.0, 1.0))  # the share falls 20-fold, the RMSE barely
    assert not explains(before, Measures(0.09, 0.5, 0.0, 1.0))  # more pixels off
    assert not explains(before, Measures(0.1, 0.02, 0.0, 1.0))  # the RMSE does not fall
    flat = Measures(rmse=0.2, share=0.7, median=0.3, max_abs=0.4)
    assert explains(flat, Measures(0.15, 0.7, 0.1, 0.4))  # every pixel still off, but by a third as much
    assert not explains(flat, Measures(0.15, 0.7, 0.2, 0.4))
    faint = Measures(rmse=0.003, share=0.0, median=0.003, max_abs=0.003)  # every pixel within 1/255
    assert not explains(faint, Measures(0.0025, 0.0, 0.0025, 0.003))  # no share to halve: nothing is removed


def test_12_validate_tells_its_progress(scene, ours):
    told = []
    validate(scene, moved_right(ours), progress=told.append)
    assert told[0] == "castline's render" and "with one-pixel shift" in told


def test_13_a_half_pixel_centre_mistake_under_legitimate_differences_is_named(scene):
    from castline.commands.mistakes import shifted

    theirs = render(shifted(scene, 0.5, 0.5), pipeline="scanline").image.astype(np.float64)  # 'half' centres
    legitimate = np.random.default_rng(3).random((H, W)) < 0.01
    theirs[legitimate] += 0.05  # another renderer's own differences on 1% of the pixels
    result = validate(scene, theirs)
    assert [d.name for d in result.diagnoses] == ["half-pixel shift"]
    assert result.diagnoses[0].detail.startswith("their image is castline's moved by (-0.5, -0.5) px (+x right, "
                                                 "+y down): it uses the 'half' pixel-centre convention")
    remaining = np.abs(theirs - result.corrected).max(axis=2) > ONE_STEP
    np.testing.assert_array_equal(remaining, legitimate)  # what remains is exactly their own differences
