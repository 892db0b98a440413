"""Sheet text set from glyphs OpenImageIO renders once, by OpenImageIO's own rules.

OpenImageIO's ``render_text`` opens the font file and rasterizes every glyph of
its text at each call, and once more to measure it (``text_size`` does the
same): the nine labels of a comparison sheet took 17 ms of a warm ``castline
render``, more than both renders' shading.  Here each character is taken from
OpenImageIO once -- its bitmap cut from a ``render_text`` of it alone, its
metrics from ``text_size`` -- and the printable ASCII characters are kept in the
user cache (``openimageio/`` under :func:`castline.user_cache.cache_dir`, keyed
by OpenImageIO's version, the variables that point it at other fonts and the
font size); any other character is taken when it first appears, for the
process.  Text is then set as ``render_text`` sets it
(OpenImageIO's ``imagebufalgo_draw.cpp``): the pen starts at the origin on the
baseline and moves right by each glyph's advance, a newline takes it back to
the start and one font size down, and each glyph's bitmap box is written over
whatever lies beneath it, zeros included.  The result is the coverage
OpenImageIO writes, value for value (``tests/test_lettering.py``).
"""

import functools

import numpy as np

from castline.records import record

PRINTABLE = "".join(chr(code) for code in range(32, 127))
"""The characters kept in the user cache."""
FORMAT = 1  # bump when what a cache entry stores changes meaning
FONT_VARIABLES = ("OPENIMAGEIO_FONTS", "OpenImageIO_ROOT")
"""Where OpenImageIO looks for its default font before its own folder and the system's."""
_TRAILER = "M" * 8  # measured after a character, its end lies beyond the character's own box: the advance


@record
class Glyph:
    """One character's bitmap and metrics, as FreeType gives them to OpenImageIO.

    Attributes
    ----------
    left, top : int
        The bitmap's left column right of the pen, its top row above the baseline.
    advance : int
        Pixels the pen moves right after the glyph.
    bitmap : (rows, width) float32 array
        Coverage in [0, 1] (FreeType's 8-bit values / 255).
    """

    left: int
    top: int
    advance: int
    bitmap: np.ndarray


def measure(text, size):
    """The box ``text`` covers with the pen at the origin, as ``text_size`` returns it.

    Parameters
    ----------
    text : str
    size : int
        Font size in pixels.

    Returns
    -------
    tuple of int
        ``(xbegin, xend, ybegin, yend)``, each end one past the last pixel and
        one more (``text_size``'s convention); y grows down from the baseline.
        ``(0, 0, 0, 0)`` for text without glyphs.
    """
    x = y = 0
    boxes = []
    for character in text:
        if character == "\n":
            x, y = 0, y + size
            continue
        glyph = glyph_of(character, size)
        if glyph is None:
            continue
        rows, width = glyph.bitmap.shape
        boxes.append((x + glyph.left, x + glyph.left + width + 1, y - glyph.top, y - glyph.top + rows + 1))
        x += glyph.advance
    if not boxes:
        return 0, 0, 0, 0
    xbegin, xend, ybegin, yend = zip(*boxes)
    return min(xbegin), max(xend), min(ybegin), max(yend)


def draw(coverage, x, y, text, size):
    """Write the coverage of ``text`` into ``coverage`` with the pen starting at column ``x`` on baseline ``y``.

    Parameters
    ----------
    coverage : (h, w) float32 array
        Changed in place; pixels outside it are dropped.
    x, y : int
    text : str
    size : int
        Font size in pixels.
    """
    pen = x
    for character in text:
        if character == "\r":  # render_text skips it (text_size does not)
            continue
        if character == "\n":
            pen, y = x, y + size
            continue
        glyph = glyph_of(character, size)
        if glyph is None:
            continue
        _paste(coverage, pen + glyph.left, y - glyph.top, glyph.bitmap)
        pen += glyph.advance


def _paste(coverage, left, top, bitmap):
    """Write ``bitmap`` over ``coverage`` with its first pixel at (left, top), clipped to ``coverage``."""
    rows, width = bitmap.shape
    y0, x0 = max(top, 0), max(left, 0)
    y1, x1 = min(top + rows, coverage.shape[0]), min(left + width, coverage.shape[1])
    if y1 > y0 and x1 > x0:
        coverage[y0:y1, x0:x1] = bitmap[y0 - top:y1 - top, x0 - left:x1 - left]


