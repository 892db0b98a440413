"""GzRender's frame buffer and colour quantization (the course note's HW1 ``GzPixel``).

* ``ctoi``: a float colour channel becomes a 12-bit ``GzIntensity`` as the
  skeleton does it, ``(int)(c * 4095)`` after clamping to [0, 1], i.e.
  truncated (:func:`to_gz12`).
* 8-bit files under ``[render] quantization = "gz"`` hold those values with
  their low 4 bits dropped (``GzFlushDisplay2File`` writes ``r >> 4``);
  under ``"none"`` they are ``round(c * 255)`` of the clamped float.
* :func:`quantization_errors`: the RMSE of each quantized image against the
  float one (``compare``'s ``quantization_8bit`` and ``quantization_12bit``).
"""

import numpy as np

ROWS_AT_A_TIME = 64  # to_8bit converts this many rows at a time: its float temporaries stay small


def to_gz12(image):
    """GzRender's GzIntensity: ``ctoi(c) = (short)(c * 4095)`` per channel, (h, w, 3) -> uint16."""
    return (np.clip(image, 0.0, 1.0) * 4095.0).astype(np.uint16)


def to_8bit(image, quantization="none", *, scale=None):
    """The 8-bit values a PNG or PPM of ``image`` (h, w, c) float (times ``scale`` where given) holds: (h, w, c) uint8."""
    out = np.empty(np.shape(image), np.uint8)
    for lo in range(0, len(image), ROWS_AT_A_TIME):
        rows = image[lo:lo + ROWS_AT_A_TIME] if scale is None else image[lo:lo + ROWS_AT_A_TIME] * scale
        if quantization == "gz":
            out[lo:lo + ROWS_AT_A_TIME] = to_gz12(rows) >> 4
        else:
            out[lo:lo + ROWS_AT_A_TIME] = np.round(np.clip(rows, 0.0, 1.0) * 255.0)
    return out


QUANTIZATION_COLUMNS = ("quantization_8bit", "quantization_12bit")


def quantization_errors(image, quantization="none"):
    """RMSE of the 8-bit and of the 12-bit image against the float ``image`` (h, w, c), over its finite pixels.

    Returns
    -------
    dict
        ``{"quantization_8bit": float, "quantization_12bit": float}``.
    """
    image = np.asarray(image, np.float64)
    image = image[np.isfinite(image).all(axis=-1)]  # (n, c): NaN and inf pixels are left out, as in compare's table
    eight = to_8bit(image, quantization) / 255.0
    twelve = to_gz12(image) / 4095.0
    return {"quantization_8bit": float(np.sqrt(np.mean((eight - image) ** 2))),
            "quantization_12bit": float(np.sqrt(np.mean((twelve - image) ** 2)))}


FLUSH_HEADER = "P6 {width} {height} 255\r"
"""The header ``GzFlushDisplay2File`` prints (``fprintf(outfile, "P6 %d %d 255\\r", xres, yres)``)."""


def flush_ppm_bytes(image):
    """The bytes of the homework's flush-to-file P6 PPM of ``image`` (h, w, 3) float: header, then ``r >> 4`` ..."""
    height, width = image.shape[:2]
    return FLUSH_HEADER.format(width=width, height=height).encode() + to_8bit(image[..., :3], "gz").tobytes()


def gzpixel_buffer(image, samples, count):
    """The whole GzPixel frame buffer of one render: r, g, b, alpha as 12-bit values in 16-bit words, z as int32.

    Parameters
    ----------
    image : (h, w, 3) float
    samples : castline.surface.SurfaceSamples
        The render's samples, ``count`` per pixel (shape (count, h, w)).
    count : int

    Returns
    -------
    dict of str -> (h, w) array
        ``r``, ``g``, ``b``: ``ctoi`` of the image; ``alpha``: ``ctoi`` of the share of the
        pixel's samples that hit a surface; ``z``: the nearest hit sample's int z (MAXINT
        where none hit), uint16 and int32.
    """
    from castline.camera import MAXINT

    height, width = image.shape[:2]
    rgb = to_gz12(image[..., :3])
    hit = samples.hit.reshape(count, height, width)
    z = np.where(hit, np.floor(samples.screen_z.astype(np.float64)).reshape(count, height, width), MAXINT)
    return {"r": rgb[..., 0], "g": rgb[..., 1], "b": rgb[..., 2],
            "alpha": to_gz12(hit.mean(axis=0)[..., None])[..., 0], "z": z.min(axis=0).astype(np.int32)}


def write_gzpixel(path, image, samples, count):
    """Write :func:`gzpixel_buffer` to ``path`` (.npz, arrays ``r``, ``g``, ``b``, ``alpha``, ``z``)."""
    np.savez(path, **gzpixel_buffer(image, samples, count))
