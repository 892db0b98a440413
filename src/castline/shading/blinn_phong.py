"""Normalised Blinn-Phong: f = kd / pi + ks C(n) (N.H)^n (cosine not included).

``normalization = "exact"``: C(n) = (n + 2)(n + 4) / (8 pi (2^(-n/2) + n)),
which makes the lobe's albedo 1 at normal incidence; ``"approx"``: the
common (n + 8) / (8 pi), up to 7.5 % too bright (near n = 9).  Diffuse
albedo: ``kd``.
"""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.shading.microfacet import INV_PI, half_vector
from castline.shading.parameters import Parameter, columns
from castline.numerics import guarded_pow

NAME = "blinn_phong"
NORMALIZATIONS = ("exact", "approx")
PARAMETERS = (Parameter("kd", 3, (0.5, 0.5, 0.5)), Parameter("ks", 3, (0.3, 0.3, 0.3)),
              Parameter("exponent", 1, 32.0, 0.0, np.inf),
              Parameter("normalization", 1, "exact", choices=NORMALIZATIONS))
_COLUMN = columns(PARAMETERS)
KD, KS, EXPONENT, NORMALIZATION = _COLUMN["kd"], _COLUMN["ks"], _COLUMN["exponent"], _COLUMN["normalization"]


def lobes(values):
    return (("diffuse", None if np.any(values["kd"] > 0) else "kd = 0"),
            ("specular", None if np.any(values["ks"] > 0) else "ks = 0"))


@inline_kernel
def normalization(n, approximate):
    """C(n): the exact constant, or (n + 8) / (8 pi)."""
    if approximate:
        return (n + 8.0) * 0.125 * INV_PI
    return (n + 2.0) * (n + 4.0) * 0.125 * INV_PI / (2.0 ** (-0.5 * n) + n)


@kernel
def diffuse_albedo(p):
    return p[KD], p[KD + 1], p[KD + 2]


@kernel
def evaluate(p, lx, ly, lz, vx, vy, vz):
    """f(L, V) in the local frame (both above the surface); cosine not included."""
    hx, hy, hz, exists = half_vector(lx, ly, lz, vx, vy, vz)
    lobe = 0.0
    if exists:
        lobe = normalization(p[EXPONENT], p[NORMALIZATION] != 0.0) * guarded_pow(hz, p[EXPONENT])
    return (p[KD] * INV_PI + p[KS] * lobe, p[KD + 1] * INV_PI + p[KS + 1] * lobe,
            p[KD + 2] * INV_PI + p[KS + 2] * lobe)
