"""Reconstruction filters: how the film weighs samples into pixels.

The film equation (docs/pipelines.md, the film)::

    I(p) = sum_q sum_s f(x_qs - c_p) a_s L_qs  /  sum_q sum_s f(x_qs - c_p) a_s

over the pixels q near p and their samples s, with ``x_qs`` the sample's
screen position, ``c_p`` the centre of pixel p, ``a_s`` the pattern's weight
(uniform except for the GzRender HW6 table) and ``L_qs`` the sample's colour.
Pixels at the image border are normalised by the weights that exist.

* ``box``: each pixel's own samples only (``f = 1`` on the pixel's samples,
  whatever their offset), so the HW6 table keeps its meaning: its samples up
  to 0.71 pixel from the centre still belong to their own pixel.
* ``tent``: ``f(x, y) = t(x) t(y)``, ``t(u) = max(0, 1 - |u| / r)``; default r = 1.
* ``gaussian``: ``f(x, y) = g(x) g(y)``, ``g(u) = max(0, exp(-u^2 / (2 s^2)) -
  exp(-r^2 / (2 s^2)))`` with ``s = r / 4`` (shifted to reach 0 at the
  radius, as Mitsuba's ``gaussian``); default r = 2, so s = 0.5.

The wider filters share samples between neighbouring pixels.
"""

import numpy as np

from castline import _core
from castline.records import record
from castline.sampling import POSITION_STEPS

FILTERS = ("box", "tent", "gaussian")
PROFILE_CODE = {"box": 0, "tent": 1, "gaussian": 2}  # the filter's number in the core (src/core/film/filters.h)
DEFAULT_RADIUS = {"box": 0.5, "tent": 1.0, "gaussian": 2.0}
MAX_RADIUS = 8.0


@record
class ReconstructionFilter:
    """A separable filter of ``radius`` pixels (``box``: the pixel itself)."""

    name: str = "box"
    radius: float = 0.5

    @property
    def code(self):
        """The filter's number in the core's profile (src/core/film/filters.h)."""
        return PROFILE_CODE[self.name]

    def weight_1d(self, u):
        """Filter profile at offsets ``u`` (pixels): array in, array out."""
        u = np.asarray(u, np.float64)
        out = np.empty(u.size)
        _core.filter_profile(self.code, self.radius, np.ascontiguousarray(u.ravel()), out)
        return out.reshape(u.shape)

    @property
    def reach(self):
        """How many neighbouring pixels on each side can hold a sample inside the radius."""
        return 0 if self.name == "box" else int(np.ceil(self.radius + 1.0))

    def own_weight(self, offsets, pattern_weights):
        """Total weight a pixel gives its own samples at ``offsets`` (k, 2) from its centre (box: all of it)."""
        if self.name == "box":
            return float(np.sum(pattern_weights))
        return float(np.sum(self.weight_1d(offsets[:, 0]) * self.weight_1d(offsets[:, 1]) * pattern_weights))

    def describe(self):
        if self.name == "box":
            return "box (each pixel's own samples)"
        return f"{self.name}, radius {self.radius:g} px (samples shared with neighbouring pixels)"


def make_filter(name, radius=None, pattern=None):
    """A :class:`ReconstructionFilter`; ``radius`` defaults per filter.

    With ``pattern`` (a SamplePattern), also checks that every pixel's own
    samples have some weight, so no pixel is left without any (for a jitter,
    wherever in its stratum each sample falls).

    Raises
    ------
    ValueError
        An unknown name, a radius for ``box``, a radius outside (0,
        MAX_RADIUS], or a radius too small for the pattern.
    """
    if name not in FILTERS:
        raise ValueError(f"{name!r} is not one of {', '.join(map(repr, FILTERS))}")
    if name == "box":
        if radius not in (None, 0.5):
            raise ValueError(f"filter 'box' weighs each pixel's own samples and takes no radius, got {radius}")
        return ReconstructionFilter("box", 0.5)
    radius = DEFAULT_RADIUS[name] if radius is None else float(radius)
    if not 0.0 < radius <= MAX_RADIUS:
        raise ValueError(f"filter radius must be in (0, {MAX_RADIUS:g}] pixels, got {radius}")
    result = ReconstructionFilter(name, radius)
    if pattern is not None:
        offsets = pattern.offsets
        if pattern.jittered:  # the stratum's outer step farthest from the pixel centre
            lo = pattern.jitter_first / POSITION_STEPS
            hi = (pattern.jitter_first + pattern.jitter_count - 1) / POSITION_STEPS
            offsets = np.maximum(np.abs(lo), np.abs(hi))
        if not result.own_weight(offsets, pattern.weights) > 0.0:
            raise ValueError(f"a {name} filter of radius {radius:g} px gives no weight to any sample of the "
                             f"{pattern.name!r} pattern ({pattern.count} per pixel): use a larger radius")
    return result