def glyph_of(character, size):
    """The :class:`Glyph` of ``character`` at ``size``, or None where FreeType has none (``render_text`` skips it)."""
    glyphs = _cached_glyphs(size)
    if character not in glyphs:
        glyphs[character] = _rendered(character, size)
    return glyphs[character]


def from_openimageio(kind, key, build):
    """Named arrays taken from OpenImageIO, kept in the user cache (``openimageio/``) under ``kind``, the
    cache's entry format, OpenImageIO's version and ``key``; on a miss ``build()``'s, stored there."""
    from castline.cache_files import ARRAYS_SUFFIX, ENTRY_FORMAT, cached_arrays
    from castline.user_cache import cache_dir

    name = f"{kind}-{ENTRY_FORMAT}-{_oiio().VERSION_STRING}-{key}{ARRAYS_SUFFIX}"
    return cached_arrays(cache_dir() / "openimageio" / name, build)


@functools.cache
def _cached_glyphs(size):
    """The printable ASCII glyphs at ``size``, from the user cache or rendered and stored (a dict to add to)."""
    def rendered():
        return _packed({character: _rendered(character, size) for character in PRINTABLE})

    return _unpacked(from_openimageio("glyphs", f"{FORMAT}-{_font_search()}-{size}px", rendered))


def _font_search():
    """A short digest of the variables that tell OpenImageIO where to look for its default font first
    (``OPENIMAGEIO_FONTS``, ``OpenImageIO_ROOT``): another font is another cache entry."""
    import hashlib
    import os

    where = "\0".join(os.environ.get(name, "") for name in FONT_VARIABLES)
    return hashlib.sha256(where.encode()).hexdigest()[:12]


def _packed(glyphs):
    """Named arrays of ``glyphs``: ``codes`` (n,), ``metrics`` (n, 5) (present, left, top, advance, width),
    ``rows`` (n,), ``pixels`` (every bitmap flattened, in order)."""
    codes, metrics, rows, pixels = [], [], [], []
    for character, glyph in glyphs.items():
        codes.append(ord(character))
        if glyph is None:
            metrics.append((0, 0, 0, 0, 0))
            rows.append(0)
            continue
        metrics.append((1, glyph.left, glyph.top, glyph.advance, glyph.bitmap.shape[1]))
        rows.append(glyph.bitmap.shape[0])
        pixels.append(glyph.bitmap.ravel())
    return {"codes": np.array(codes, np.int32), "metrics": np.array(metrics, np.int32).reshape(-1, 5),
            "rows": np.array(rows, np.int32), "pixels": np.concatenate(pixels or [np.zeros(0, np.float32)])}


def _unpacked(arrays):
    """The glyphs of :func:`_packed`'s arrays."""
    glyphs, start = {}, 0
    for code, (present, left, top, advance, width), rows in zip(arrays["codes"], arrays["metrics"], arrays["rows"]):
        if not present:
            glyphs[chr(code)] = None
            continue
        end = start + int(rows) * int(width)
        bitmap = arrays["pixels"][start:end].reshape(int(rows), int(width))
        glyphs[chr(code)] = Glyph(int(left), int(top), int(advance), bitmap)
        start = end
    return glyphs


def _rendered(character, size):
    """``character``'s :class:`Glyph` taken from OpenImageIO: metrics from ``text_size``, bitmap from
    ``render_text``."""
    oiio = _oiio()
    box = oiio.ImageBufAlgo.text_size(character, size)
    if box.xbegin > box.xend:  # FreeType could not load it: text_size leaves its empty box
        return None
    left, top = box.xbegin, -box.ybegin
    width, rows = box.xend - box.xbegin - 1, box.yend - box.ybegin - 1
    advance = oiio.ImageBufAlgo.text_size(character + _TRAILER, size).xend - _trailer_end(size)
    # the glyph alone, its bitmap's first pixel at (1, 1): what render_text writes there is the bitmap
    canvas = oiio.ImageBuf(oiio.ImageSpec(width + 2, rows + 2, 1, oiio.FLOAT))
    oiio.ImageBufAlgo.render_text(canvas, 1 - left, 1 + top, character, size, "", (1.0,), "left", "baseline")
    pixels = canvas.get_pixels(oiio.FLOAT)[..., 0]
    return Glyph(left, top, advance, np.ascontiguousarray(pixels[1:rows + 1, 1:width + 1], np.float32))


@functools.cache
def _trailer_end(size):
    """Where the trailer alone ends (``text_size``'s xend): measured once per size, not once per character."""
    return _oiio().ImageBufAlgo.text_size(_TRAILER, size).xend


def _oiio():
    import OpenImageIO

    return OpenImageIO
