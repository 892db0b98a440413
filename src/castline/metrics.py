"""Image metrics for comparing two renders: RMSE, PSNR, max abs error, share over 1/255, FLIP.

All metrics compare linear float images as they are displayed: castline's
8-bit files are written without a transfer curve, so the values *are* the
display values.  FLIP (NVIDIA's perceptual metric, the ``flip-evaluator``
package) sees both images clamped to [0, 1] as LDR display images.
"""

import numpy as np

ONE_STEP = 1.0 / 255.0
# A pixel "differs" when it would differ in an 8-bit image: by more than half a step.
HALF_STEP = 0.5 * ONE_STEP
METRICS = ("rmse", "psnr", "max_abs", "over_1_255", "flip", "nonfinite")


def largest_channel(image):
    """(h, w): each pixel's largest channel of ``image`` (h, w, c), NaN where one is NaN.

    The same values as ``image.max(axis=2)``, which numpy reduces along the
    short last axis several times slower than these whole-plane maxima.
    """
    return np.maximum.reduce([image[..., c] for c in range(image.shape[2])]) if image.shape[2] > 1 \
        else image[..., 0].copy()


def image_metrics(reference, test):
    """Compare two (h, w, 3) images.

    A pixel with a NaN or infinite channel in either image is counted in
    ``nonfinite`` and left out of every other statistic (a NaN compares
    false, so it would otherwise never count as a difference).

    Returns
    -------
    dict
        ``rmse``; ``psnr`` in dB for a peak of 1 (inf for equal images);
        ``max_abs``; ``over_1_255``, the share of pixels where some channel
        differs by more than 1/255; ``flip``, the mean FLIP error (None when
        flip-evaluator is not installed), each over the finite pixels;
        ``nonfinite``, the number of pixels left out.
    """
    a = np.asarray(reference, np.float64)[..., :3]
    b = np.asarray(test, np.float64)[..., :3]
    finite = finite_mask(a, b)
    if not finite.all():  # the left-out pixels take the reference's value, so FLIP sees no edge there
        b = np.where(finite[..., None], b, np.where(np.isfinite(a), a, 0.0))
        a = np.where(np.isfinite(a), a, b)
    difference = (b - a)[finite]
    mse = float(np.mean(difference**2)) if difference.size else 0.0
    return {
        "rmse": float(np.sqrt(mse)),
        "psnr": float("inf") if mse == 0.0 else float(10.0 * np.log10(1.0 / mse)),
        "max_abs": float(np.abs(difference).max()) if difference.size else 0.0,
        "over_1_255": float((np.abs(difference).max(axis=-1) > ONE_STEP).mean()) if difference.size else 0.0,
        "flip": flip_error(a, b),
        "nonfinite": int((~finite).sum()),
    }


def finite_mask(*images):
    """(h, w) bool: True where every channel of every one of ``images`` (each (h, w, c)) is finite."""
    return np.logical_and.reduce([np.isfinite(np.asarray(image)).all(axis=-1) for image in images])


def share_text(share, pixels):
    """A share of ``pixels`` pixels as text: ``"12.34%"``, or with its count where two decimals would hide it.

    ``share_text(4 / 196608, 196608)`` is ``"0.002% (4 pixels)"``, not ``"0.00%"``; one pixel is ``"1 pixel"``.
    """
    count = round(share * pixels)
    text = f"{share:.2%}"
    if count and float(text[:-1]) == 0.0:
        return f"{share * 100:.2g}% ({count} pixel{'' if count == 1 else 's'})"
    return text


def flip_error(reference, test):
    """Mean FLIP error of two images clamped to [0, 1], or None without flip-evaluator."""
    try:
        import flip_evaluator
    except ImportError:
        return None
    clamp = [np.ascontiguousarray(np.clip(x, 0.0, 1.0), np.float32) for x in (reference, test)]
    return float(flip_evaluator.evaluate(clamp[0], clamp[1], "LDR", applyMagma=False)[1])
