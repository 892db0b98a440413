"""Sheets of titled image panels, composed in numpy and lettered with OpenImageIO's glyphs.

The comparison, reference and validation sheets are grids of images with a
title each and colour bars beside the heat maps.  OpenImageIO's font gives the
text (:mod:`castline.report.lettering`) and OpenImageIO holds the colour maps,
so writing a sheet imports no plotting library (matplotlib took 1.1 s to import
and 0.6 s to save, most of a warm ``castline render``).  Panels keep the image's own pixels (nearest, no
resampling), enlarged by a whole factor below :data:`MIN_PANEL_WIDTH`; images
wider than :data:`MAX_PANEL_WIDTH` are reduced by a whole
factor: block means for pictures, and for heat maps the value of each block
farthest from the map's neutral value, so a single differing pixel stays visible.
"""

import functools

import numpy as np

from castline.colour import srgb_encode
from castline.report import lettering
from castline.records import record

MIN_PANEL_WIDTH, MAX_PANEL_WIDTH = 320, 640  # narrower images are enlarged by whole factors (nearest)
MARGIN = 12  # pixels around and between panels
FONT_SIZE = 16
LINE_HEIGHT = 20  # pixels per line of a title
BAR_WIDTH = 14  # the colour strip of a colour bar
BAR_LABEL_WIDTH = 72  # room right of the strip for its numbers
SWATCH = 12  # the colour square of a legend line
TEXT = (0.0, 0.0, 0.0)
PAPER = (1.0, 1.0, 1.0)
FRAME = (0.6, 0.6, 0.6)  # a one-pixel line around every image, so white panels show their edges
DIVERGING_KNOTS = [0.13, 0.25, 0.65, 1.0, 1.0, 1.0, 0.75, 0.1, 0.13]
"""Display colours (blue, white, red) of the signed maps: blue where the difference is negative."""
NONFINITE = (0.0, 0.85, 0.0)
"""The colour of a heat map's NaN and infinite values (green: on none of the maps)."""


@record(frozen=False)
class Panel:
    """One image of a sheet, made by :func:`picture` or :func:`heat`.

    Attributes
    ----------
    image : (h, w, 3) float array
        Display values in [0, 1], at most MAX_PANEL_WIDTH wide.
    title : str
        Lines separated by newlines, drawn centred above the image.
    bar : tuple or None
        ``(colours, low, high)`` of a colour bar drawn right of the image.
    legend : list of ((r, g, b), str) or None
        Swatches and their labels, one line each, drawn under the image.
    """

    image: np.ndarray
    title: str
    bar: tuple = None
    legend: list = None


def picture(image, title):
    """A panel showing ``image`` (h, w, 3) display values, reduced by block means if too wide.

    A pixel (or block) with a NaN or infinite channel is drawn :data:`NONFINITE`.
    """
    factor = _reduction(image)
    if factor > 1:
        image = _blocks(image, factor).mean(axis=(1, 3))
    shown = np.clip(image, 0.0, 1.0)  # a pixel with a NaN channel is painted over next
    shown[~_finite_pixels(image)] = NONFINITE
    return Panel(_enlarged(shown), title)


