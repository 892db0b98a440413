"""A material's response to the environment: the weights of its reflection, refraction and irradiance lookups."""

from dataclasses import field

import numpy as np

from castline.records import record


@record
class EnvironmentResponse:
    """How a material sees the environment: weights of env(R), env(T) and of the irradiance E(N)/pi.

    Attributes
    ----------
    reflect, refract, irradiance : (3,) float64
        Colour weights, added to the model's colour.
    ior : (3,) float64
        Index of refraction per channel (three equal ones without chromatic aberration).
    blur : float
        Angular width (radians) of the pre-filtered lookup (``filter = "mip"``).
    fresnel : bool
        Schlick weighting: reflect F, refract 1 - F.
    """

    reflect: np.ndarray = field(default_factory=lambda: np.zeros(3))
    refract: np.ndarray = field(default_factory=lambda: np.zeros(3))
    ior: np.ndarray = field(default_factory=lambda: np.full(3, 1.5))
    blur: float = 0.0
    fresnel: bool = False
    irradiance: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __eq__(self, other):
        return isinstance(other, EnvironmentResponse) and self.key() == other.key()

    def __hash__(self):
        return hash(self.key())

    def key(self):
        return (tuple(self.reflect), tuple(self.refract), tuple(self.ior), self.blur, self.fresnel,
                tuple(self.irradiance))

    @property
    def mirrors(self):
        """Whether reflection or refraction lookups (or traced rays) run."""
        return bool(self.reflect.any() or self.refract.any())

    @property
    def any(self):
        return self.mirrors or bool(self.irradiance.any())

    @property
    def chromatic(self):
        return bool(self.refract.any() and np.ptp(self.ior) > 0.0)


NO_RESPONSE = EnvironmentResponse()
