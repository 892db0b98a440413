"""Texture lookups shared by both pipelines: addressing, wrap modes, nearest and bilinear, mip maps, summed areas.

Texture space: (u, v) = (0, 0) is the first texel of the file's first row
(top left).  Texel coordinates (s, t), with texel (i, j) centred at s = i,
t = j:

* ``address = "gz"`` (the course note): s = u (w - 1), t = v (h - 1);
* ``address = "gl"`` (OpenGL, OpenImageIO, Mitsuba): s = u w - 1/2, t = v h - 1/2.

Every texel index goes through the wrap mode (``repeat``, ``clamp``,
``mirror``).  Nearest picks texel floor(s + 1/2); bilinear is the note's
four-texel blend.  A mip level halves each side (``n // 2``, at least 1);
each of its texels is the mean of the 2 x 2 block below it, and where a side
is odd the last block takes the leftover row or column too (2 x 3, 3 x 2 or
3 x 3 texels), so no texel is lost.  The summed-area table holds float64
prefix sums (one zero row and column first), so a box mean costs four reads.

Files are read with OpenImageIO: integer formats (8- and 16-bit PNG, PPM,
JPEG) are sRGB-decoded to linear unless ``srgb = False`` (the raw values, as
GzRender reads them); float formats (EXR, HDR) are linear already.  The
decoding is OpenImageIO's ``colorconvert("sRGB", "linear")``, within 3e-5 of
the exact sRGB curve.
"""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.errors import CastlineError

WRAPS = ("repeat", "clamp", "mirror")
ADDRESSES = ("gz", "gl")
REPEAT, CLAMP, MIRROR = 0, 1, 2


@inline_kernel
def wrap_index(i, n, mode):
    """Texel index i wrapped into 0 .. n - 1: repeat (mod n), clamp, or mirror (period 2n, edges doubled)."""
    if mode == CLAMP:
        return min(max(i, 0), n - 1)
    if mode == MIRROR:
        k = i % (2 * n)
        return k if k < n else 2 * n - 1 - k
    return i % n


@inline_kernel
def texel_coordinates(u, v, width, height, gl):
    """(s, t) of (u, v) under the ``gz`` or (``gl`` True) the ``gl`` addressing rule."""
    if gl:
        return u * width - 0.5, v * height - 0.5
    return u * (width - 1), v * (height - 1)


@inline_kernel
def nearest(texels, u, v, wrap, gl, out):
    """The texel floor(s + 1/2), floor(t + 1/2) into ``out`` (c,)."""
    height, width = texels.shape[0], texels.shape[1]
    s, t = texel_coordinates(u, v, width, height, gl)
    i = wrap_index(np.int64(np.floor(s + 0.5)), width, wrap)
    j = wrap_index(np.int64(np.floor(t + 0.5)), height, wrap)
    for c in range(texels.shape[2]):
        out[c] = texels[j, i, c]


@inline_kernel
def bilinear(texels, u, v, wrap, gl, out):
    """The note's blend of the four texels around (s, t) into ``out`` (c,).

    With x = floor(s), y = floor(t), a = s - x, b = t - y:
    (1-a)(1-b) C(x, y) + a (1-b) C(x+1, y) + (1-a) b C(x, y+1) + a b C(x+1, y+1), each index wrapped.
    """
    height, width = texels.shape[0], texels.shape[1]
    s, t = texel_coordinates(u, v, width, height, gl)
    x, y = np.floor(s), np.floor(t)
    a, b = s - x, t - y
    x0, y0 = wrap_index(np.int64(x), width, wrap), wrap_index(np.int64(y), height, wrap)
    x1, y1 = wrap_index(np.int64(x) + 1, width, wrap), wrap_index(np.int64(y) + 1, height, wrap)
    for c in range(texels.shape[2]):
        out[c] = ((1.0 - a) * (1.0 - b) * texels[y0, x0, c] + a * (1.0 - b) * texels[y0, x1, c]
                  + (1.0 - a) * b * texels[y1, x0, c] + a * b * texels[y1, x1, c])


