"""The film: weighted samples -> pixels, frame-buffer formats, image files (OpenImageIO).

Colours are linear floats.  8-bit files (PNG, PPM) store ``round(255 *
clamp(c, 0, 1))`` with no transfer curve, as GzRender writes its frame
buffer; EXR stores the linear floats.
"""

from pathlib import Path

import numpy as np

from castline import _core
from castline.errors import CastlineError
from castline.records import record
from castline.threads import thread_count


def resolve(sample_colors, pattern, shape, reconstruction=None):
    """Blend weighted samples into pixels: the film equation of :mod:`castline.filters`.

    Parameters
    ----------
    sample_colors : (n, 3) float
        ``n = k * height * width`` sample colours ordered (k, row, col).
    pattern : SamplePattern
    shape : (k, height, width)
    reconstruction : ReconstructionFilter, optional
        Default: ``box`` (each pixel's own samples with the pattern's weights).

    Returns
    -------
    (height, width, 3) float32

    Notes
    -----
    The box filter sums each pixel's samples in float64 in the pattern's
    order; the tent and Gaussian filters are summed in float64 by the compiled
    core (src/core/film/resolve.cpp) on :func:`castline.threads.thread_count`
    threads, in fixed tiles of rows: the image depends on neither the thread
    count nor on which rows are resolved together (:func:`resolve_rows`).
    """
    k, height, width = shape
    return resolve_rows(sample_colors.reshape(k, height, width, 3), pattern, reconstruction, height, 0, 0, height)


def resolve_rows(samples, pattern, reconstruction, height, row0, first, rows):
    """Output rows ``first .. first + rows - 1`` of a frame of ``height`` rows (a band of it, :mod:`castline.bands`).

    Parameters
    ----------
    samples : (k, held, width, 3) float
        The colours of the frame's rows ``row0 .. row0 + held - 1``: every row within the filter's
        reach of the output rows (``reconstruction.reach`` rows above and below, inside the frame).
    pattern : SamplePattern
    reconstruction : ReconstructionFilter or None
    height, row0, first, rows : int

    Returns
    -------
    (rows, width, 3) float32
        What :func:`resolve` of the whole frame has in those rows, bit for bit.
    """
    k, held, width = samples.shape[:3]
    if reconstruction is None or reconstruction.name == "box":
        box = BoxSum(pattern.weights)
        for s in range(k):
            box.add(samples[s, first - row0:first - row0 + rows])
        return box.pixels()
    image = np.empty((rows, width, 3))
    offsets, jitter_first, jitter_count, seed = pattern.kernel_arguments("integer")
    _core.resolve_filtered(np.ascontiguousarray(samples, np.float64), np.ascontiguousarray(offsets, np.float64),
                           np.ascontiguousarray(jitter_first, np.int64), np.ascontiguousarray(jitter_count, np.int64),
                           int(seed), np.ascontiguousarray(pattern.weights, np.float64),
                           reconstruction.code, reconstruction.radius, reconstruction.reach, image, thread_count(),
                           frame_height=height, row0=row0, first_row=first)
    return image.astype(np.float32)


class BoxSum:
    """The box filter's pixels of a block of pixels, from their samples given one at a time in the pattern's order.

    Each pixel is the float64 sum of its samples' colours times the pattern's weights, added in sample
    order (elementwise: a BLAS product's order would depend on the block's size), so any block of the
    frame's rows gets the whole frame's pixels bit for bit; one sample is its colour as it is.
    """

    def __init__(self, weights):
        self.weights = weights
        self.total = None
        self.added = 0

    def add(self, colors):
        """Add sample ``self.added``'s colours (rows, width, 3) float32 of the block."""
        if len(self.weights) == 1:
            self.total = colors
        else:
            term = colors.astype(np.float64) * self.weights[self.added]
            self.total = term if self.total is None else np.add(self.total, term, out=self.total)
        self.added += 1

    def pixels(self):
        """(rows, width, 3) float32, once every sample is added."""
        return self.total.astype(np.float32, copy=False)


@record
class FrameBufferFormat:
    """A frame-buffer layout: per-pixel colour storage plus a 32-bit z-buffer."""

    name: str
    description: str
    color_bytes: int
    depth_bytes: int = 4

    def bytes_per_pixel(self):
        return self.color_bytes + self.depth_bytes

    def buffer_bytes(self, width, height):
        return self.bytes_per_pixel() * width * height


