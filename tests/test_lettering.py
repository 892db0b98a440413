"""castline.report.lettering sets text exactly as OpenImageIO's render_text and text_size do."""

import numpy as np
import OpenImageIO as oiio
import pytest

from castline.report import lettering
from castline.report.panels import FONT_SIZE, TEXT, _eight_bit, _letter

TEXTS = [lettering.PRINTABLE,
         "ray cast\n12 ms visibility",  # two lines
         "fj|y_Q(){}[]\nWAV ffi,;",  # glyph boxes that overlap their neighbours, descenders
         "é–×µ²\u2264",  # outside the cached set: taken when they come
         "a\r\nb", "  x  ", "\n\nz"]


def oiio_coverage(text, width, height, x, y, size):
    buffer = oiio.ImageBuf(oiio.ImageSpec(width, height, 1, oiio.FLOAT))
    oiio.ImageBufAlgo.render_text(buffer, x, y, text, size, "", (1.0,), "left", "baseline")
    return buffer.get_pixels(oiio.FLOAT)[..., 0]


@pytest.fixture
def empty_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    lettering._cached_glyphs.cache_clear()
    yield tmp_path / "cache" / "castline" / "openimageio"
    lettering._cached_glyphs.cache_clear()


@pytest.mark.parametrize("size", [FONT_SIZE, 11])
def test_01_the_same_box_and_coverage_as_openimageio(empty_cache, size):
    for text in TEXTS:
        box = oiio.ImageBufAlgo.text_size(text, size)
        assert lettering.measure(text, size) == (box.xbegin, box.xend, box.ybegin, box.yend), text
        ours = np.zeros((70, 1300), np.float32)
        lettering.draw(ours, 7, 20, text, size)
        np.testing.assert_array_equal(ours, oiio_coverage(text, 1300, 70, 7, 20, size), err_msg=text)
    clipped = np.zeros((9, 40), np.float32)  # text running off every side of the buffer
    lettering.draw(clipped, -3, 5, "Wjg\nWjg", size)
    np.testing.assert_array_equal(clipped, oiio_coverage("Wjg\nWjg", 40, 9, -3, 5, size))


def test_02_glyphs_come_from_the_cache_the_second_time(empty_cache, monkeypatch):
    first = lettering.measure(lettering.PRINTABLE, FONT_SIZE)
    (entry,) = empty_cache.iterdir()
    lettering._cached_glyphs.cache_clear()
    monkeypatch.setattr(lettering, "_rendered", lambda character, size: pytest.fail(f"rendered {character!r}"))
    assert lettering.measure(lettering.PRINTABLE, FONT_SIZE) == first
    ours = np.zeros((30, 900), np.float32)
    lettering.draw(ours, 2, 18, lettering.PRINTABLE, FONT_SIZE)
    np.testing.assert_array_equal(ours, oiio_coverage(lettering.PRINTABLE, 900, 30, 2, 18, FONT_SIZE))
    assert entry.name.endswith(f"-{FONT_SIZE}px.arrays")
    monkeypatch.setenv("OPENIMAGEIO_FONTS", "/elsewhere")  # another font folder first: another entry
    lettering._cached_glyphs.cache_clear()
    monkeypatch.setattr(lettering, "_rendered", lambda character, size: None)
    lettering.measure("x", FONT_SIZE)
    assert len(list(empty_cache.iterdir())) == 2


@pytest.mark.parametrize("align", ["center", "left"])
def test_03_a_sheet_label_is_openimageios_own(empty_cache, align):
    """What the sheets drew when OpenImageIO set their text, blended the same way."""
    text = "|difference| (largest channel)\nmax abs 4.38e-05"
    canvas = np.full((60, 400, 3), 200, np.uint8)
    canvas[:, :40] = 30
    expected = canvas.copy()
    extent = oiio.ImageBufAlgo.text_size(text, FONT_SIZE)
    half = extent.width // 2 + 2
    x, top = 150, 4
    left = x - half if align == "center" else x - 2
    height = FONT_SIZE + extent.yend + 2
    coverage = oiio.ImageBuf(oiio.ImageSpec(2 * half, height, 1, oiio.FLOAT))
    oiio.ImageBufAlgo.render_text(coverage, x - left, FONT_SIZE, text, FONT_SIZE, "", (1.0,), align, "baseline")
    a = coverage.get_pixels(oiio.FLOAT)
    region = expected[top:top + height, left:left + 2 * half]
    region[:] = _eight_bit(region / np.float32(255.0) * (1.0 - a) + np.asarray(TEXT, np.float32) * a)
    _letter(canvas, x, top, text, align=align)
    np.testing.assert_array_equal(canvas, expected)