@kernel
def _lookup_rows(texels, uv, wrap, gl, use_bilinear, out):
    for q in range(uv.shape[0]):
        if use_bilinear:
            bilinear(texels, uv[q, 0], uv[q, 1], wrap, gl, out[q])
        else:
            nearest(texels, uv[q, 0], uv[q, 1], wrap, gl, out[q])


def lookup(texels, uv, *, filter="bilinear", wrap="repeat", address="gz"):
    """Look up (n, 2) texture coordinates in (h, w, c) texels: (n, c) float64.

    Parameters
    ----------
    texels : (h, w, c) float64
    uv : (n, 2) float64
    filter : {"nearest", "bilinear"}
    wrap : {"repeat", "clamp", "mirror"}
    address : {"gz", "gl"}
    """
    texels = np.ascontiguousarray(texels, np.float64)
    uv = np.ascontiguousarray(uv, np.float64).reshape(-1, 2)
    out = np.empty((len(uv), texels.shape[2]))
    _lookup_rows(texels, uv, WRAPS.index(wrap), address == "gl", filter == "bilinear", out)
    return out


def _halve(n):
    """Block boundaries of one axis of the next level: (m + 1,) starts, the last block taking an odd leftover."""
    m = max(1, n // 2)
    starts = np.minimum(np.arange(m + 1) * 2, n)
    starts[-1] = n
    return starts


def mip_pyramid(texels):
    """Levels 0 (the texels) .. k (1 x 1) of 2 x 2 means, odd leftovers folded into the last block.

    Parameters
    ----------
    texels : (h, w, c) float64

    Returns
    -------
    list of (h_k, w_k, c) float64
    """
    levels = [np.asarray(texels, np.float64)]
    while levels[-1].shape[0] > 1 or levels[-1].shape[1] > 1:
        level = levels[-1]
        rows, cols = _halve(level.shape[0]), _halve(level.shape[1])
        sums = np.add.reduceat(np.add.reduceat(level, rows[:-1], axis=0), cols[:-1], axis=1)
        counts = np.diff(rows)[:, None] * np.diff(cols)[None, :]
        levels.append(sums / counts[..., None])
    return levels


def pyramid_bytes(texels):
    """Memory of the levels above level 0, in bytes (about a third of the texture's)."""
    return sum(level.nbytes for level in mip_pyramid(texels)[1:])


def summed_area_table(texels):
    """(h + 1, w + 1, c) float64 prefix sums: S[j, i] = sum of texels[:j, :i]."""
    texels = np.asarray(texels, np.float64)
    table = np.zeros((texels.shape[0] + 1, texels.shape[1] + 1, texels.shape[2]))
    table[1:, 1:] = texels.cumsum(axis=0).cumsum(axis=1)
    return table


def box_mean(table, i0, j0, i1, j1):
    """Mean of texels[j0:j1, i0:i1] (0 <= i0 < i1 <= w, 0 <= j0 < j1 <= h) from the summed-area table: four reads."""
    total = table[j1, i1] - table[j0, i1] - table[j1, i0] + table[j0, i0]
    return total / ((i1 - i0) * (j1 - j0))


def load_texture(path, *, srgb=True):
    """The texels of an image file as linear (h, w, c) float64, row 0 the file's first row.

    Raises
    ------
    CastlineError
        When OpenImageIO cannot read the file; the message names it.
    """
    import OpenImageIO as oiio

    buf = oiio.ImageBuf(str(path))
    if buf.has_error or buf.spec().width == 0:
        raise CastlineError(f"{path}: cannot read texture: {buf.geterror() or 'no image'}")
    floating = buf.spec().format.basetype in (oiio.FLOAT, oiio.HALF, oiio.DOUBLE)
    pixels = oiio.ImageBufAlgo.copy(buf, oiio.FLOAT)  # float first: converting 8-bit in place would requantise
    if srgb and not floating:
        pixels = oiio.ImageBufAlgo.colorconvert(pixels, "sRGB", "linear")
    return np.asarray(pixels.get_pixels(oiio.FLOAT), np.float64)