def heat(values, low, high, colours, title, *, bar=True):
    """A panel colouring ``values`` (h, w) from ``low`` to ``high`` (see :func:`heat_map`).

    A reduced block shows its value farthest from the map's neutral value
    (``low`` for sequential maps, the middle for ``"diverging"``); a NaN or
    infinite value is drawn :data:`NONFINITE`, and a block holding one shows it.
    """
    values = np.asarray(values, dtype=np.float32)
    factor = _reduction(values)
    if factor > 1:
        neutral = 0.5 * (low + high) if colours == "diverging" else low
        step = max(1, REDUCED_ROWS // factor)  # block rows at a time: the temporaries stay small
        values = np.concatenate([_farthest(values[lo:lo + step * factor], factor, neutral)
                                 for lo in range(0, max(1, values.shape[0] // factor) * factor, step * factor)])
    finite = np.isfinite(values)
    coloured = heat_map(np.where(finite, values, low), low, high, colours)
    coloured[~finite] = NONFINITE
    return Panel(_enlarged(coloured), title, (colours, low, high) if bar else None)


def categories(labels, colours, title, legend):
    """A panel colouring each pixel by its category: ``colours[labels]``, white where ``labels`` is -1.

    Parameters
    ----------
    labels : (h, w) int array
        Index into ``colours``, -1 for none; a reduced block shows its largest label.
    colours : (n, 3) array of display colours
    title : str
    legend : list of ((r, g, b), str)
    """
    labels = np.asarray(labels)
    factor = _reduction(labels)
    if factor > 1:
        labels = _blocks(labels[..., None], factor)[..., 0].max(axis=(1, 3))
    palette = np.vstack([np.asarray(colours, np.float32).reshape(-1, 3), np.float32(PAPER)])
    return Panel(_enlarged(palette[np.where(labels >= 0, labels, len(palette) - 1)]), title, legend=legend)


def heat_map(values, low, high, colours):
    """Colour ``values`` (h, w) from ``low`` to ``high`` with the map ``colours``.

    Parameters
    ----------
    values : (h, w) float array
    low, high : float
        The values at the map's ends; values outside are clamped.
    colours : str
        ``"magma"`` (sequential, OpenImageIO's map converted to display values),
        ``"gray_r"`` (white to black) or ``"diverging"`` (blue, white at the middle, red).

    Returns
    -------
    (h, w, 3) float32 array of display values.
    """
    span = high - low if high > low else 1.0
    unit = np.clip((np.asarray(values, dtype=np.float32) - low) / span, 0.0, 1.0)
    if colours == "gray_r":
        return np.repeat(1.0 - unit[..., None], 3, axis=2)
    if colours == "magma":
        table = _magma_table()
    elif colours == "diverging":
        table = np.asarray(DIVERGING_KNOTS, np.float32).reshape(3, 3)
    else:
        raise ValueError(f"unknown colour map {colours!r} (use 'magma', 'gray_r' or 'diverging')")
    # the table's entries sit at evenly spaced values of ``unit``; colours between are interpolated linearly
    position = unit * np.float32(len(table) - 1)
    below = np.minimum(position.astype(np.int32), len(table) - 2)
    t = position - below
    above, t_below = below + 1, 1.0 - t  # once for the three channels: 13 ms of a 512 x 384 map became 5
    coloured = np.empty(unit.shape + (3,), np.float32)
    for channel in range(3):  # a channel at a time: gathers from a contiguous column are 3x faster than rows
        column = np.ascontiguousarray(table[:, channel])
        coloured[..., channel] = column.take(below) * t_below + column.take(above) * t
    return coloured


MAGMA_ENTRIES = 4097
"""Entries of the magma table: OpenImageIO's map sampled this finely, then encoded for display."""


@functools.cache
def _magma_table():
    """(MAGMA_ENTRIES, 3) float32: OpenImageIO's linear "magma" map at evenly spaced values, sRGB-encoded.

    Sampled once and kept in the user cache beside the glyphs (``openimageio/``,
    keyed by OpenImageIO's version): OpenImageIO's first colour map in a
    process cost a warm render more than the sheet's arithmetic.  The sRGB
    curve is applied to the samples, so between two of them (1/4096 apart) the
    map is linear in display values.
    """
    import OpenImageIO as oiio

    def sampled():
        ramp = oiio.ImageBuf(np.linspace(0.0, 1.0, MAGMA_ENTRIES, dtype=np.float32).reshape(1, -1, 1))
        linear = oiio.ImageBufAlgo.color_map(ramp, 0, "magma").get_pixels(oiio.FLOAT)[0, :, :3]
        return {"table": srgb_encode(linear).astype(np.float32)}

    return lettering.from_openimageio("magma", MAGMA_ENTRIES, sampled)["table"]


def write_sheet(path, rows, *, title):
    """Compose ``rows`` of panels under ``title`` and write them as an 8-bit image.

    Parameters
    ----------
    path : str or Path
    rows : list of list of Panel
    title : str
        Lines separated by newlines, drawn at the top.
    """
    from castline.film import write_image

    title_lines = _lines(title)
    row_heights = [max(_lines(p.title) * LINE_HEIGHT + p.image.shape[0] + _legend_height(p) for p in row)
                   for row in rows]
    cells = [[_cell_width(p) for p in row] for row in rows]
    width = max(sum(row) + MARGIN * (len(row) - 1) for row in cells) + 2 * MARGIN
    height = MARGIN + title_lines * LINE_HEIGHT + sum(h + MARGIN for h in row_heights) + MARGIN
    canvas = np.empty((height, width, 3), dtype=np.uint8)  # 8-bit from the start: the file's own values
    _fill(canvas, PAPER)
    labels = [(width // 2, MARGIN, title)]  # (x of the centre, top y, text)
    lefts = []  # (x of the left end, top y, text): legend labels
    y = MARGIN + title_lines * LINE_HEIGHT + MARGIN
    for row, row_cells, row_height in zip(rows, cells, row_heights):
        x = MARGIN
        for panel, cell in zip(row, row_cells):
            h, w = panel.image.shape[:2]
            left, top = x + (cell - _content_width(panel)) // 2, y + _lines(panel.title) * LINE_HEIGHT
            labels.append((x + cell // 2, y, panel.title))
            _fill(canvas[top - 1:top + h + 1, left - 1:left + w + 1], FRAME)
            canvas[top:top + h, left:left + w] = _eight_bit(panel.image)
            if panel.bar is not None:
                labels += _draw_bar(canvas, left + w + MARGIN // 2, top, h, panel.bar)
            if panel.legend:
                lefts += _draw_legend(canvas, left, top + h + MARGIN // 2, panel.legend)
            x += cell + MARGIN
        y += row_height + MARGIN
    for x, top, text in labels:
        _letter(canvas, int(x), int(top), text)
    for x, top, text in lefts:
        _letter(canvas, int(x), int(top), text, align="left")
    write_image(path, canvas)


def _letter(canvas, x, top, text, align="center"):
    """Draw ``text`` in TEXT onto ``canvas`` (h, w, 3) uint8, centred on ``x`` (or starting there, ``align="left"``),
    its first baseline FONT_SIZE below ``top``, as OpenImageIO's ``render_text`` centres and sets it
    (:mod:`castline.report.lettering`): the glyphs' coverage fills a buffer the size of the text, and the
    canvas is blended with it there."""
    xbegin, xend, _, yend = lettering.measure(text, FONT_SIZE)
    half = (xend - xbegin) // 2 + 2
    left = x - half if align == "center" else x - 2  # the text's box: 2 px spare on either side
    height = FONT_SIZE + yend + 2
    pen = x - left - ((xend - xbegin) // 2 + xbegin if align == "center" else 0)
    alpha = np.zeros((height, 2 * half), np.float32)
    lettering.draw(alpha, pen, FONT_SIZE, text, FONT_SIZE)
    # the part of the text's box inside the canvas
    y0, x0 = max(top, 0), max(left, 0)
    y1, x1 = min(top + height, canvas.shape[0]), min(left + 2 * half, canvas.shape[1])
    if y1 <= y0 or x1 <= x0:
        return
    a = alpha[y0 - top:y1 - top, x0 - left:x1 - left, None]
    region = canvas[y0:y1, x0:x1]
    region[:] = _eight_bit(region / np.float32(255.0) * (1.0 - a) + np.asarray(TEXT, np.float32) * a)


def _text_width(text):
    """Pixels ``text`` spans, as ``text_size`` measures it."""
    xbegin, xend, _, _ = lettering.measure(text, FONT_SIZE)
    return xend - xbegin


def _fill(region, colour):
    """Paint ``region`` (h, w, 3) uint8 in the display colour ``colour``.

    One row is made and copied into every row: numpy broadcasts a 3-vector
    over the pixels 70 times slower (its inner loop is 3 long).
    """
    region[:] = np.tile(_eight_bit(colour), (region.shape[1], 1))


def _finite_pixels(image):
    """(h, w) bool: the pixels of ``image`` (h, w, c) whose every channel is finite (``.all(axis=2)``, a plane at
    a time)."""
    return np.logical_and.reduce([np.isfinite(image[..., c]) for c in range(image.shape[2])])


def _eight_bit(values):
    """Display values in [0, 1] (clamped) as the 8-bit values ``castline.film.write_image`` writes."""
    return np.round(np.clip(np.asarray(values, np.float32), 0.0, 1.0) * np.float32(255.0)).astype(np.uint8)


def _lines(text):
    """Lines of a title."""
    return text.count("\n") + 1


def _content_width(panel):
    """Width of a panel's image with its colour bar."""
    return panel.image.shape[1] + (MARGIN // 2 + BAR_WIDTH + BAR_LABEL_WIDTH if panel.bar is not None else 0)


def _legend_height(panel):
    """Height of the legend under a panel's image (0 without one)."""
    return MARGIN // 2 + len(panel.legend) * LINE_HEIGHT if panel.legend else 0


def _cell_width(panel):
    """Width of a panel's column: its content, or its title or legend where that is wider."""
    legend = max((SWATCH + MARGIN // 2 + _text_width(text)
                  for _, text in panel.legend or ()), default=0)
    return max(_content_width(panel), _text_width(panel.title), legend)


def _draw_legend(canvas, x, top, legend):
    """Paint a swatch per legend line at ``x`` and return the labels to letter right of them."""
    labels = []
    for k, (colour, text) in enumerate(legend):
        y = top + k * LINE_HEIGHT + (LINE_HEIGHT - SWATCH) // 2
        _fill(canvas[y - 1:y + SWATCH + 1, x - 1:x + SWATCH + 1], FRAME)
        _fill(canvas[y:y + SWATCH, x:x + SWATCH], colour)
        labels.append((x + SWATCH + MARGIN // 2, top + k * LINE_HEIGHT, text))
    return labels


REDUCED_ROWS = 256  # heat reduces a wide image this many of its rows at a time


def _farthest(values, factor, neutral):
    """(h // factor, w // factor) of ``values`` (h, w) float32: each block's value farthest from ``neutral``, NaN
    where the block holds a non-finite value."""
    blocks = _blocks(values[..., None], factor)[..., 0] - neutral
    flat = blocks.transpose(0, 2, 1, 3).reshape(blocks.shape[0], blocks.shape[2], -1)
    farthest = np.abs(flat).argmax(axis=2)
    reduced = np.take_along_axis(flat, farthest[..., None], axis=2)[..., 0] + neutral
    reduced[~np.isfinite(flat).all(axis=2)] = np.nan
    return reduced


def _reduction(image):
    """The whole factor that brings ``image`` to at most MAX_PANEL_WIDTH wide."""
    return -(-image.shape[1] // MAX_PANEL_WIDTH)


def _enlarged(image):
    """``image`` repeated by the whole factor that brings it to at least MIN_PANEL_WIDTH wide."""
    factor = max(1, MIN_PANEL_WIDTH // image.shape[1])
    return np.repeat(np.repeat(image, factor, axis=0), factor, axis=1) if factor > 1 else image


def _blocks(image, factor):
    """``image`` (h, w, c) as (h // factor, factor, w // factor, factor, c) blocks, the last partial ones cut."""
    h, w = image.shape[0] - image.shape[0] % factor, image.shape[1] - image.shape[1] % factor
    return image[:h, :w].reshape(h // factor, factor, w // factor, factor, -1)


def _draw_bar(canvas, x, top, height, bar):
    """Paint a vertical colour strip into ``canvas`` (uint8) at ``x`` (high at the top) and return its three number labels."""
    colours, low, high = bar
    ramp = np.linspace(1.0, 0.0, height, dtype=np.float32)[:, None] * np.ones((1, BAR_WIDTH), np.float32)
    canvas[top:top + height, x:x + BAR_WIDTH] = _eight_bit(heat_map(ramp, 0.0, 1.0, colours))
    label_x = x + BAR_WIDTH + BAR_LABEL_WIDTH // 2
    middle = 0.5 * (low + high)
    return [(label_x, top, f"{high:.3g}"), (label_x, top + height // 2 - FONT_SIZE // 2, f"{middle:.3g}"),
            (label_x, top + height - FONT_SIZE - 2, f"{low:.3g}")]
