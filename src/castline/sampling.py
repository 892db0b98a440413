"""Sample patterns: where inside each pixel both pipelines sample, and with what weight.

One :class:`SamplePattern` feeds the ray caster and the rasterizer alike, and
the film resolves with its weights.  Offsets are *sample position* offsets in
pixels, added to the pixel centre that ``pixel_center`` defines.
"""

from dataclasses import dataclass

import numpy as np

# GzRender HW6: (dx, dy, weight).  The homework shifts the *geometry* by (dx, dy),
# so the equivalent sample position is (i - dx, j - dy).
GZ6_TABLE = np.array([
    [-0.52, 0.38, 0.128],
    [0.41, 0.56, 0.119],
    [0.27, 0.08, 0.294],
    [-0.17, -0.29, 0.249],
    [0.58, -0.55, 0.104],
    [-0.31, -0.71, 0.106],
])


@dataclass(frozen=True)
class SamplePattern:
    """Sub-pixel sample offsets and weights, identical in every pixel.

    Attributes
    ----------
    name : str
    offsets : (k, 2) float64
        Screen-space (x, y) offsets in pixels from the pixel centre.
    weights : (k,) float64
        Filter weights, summing to 1.
    """

    name: str
    offsets: np.ndarray
    weights: np.ndarray

    @property
    def count(self):
        return len(self.weights)


def make_pattern(name, spp=None, *, seed=0):
    """Build a named pattern.

    Parameters
    ----------
    name : {"centre", "grid", "jitter", "gz6"}
        ``centre``: one sample at the pixel centre; ``grid``: a regular
        k x k grid (``spp = k*k``); ``jitter``: one seeded jitter per stratum
        of that grid (the same in every pixel, so results are deterministic);
        ``gz6``: the GzRender HW6 table.
    spp : int, optional
        Samples per pixel.
    seed : int

    Raises
    ------
    ValueError
        When ``spp`` does not fit the pattern.
    """
    if name == "centre":
        if spp not in (None, 1):
            raise ValueError(f"pattern 'centre' takes 1 sample per pixel, got spp = {spp}")
        return SamplePattern("centre", np.zeros((1, 2)), np.ones(1))
    if name == "gz6":
        if spp not in (None, 6):
            raise ValueError(f"pattern 'gz6' has 6 samples per pixel, got spp = {spp}")
        weights = GZ6_TABLE[:, 2] / GZ6_TABLE[:, 2].sum()
        return SamplePattern("gz6", -GZ6_TABLE[:, :2].copy(), weights)
    spp = 1 if spp is None else spp
    k = int(round(np.sqrt(spp)))
    if spp < 1 or k * k != spp:
        raise ValueError(f"pattern {name!r} needs a square sample count (1, 4, 9, 16, ...), got spp = {spp}")
    a, b = np.meshgrid(np.arange(k), np.arange(k))
    strata = np.stack([a.ravel(), b.ravel()], axis=1).astype(np.float64)
    if name == "grid":
        offsets = (strata + 0.5) / k - 0.5
    else:
        offsets = (strata + np.random.default_rng(seed).random(strata.shape)) / k - 0.5
    return SamplePattern(name, offsets, np.full(spp, 1.0 / spp))


def pixel_centre_offset(pixel_center):
    """Where pixel (i, j)'s centre lies: at screen ``(i, j) + offset`` in x and y.

    The one statement of the pixel-centre rule: ``"integer"`` (GzRender)
    puts it at the integer coordinates, ``"half"`` half a pixel further.
    """
    return 0.5 if pixel_center == "half" else 0.0


def pattern_offsets(pattern, pixel_center):
    """(k, 2) position of each sample relative to the integer pixel grid: centre rule + pattern offset.

    Sample ``s`` of pixel (i, j) is at ``(i, j) + pattern_offsets(...)[s]``.
    """
    return pattern.offsets + pixel_centre_offset(pixel_center)


def pixel_centres(width, height, pixel_center):
    """Screen positions of the pixel centres: (height, width, 2) float64 (x, y)."""
    shift = pixel_centre_offset(pixel_center)
    x, y = np.meshgrid(np.arange(width) + shift, np.arange(height) + shift)
    return np.stack([x, y], axis=-1)


def sample_positions(pattern, width, height, pixel_center):
    """Screen positions of every sample: (k, height, width, 2) float64 (x, y).

    Sample ``s`` of pixel ``(i, j)`` (column i, row j) is at
    ``(i, j) + pattern_offsets(pattern, pixel_center)[s]``.
    """
    grid = pixel_centres(width, height, "integer")
    return grid[None] + pattern_offsets(pattern, pixel_center)[:, None, None, :]
