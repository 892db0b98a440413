"""Reconstruction filters: how the film weighs samples into pixels.

The film equation (README, "The film")::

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

from dataclasses import dataclass

import numpy as np

FILTERS = ("box", "tent", "gaussian")
DEFAULT_RADIUS = {"box": 0.5, "tent": 1.0, "gaussian": 2.0}
MAX_RADIUS = 8.0


@dataclass(frozen=True)
class ReconstructionFilter:
    """A separable filter of ``radius`` pixels (``box``: the pixel itself)."""

    name: str = "box"
    radius: float = 0.5

    def weight_1d(self, u):
        """Filter profile at offsets ``u`` (pixels): array in, array out."""
        a = np.abs(np.asarray(u, np.float64))
        if self.name == "tent":
            return np.maximum(0.0, 1.0 - a / self.radius)
        sigma = self.radius / 4.0
        edge = np.exp(-self.radius**2 / (2.0 * sigma**2))
        return np.where(a < self.radius, np.maximum(0.0, np.exp(-a * a / (2.0 * sigma**2)) - edge), 0.0)

    @property
    def reach(self):
        """How many neighbouring pixels on each side can hold a sample inside the radius."""
        return 0 if self.name == "box" else int(np.ceil(self.radius + 1.0))

    def weights(self, offsets, pattern_weights):
        """Weight of sample s of the pixel (di, dj) away: (2 reach + 1, 2 reach + 1, k), indexed [dj, di, s].

        Parameters
        ----------
        offsets : (k, 2) float64
            Sample offsets from their pixel's centre.
        pattern_weights : (k,) float64
        """
        if self.name == "box":
            return np.asarray(pattern_weights, np.float64)[None, None, :]
        steps = np.arange(-self.reach, self.reach + 1, dtype=np.float64)
        wx = self.weight_1d(steps[:, None] + offsets[None, :, 0])            # (2 reach + 1, k)
        wy = self.weight_1d(steps[:, None] + offsets[None, :, 1])
        return wy[:, None, :] * wx[None, :, :] * np.asarray(pattern_weights)[None, None, :]

    def describe(self):
        if self.name == "box":
            return "box (each pixel's own samples)"
        return f"{self.name}, radius {self.radius:g} px (samples shared with neighbouring pixels)"


def make_filter(name, radius=None, pattern=None):
    """A :class:`ReconstructionFilter`; ``radius`` defaults per filter.

    With ``pattern`` (a SamplePattern), also checks that every pixel's own
    samples have some weight, so no pixel is left without any.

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
        own = result.weights(pattern.offsets, pattern.weights)[result.reach, result.reach]
        if not own.sum() > 0.0:
            raise ValueError(f"a {name} filter of radius {radius:g} px gives no weight to any sample of the "
                             f"{pattern.name!r} pattern ({pattern.count} per pixel): use a larger radius")
    return result
