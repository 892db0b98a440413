"""Sample patterns: where inside each pixel both pipelines sample, and with what weight.

One :class:`SamplePattern` feeds the ray caster and the rasterizer alike, and
the film resolves with its weights.  Offsets are *sample position* offsets in
pixels, added to the pixel centre that ``pixel_center`` defines.

Fixed patterns (``centre``, ``grid``, ``gz6``) put sample s at the same
offset in every pixel.  The ``jitter`` pattern is stratified per pixel: its
sample s lies in stratum s of a k x k grid at a position drawn from a
counter-based hash of (seed, pixel index, s), so it is deterministic and
independent of thread count and traversal order.  Jittered positions lie on
the 1/256-pixel grid of the rasterizer's fixed point (``POSITION_STEPS``), so
both pipelines sample exactly the same points and a triangle with corners on
that grid is snapped exactly; the 256 steps of a pixel side are dealt out to
the k strata without gaps or overlap.  The price of the grid: a pixel's 256
positions run from -128/256 to +127/256, so a jittered sample lies on average
half a step (1/512 pixel) up and left of its stratum's centre.
"""

from dataclasses import field, replace

import numpy as np

from castline import _core
from castline.records import record

POSITION_STEPS = 256  # a pixel side holds 256 jitter steps: the rasterizer's 8 sub-pixel bits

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


@record
class SamplePattern:
    """Sub-pixel sample offsets and weights.

    Attributes
    ----------
    name : str
    offsets : (k, 2) float64
        Screen-space (x, y) offsets in pixels from the pixel centre: where
        sample s lies in every pixel, or (jittered) its mean offset.
    weights : (k,) float64
        Pattern weights, summing to 1.
    jitter_first : (k, 2) int64
        Jittered patterns: the first 1/256-pixel step of each stratum in x and
        y, counted from the pixel centre; (0, 2) for fixed patterns.
    jitter_count : (k, 2) int64
        Jittered patterns: how many steps each stratum spans in x and y.
    seed : int
        Seed of the jitter hash.
    """

    name: str
    offsets: np.ndarray
    weights: np.ndarray
    jitter_first: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))
    jitter_count: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))
    seed: int = 0

    @property
    def count(self):
        return len(self.weights)

    @property
    def jittered(self):
        """Whether sample positions vary from pixel to pixel."""
        return len(self.jitter_first) > 0

    def shifted(self, dx, dy):
        """The same pattern with every sample moved by (dx, dy) pixels (whole 1/256 steps when jittered)."""
        moved = replace(self, offsets=self.offsets + [dx, dy])
        if not self.jittered:
            return moved
        steps = np.array([dx, dy]) * POSITION_STEPS
        if not np.array_equal(steps, np.round(steps)):
            raise ValueError(f"a jittered pattern moves in steps of 1/{POSITION_STEPS} pixel, not ({dx}, {dy})")
        return replace(moved, jitter_first=self.jitter_first + steps.astype(np.int64))

    def kernel_arguments(self, pixel_center):
        """``(offsets, jitter_first, jitter_count, seed)`` for :func:`sample_offset`, with the centre rule applied.

        Offsets become positions relative to the integer pixel grid, the
        jitter steps count from the integer grid too.
        """
        shift = pixel_centre_offset(pixel_center)
        return (self.offsets + shift, self.jitter_first + int(shift * POSITION_STEPS), self.jitter_count,
                np.int64(self.seed))


def make_pattern(name, spp=None, *, seed=0):
    """Build a named pattern.

    Parameters
    ----------
    name : {"centre", "grid", "jitter", "gz6"}
        ``centre``: one sample at the pixel centre; ``grid``: a regular
        k x k grid (``spp = k*k``); ``jitter``: one sample in each stratum of
        that grid, at a position hashed from (seed, pixel, sample) on the
        1/256-pixel grid; ``gz6``: the GzRender HW6 table.
    spp : int, optional
        Samples per pixel.
    seed : int

    Raises
    ------
    ValueError
        When ``spp`` does not fit the pattern, or a jitter has more strata
        per side than the 256 position steps.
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
    if name == "jitter" and k > POSITION_STEPS:
        raise ValueError(f"pattern 'jitter' has at most {POSITION_STEPS} strata per side, got spp = {spp}")
    a, b = np.meshgrid(np.arange(k), np.arange(k))
    strata = np.stack([a.ravel(), b.ravel()], axis=1).astype(np.float64)
    weights = np.full(spp, 1.0 / spp)
    if name == "grid":
        return SamplePattern(name, (strata + 0.5) / k - 0.5, weights)
    # stratum a owns the steps ceil(256 a / k) .. ceil(256 (a + 1) / k) - 1 of the pixel side
    bounds = -(-POSITION_STEPS * np.arange(k + 1) // k)
    first = bounds[strata.astype(np.int64)] - POSITION_STEPS // 2
    count = bounds[strata.astype(np.int64) + 1] - bounds[strata.astype(np.int64)]
    return SamplePattern(name, (first + (count - 1) / 2.0) / POSITION_STEPS, weights, first, count, int(seed))


def pixel_centre_offset(pixel_center):
    """Where pixel (i, j)'s centre lies: at screen ``(i, j) + offset`` in x and y.

    The one statement of the pixel-centre rule: ``"integer"`` (GzRender)
    puts it at the integer coordinates, ``"half"`` half a pixel further.
    """
    return 0.5 if pixel_center == "half" else 0.0


def pixel_centres(width, height, pixel_center):
    """Screen positions of the pixel centres: (height, width, 2) float64 (x, y)."""
    shift = pixel_centre_offset(pixel_center)
    x, y = np.meshgrid(np.arange(width) + shift, np.arange(height) + shift)
    return np.stack([x, y], axis=-1)


def offsets_at(pattern, pixel_center, sample, col, row, width):
    """Offsets of chosen samples from their integer grid points: (n, 2) float64.

    Parameters
    ----------
    sample, col, row : (n,) int64
        Sample s of pixel (col, row).
    width : int
        Image width (jittered positions hash the pixel index ``row * width + col``).
    """
    sample, col, row = (np.ascontiguousarray(a, np.int64) for a in (sample, col, row))
    out = np.empty((len(sample), 2))
    _core.sample_offsets(*pattern.kernel_arguments(pixel_center), sample, col, row, width, out)
    return out


def sample_positions(pattern, width, height, pixel_center):
    """Screen positions of every sample: (k, height, width, 2) float64 (x, y).

    Sample ``s`` of pixel ``(i, j)`` (column i, row j) is at ``(i, j)`` plus
    its offset (:func:`sample_offset`).
    """
    s, j, i = (a.ravel() for a in np.meshgrid(np.arange(pattern.count), np.arange(height), np.arange(width),
                                               indexing="ij"))
    offsets = offsets_at(pattern, pixel_center, s, i, j, width).reshape(pattern.count, height, width, 2)
    return pixel_centres(width, height, "integer")[None] + offsets