FRAME_BUFFER_FORMATS = (
    FrameBufferFormat("rgba8", "8-bit RGBA + 32-bit Z", 4),
    FrameBufferFormat("gz12", "GzRender 12-bit RGBA in 16-bit words + 32-bit Z", 8),
    FrameBufferFormat("rgb32f", "float32 RGB + 32-bit Z", 12),
)


PNG_COMPRESSION = 1
PNG_FILTER_NONE = 8  # libpng's PNG_FILTER_NONE: rows stored as they are, no per-row filter search
"""PNG files are written with zlib level 1 and no row filters: a 2200 x 500 sheet in 7 ms instead of 28 ms
(level 6, libpng's adaptive filters), for files about a third larger; the pixels are the same."""

WRITERS = {".png": "uint8", ".ppm": "uint8", ".exr": "float", ".hdr": "float", ".tif": "float"}


def write_image(path, image, *, quantization="none", metadata=None, scale=None):
    """Write an (h, w, 3) float image through OpenImageIO.

    PNG and PPM get 8 bits per channel (clamped, no gamma): rounded, or with
    ``quantization = "gz"`` GzRender's 12-bit value with its low 4 bits
    dropped (:mod:`castline.gzpixel`); a uint8 image is written as it is.
    EXR, HDR and TIFF get linear floats (a uint8 image's values divided by
    255).  No time stamp is written, so files are reproducible.
    ``metadata`` (dict of str -> str) is written as header attributes.
    ``scale`` multiplies a float image first (8-bit files: block by block of rows, with no scaled copy).
    """
    import OpenImageIO as oiio

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in WRITERS:
        raise CastlineError(f"{path}: unsupported image format {suffix!r} (use {', '.join(WRITERS)})")
    eight_bit = getattr(image, "dtype", None) == np.uint8  # display values already (a sheet)
    if suffix == ".ppm" and quantization == "gz" and not eight_bit:  # the homework's own flush-to-file P6
        from castline.gzpixel import flush_ppm_bytes

        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(flush_ppm_bytes(np.ascontiguousarray(image, dtype=np.float32)))
        return
    if WRITERS[suffix] == "uint8" and eight_bit:
        pixels, fmt = np.ascontiguousarray(image), oiio.UINT8
    elif WRITERS[suffix] == "uint8":
        from castline.gzpixel import to_8bit

        pixels, fmt = to_8bit(np.asarray(image, dtype=np.float32), quantization, scale=scale), oiio.UINT8
    elif eight_bit:
        pixels, fmt = np.ascontiguousarray(image, dtype=np.float32) / np.float32(255.0), oiio.FLOAT
    else:
        pixels, fmt = np.ascontiguousarray(image if scale is None else image * scale, dtype=np.float32), oiio.FLOAT
    path.parent.mkdir(parents=True, exist_ok=True)
    out = oiio.ImageOutput.create(str(path))
    if out is None:
        raise CastlineError(f"{path}: OpenImageIO cannot write this file: {oiio.geterror()}")
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], fmt)
    spec.attribute("DateTime", "")  # no time stamp (EXR's capDate): the same image gives the same bytes
    if suffix == ".png":
        spec.attribute("png:compressionLevel", PNG_COMPRESSION)
        spec.attribute("png:filter", PNG_FILTER_NONE)
    for name, value in (metadata or {}).items():
        spec.attribute(name, value)
    if not out.open(str(path), spec) or not out.write_image(pixels):
        message = out.geterror()
        out.close()
        raise CastlineError(f"{path}: cannot write image: {message}")
    out.close()


def open_image(path):
    """An OpenImageIO ``ImageBuf`` of the file, its colours as stored: a straight alpha is not multiplied in.

    OpenImageIO premultiplies a PNG's (straight) alpha on reading unless told
    not to; castline drops alpha instead, so a half-transparent red texel
    stays red.
    """
    import OpenImageIO as oiio

    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    return oiio.ImageBuf(str(path), 0, 0, config)


def read_image(path):
    """Read an image as (h, w, c) float32 (8-bit files scaled to [0, 1]; alpha as stored, not multiplied in)."""
    import OpenImageIO as oiio

    buf = open_image(path)
    if buf.has_error:
        raise CastlineError(f"{path}: cannot read image: {buf.geterror()}")
    return np.asarray(buf.get_pixels(oiio.FLOAT), dtype=np.float32)


def colour_channels(pixels):
    """(h, w, 3) of an (h, w, c) image: grey (c = 1) and grey + alpha (c = 2) broadcast, alpha dropped."""
    return np.repeat(pixels[..., :1], 3, axis=2) if pixels.shape[2] < 3 else pixels[..., :3]
