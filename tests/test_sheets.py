"""Sheets: colour maps with known answers, panels that keep every differing pixel, the layout."""

import numpy as np
import pytest

from castline.film import read_image
from castline.report.panels import MAX_PANEL_WIDTH, MIN_PANEL_WIDTH, heat, heat_map, picture, write_sheet

EIGHT_BIT = 1.0 / 255.0


@pytest.fixture(params=["sampled", "from the cache"])
def magma_cache(request, tmp_path, monkeypatch):
    """An empty user cache, where the magma table is sampled; then a second process's view, read from it."""
    from castline.report import panels

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    panels._magma_table.cache_clear()
    if request.param == "from the cache":
        panels._magma_table()
        panels._magma_table.cache_clear()
        import OpenImageIO as oiio

        monkeypatch.setattr(oiio.ImageBufAlgo, "color_map", lambda *a, **k: pytest.fail("sampled again"))
    yield
    monkeypatch.undo()
    panels._magma_table.cache_clear()


def test_01_magma_is_matplotlibs_map_in_display_values(magma_cache):
    from matplotlib import colormaps

    x = np.linspace(0.0, 1.0, 41, dtype=np.float32)[None, :]
    ours = heat_map(x, 0.0, 1.0, "magma")[0]
    theirs = colormaps["magma"](x[0])[:, :3]
    # OpenImageIO interpolates its knots linearly in linear light, matplotlib 256 entries in display values:
    # they part most near black, where the sRGB curve is steepest (0.026 at 1/40); unconverted linear
    # values would be 0.2 too dark at the middle
    np.testing.assert_allclose(ours, theirs, atol=0.03)


def test_02_the_diverging_map_is_blue_white_red_and_clamps():
    ends = heat_map(np.array([[-3.0, -1.0, 0.0, 1.0, 3.0]]), -1.0, 1.0, "diverging")[0]
    np.testing.assert_allclose(ends[2], [1.0, 1.0, 1.0], atol=1e-6)  # zero is white
    assert ends[1][2] > ends[1][0] + 0.4  # low: blue
    assert ends[3][0] > ends[3][2] + 0.4  # high: red
    np.testing.assert_array_equal(ends[0], ends[1])
    np.testing.assert_array_equal(ends[4], ends[3])


def test_03_gray_r_is_white_at_low_and_black_at_high():
    np.testing.assert_array_equal(heat_map(np.array([[0.0, 1.0]]), 0.0, 1.0, "gray_r")[0], [[1, 1, 1], [0, 0, 0]])


@pytest.mark.parametrize("colours, value, low, high", [("magma", 1.0, 0.0, 1.0), ("gray_r", 1.0, 0.0, 1.0),
                                                        ("diverging", -1.0, -1.0, 1.0)])
