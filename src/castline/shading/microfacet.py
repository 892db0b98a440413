"""Shared pieces of the models: 1/pi, Schlick weights, Fresnel, GGX, GTR1.

Directions are in the local shading frame (N = +z, X = +x, Y = +y), unit length.
"""

import numpy as np

from castline._numba import inline_kernel
from castline.numerics import safe_sqrt

INV_PI = 1.0 / np.pi
ALPHA_MIN = 1e-4  # smallest GGX alpha (Mitsuba's clamp); the Disney mapping clamps at 0.001 first


@inline_kernel
def schlick_weight(u):
    """(1 - u)^5 with 1 - u clamped to [0, 1] (u may exceed 1 by rounding)."""
    m = min(max(1.0 - u, 0.0), 1.0)
    m2 = m * m
    return m2 * m2 * m


@inline_kernel
def ggx_d(hx, hy, hz, ax, ay):
    """Anisotropic GGX (GTR2) distribution of the unit half vector h: 1 / (pi ax ay (x^2/ax^2 + y^2/ay^2 + z^2)^2).

    The sum of squares has no cancellation near alpha -> 0; values below 1e-20 (times hz) are 0.
    """
    t = (hx / ax) ** 2 + (hy / ay) ** 2 + hz * hz
    d = 1.0 / (np.pi * ax * ay * t * t)
    return d if d * hz > 1e-20 else 0.0


@inline_kernel
def smith_g1(vx, vy, vz, m_dot_v, ax, ay):
    """Smith's GGX masking of direction v (vz > 0) for microfacet normal m: 2 vz / (vz + sqrt((vx ax)^2 + (vy ay)^2 + vz^2)).

    Equal to ``2 / (1 + sqrt(1 + alpha_v^2 tan^2))``; 0 where v sees the back of the facet (``m.v <= 0``).
    """
    if m_dot_v * vz <= 0.0:
        return 0.0
    xy = (vx * ax) ** 2 + (vy * ay) ** 2
    if xy == 0.0:
        return 1.0
    return 2.0 * vz / (vz + np.sqrt(xy + vz * vz))


@inline_kernel
def gtr1(hz, alpha):
    """Berry's GTR1 distribution (Disney clearcoat), in the stable form (a^2 - 1) / (pi ln a^2 (a^2 hz^2 + |N x H|^2)).

    ``1 + (a^2 - 1) hz^2`` cancels near hz = 1 in float32; ``1 - hz^2`` is ``|N x H|^2`` for a unit H.  At
    alpha = 1 the ratio (a^2 - 1) / ln a^2 is 0/0 with limit 1.
    """
    a2 = alpha * alpha
    ratio = (a2 - 1.0) / np.log(a2) if abs(a2 - 1.0) > 1e-12 else 1.0
    sin2 = max(1.0 - hz * hz, 0.0)
    d = ratio / (np.pi * (a2 * hz * hz + sin2))
    return d if d * hz > 1e-20 else 0.0


@inline_kernel
def fresnel_dielectric(cos_i, eta):
    """Unpolarised Fresnel reflectance at a dielectric of relative index ``eta``, light arriving at cos_i.

    cos_i < 0 means from inside (the index inverts); total internal reflection gives 1, eta = 1 gives 0.
    """
    if eta == 1.0:
        return 0.0
    eta_it = eta if cos_i >= 0.0 else 1.0 / eta
    c = abs(cos_i)
    if c == 0.0:
        return 1.0
    sin_t2 = (1.0 - c * c) / (eta_it * eta_it)
    if sin_t2 >= 1.0:
        return 1.0
    cos_t = np.sqrt(1.0 - sin_t2)
    r_s = (c - eta_it * cos_t) / (c + eta_it * cos_t)
    r_p = (cos_t - eta_it * c) / (cos_t + eta_it * c)
    return 0.5 * (r_s * r_s + r_p * r_p)


@inline_kernel
def fresnel_conductor(cos_i, eta, k):
    """Unpolarised Fresnel reflectance of a conductor with complex index eta + i k, for 0 <= cos_i <= 1.

    The closed form: with s = a^2 + b^2 = sqrt((eta^2 - k^2 - sin^2)^2 + 4 eta^2 k^2) and
    a^2 = (s + eta^2 - k^2 - sin^2) / 2,
    R_s = (s - 2 a cos + cos^2) / (s + 2 a cos + cos^2),
    R_p = R_s (s cos^2 - 2 a cos sin^2 + sin^4) / (s cos^2 + 2 a cos sin^2 + sin^4).
    """
    c2 = cos_i * cos_i
    s2 = 1.0 - c2
    t = eta * eta - k * k - s2
    ab = safe_sqrt(t * t + 4.0 * eta * eta * k * k)   # a^2 + b^2
    a = safe_sqrt(0.5 * (ab + t))
    num_s, cross_s = ab + c2, 2.0 * cos_i * a
    r_s = (num_s - cross_s) / (num_s + cross_s) if num_s + cross_s > 0.0 else 1.0
    num_p, cross_p = ab * c2 + s2 * s2, cross_s * s2
    r_p = r_s * (num_p - cross_p) / (num_p + cross_p) if num_p + cross_p > 0.0 else r_s
    return 0.5 * (r_s + r_p)


@inline_kernel
def half_vector(lx, ly, lz, vx, vy, vz):
    """Unit (L + V) / |L + V| and whether it exists (|L + V| > 1e-12; L = -V has none)."""
    hx, hy, hz = lx + vx, ly + vy, lz + vz
    length = np.sqrt(hx * hx + hy * hy + hz * hz)
    if not length > 1e-12:
        return 0.0, 0.0, 1.0, False
    return hx / length, hy / length, hz / length, True