def test_04_a_wide_heat_map_keeps_a_single_differing_pixel(colours, value, low, high):
    width = 3 * MAX_PANEL_WIDTH + 5
    values = np.zeros((30, width))
    values[17, 1000] = value
    panel = heat(values, low, high, colours, "t")
    assert panel.image.shape[1] <= MAX_PANEL_WIDTH
    lone = heat_map(np.array([[value]]), low, high, colours)[0, 0]
    found = np.all(np.abs(panel.image - lone) < 1e-6, axis=2)
    assert found.sum() == 1 and np.argwhere(found)[0].tolist() == [17 // 4, 1000 // 4]


def test_05_pictures_are_reduced_by_block_means_and_enlarged_by_repeats():
    rng = np.random.default_rng(5)
    wide = rng.random((8, 2 * MAX_PANEL_WIDTH, 3))
    np.testing.assert_allclose(picture(wide, "t").image[3, 7], wide[6:8, 14:16].mean(axis=(0, 1)))
    small = rng.random((10, 100, 3))
    enlarged = picture(small, "t").image
    factor = MIN_PANEL_WIDTH // 100
    assert enlarged.shape == (10 * factor, 100 * factor, 3)
    np.testing.assert_array_equal(enlarged[::factor, ::factor], small)


def test_06_the_sheet_holds_each_image_unchanged_under_its_title(tmp_path):
    rng = np.random.default_rng(6)
    first = np.round(rng.random((40, MIN_PANEL_WIDTH, 3)) * 255) / 255
    second = np.full((40, MIN_PANEL_WIDTH, 3), 0.5)
    path = tmp_path / "sheet.png"
    write_sheet(path, [[picture(first, "first"), heat(np.zeros((40, MIN_PANEL_WIDTH)), 0, 1, "magma", "second")],
                       [picture(second, "third\nof two lines")]], title="a sheet")
    sheet = read_image(path)
    hits = [(y, x) for y in range(sheet.shape[0] - 39) for x in range(sheet.shape[1] - MIN_PANEL_WIDTH + 1)
            if abs(sheet[y, x, 0] - first[0, 0, 0]) < EIGHT_BIT / 2
            and np.abs(sheet[y:y + 40, x:x + MIN_PANEL_WIDTH] - first).max() < EIGHT_BIT / 2]
    assert len(hits) == 1
    y, x = hits[0]
    above = sheet[y - 20:y - 1, x:x + MIN_PANEL_WIDTH]
    assert (above < 0.5).any(), "no title drawn above the image"
    assert (sheet[:20] < 0.5).any(), "no sheet title"
    grey = np.all(np.abs(sheet - 0.5) < EIGHT_BIT, axis=2)
    assert grey.sum() >= 40 * MIN_PANEL_WIDTH  # the second row's image


def test_07_the_diverging_map_is_linear_between_its_knots():
    from castline.report.panels import DIVERGING_KNOTS

    blue, white, red = np.reshape(DIVERGING_KNOTS, (3, 3))
    # on [-1, 1], -0.4 lies 0.6 of the way from blue (-1) to white (0), and 0.9 lies 0.9 of the way to red
    got = heat_map(np.array([[-0.4, 0.9]]), -1.0, 1.0, "diverging")[0]
    np.testing.assert_allclose(got[0], 0.4 * blue + 0.6 * white, atol=1e-6)
    np.testing.assert_allclose(got[1], 0.1 * white + 0.9 * red, atol=1e-6)


def test_08_titles_are_dark_glyphs_on_white_paper(tmp_path):
    # the title band: glyph strokes are dark, but most of the band (between and around letters) stays paper
    path = tmp_path / "sheet.png"
    write_sheet(path, [[picture(np.full((40, MIN_PANEL_WIDTH, 3), 0.5), "x")]], title="a title of some words")
    band = read_image(path)[:12 + 20].min(axis=2)
    dark, paper = (band < 0.25).mean(), (band == 1.0).mean()
    assert 0.005 < dark < 0.1 and paper > 0.85, (dark, paper)


@pytest.mark.parametrize("suffix", [".png", ".exr"])
def test_09_a_sheet_holds_the_same_display_values_in_8_bit_and_float_files(tmp_path, suffix):
    grey = np.full((40, MIN_PANEL_WIDTH, 3), 0.5)
    write_sheet(tmp_path / f"s{suffix}", [[picture(grey, "x")]], title="t")
    sheet = read_image(tmp_path / f"s{suffix}")
    assert sheet.max() <= 1.0 and sheet.max() == 1.0  # white paper is 1 in either file, not 255
    grey_rows = (np.abs(sheet - 128 / 255) < 1e-6).all(axis=2).sum(axis=1)
    assert (grey_rows >= MIN_PANEL_WIDTH).sum() == 40  # the panel: 40 rows of 0.5 as 128 / 255


def test_10_fills_and_finite_masks_equal_numpy_s_broadcast_and_reductions():
    from castline.metrics import largest_channel
    from castline.report.panels import _fill, _finite_pixels

    canvas = np.zeros((7, 11, 3), np.uint8)
    _fill(canvas[1:5, 2:9], (0.2, 0.6, 1.0))
    expected = np.zeros((7, 11, 3), np.uint8)
    expected[1:5, 2:9] = (51, 153, 255)  # round(255 c)
    np.testing.assert_array_equal(canvas, expected)
    image = np.random.default_rng(3).normal(size=(5, 6, 3)).astype(np.float32)
    image[1, 2, 0], image[3, 4, 2], image[0, 0, 1] = np.nan, np.inf, -np.inf
    np.testing.assert_array_equal(_finite_pixels(image), np.isfinite(image).all(axis=2))
    np.testing.assert_array_equal(largest_channel(image), image.max(axis=2))  # NaN where a channel is NaN
    assert np.isnan(largest_channel(image)[1, 2])
