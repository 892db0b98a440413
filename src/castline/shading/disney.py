"""The Disney principled BRDF (Burley 2012, the reference shader ``disney.brdf``); cosine not included.

``variant``:

* ``"2014"`` (default): the reference with the 2014 specular G,
  ``SGa(w) = 1 / (N.w + sqrt((w.X ax)^2 + (w.Y ay)^2 + (N.w)^2))``;
* ``"2012"``: the 2012 notes' isotropic G with ``alpha_g = (0.5 + 0.5 r)^2``;
* ``"mitsuba"``: Mitsuba 3's ``principled`` (exact dielectric Fresnel of the
  index that ``specular`` maps to, Rec.709 luminance for tints, clearcoat
  without ``1 / (4 N.L N.V)``, no specular lobe at ``specular = 0``), divided
  by N.L so that, like the others, it excludes the cosine.

Where the course note's final equation deviates (each has a test):
F_D90 and F_ss90 use theta_d = angle(L, H), not angle(N, H); G_s is SGa, not
the note's ``alpha_G = (1 + r^2) / 2`` form; D_s is the anisotropic GTR2
that integrates to 1 (the note mixes up the axes); the clearcoat D uses N.H,
not N.V (which breaks reciprocity); the clearcoat weight 0.25 is the note's.

Diffuse albedo (for the ambient light): ``(1 - metallic) base_color``.
Stable forms: Schlick weights clamp 1 - u to [0, 1]; alpha >= 0.001; the
clearcoat GTR1 is written without the cancelling ``1 + (a^2 - 1) NH^2``; the
subsurface ``1 / (N.L + N.V)`` is only formed with both positive.
"""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.numerics import safe_sqrt
from castline.shading.microfacet import (INV_PI, fresnel_dielectric, ggx_d, gtr1, half_vector, schlick_weight,
                                         smith_g1)
from castline.shading.parameters import Parameter, columns

NAME = "disney"
VARIANTS = ("2014", "2012", "mitsuba")
V2014, V2012, VMITSUBA = 0, 1, 2
PARAMETERS = (
    Parameter("base_color", 3, (0.82, 0.67, 0.16)),
    Parameter("metallic", 1, 0.0), Parameter("subsurface", 1, 0.0), Parameter("specular", 1, 0.5),
    Parameter("specular_tint", 1, 0.0), Parameter("roughness", 1, 0.5), Parameter("anisotropic", 1, 0.0),
    Parameter("sheen", 1, 0.0), Parameter("sheen_tint", 1, 0.5), Parameter("clearcoat", 1, 0.0),
    Parameter("clearcoat_gloss", 1, 1.0), Parameter("variant", 1, "2014", choices=VARIANTS),
)
_COLUMN = columns(PARAMETERS)
BASE, METALLIC, SUBSURFACE, SPECULAR = _COLUMN["base_color"], _COLUMN["metallic"], _COLUMN["subsurface"], \
    _COLUMN["specular"]
SPECULAR_TINT, ROUGHNESS, ANISOTROPIC = _COLUMN["specular_tint"], _COLUMN["roughness"], _COLUMN["anisotropic"]
SHEEN, SHEEN_TINT, CLEARCOAT, CLEARCOAT_GLOSS = _COLUMN["sheen"], _COLUMN["sheen_tint"], _COLUMN["clearcoat"], \
    _COLUMN["clearcoat_gloss"]
VARIANT = _COLUMN["variant"]
ALPHA_FLOOR = 0.001  # the reference's (and Mitsuba's) smallest alpha along either axis
# Lobes for evaluate_lobe (diffuse includes the retro-reflection and the subsurface blend).
LOBE_ALL, LOBE_DIFFUSE, LOBE_SHEEN, LOBE_SPECULAR, LOBE_CLEARCOAT = -1, 0, 1, 2, 3
LOBES = {"diffuse": LOBE_DIFFUSE, "sheen": LOBE_SHEEN, "specular": LOBE_SPECULAR, "clearcoat": LOBE_CLEARCOAT}


def lobes(values):
    """Which lobes a material runs, and why the others do not (for the plan)."""
    metal = values["metallic"] >= 1.0
    mitsuba_no_specular = values["variant"] == "mitsuba" and values["specular"] == 0.0
    return (
        ("diffuse", "metallic = 1" if metal else None),
        ("subsurface", "metallic = 1" if metal else (None if values["subsurface"] > 0 else "subsurface = 0")),
        ("specular", "variant 'mitsuba' with specular = 0" if mitsuba_no_specular else None),
        ("sheen", "metallic = 1" if metal else (None if values["sheen"] > 0 else "sheen = 0")),
        ("clearcoat", None if values["clearcoat"] > 0 else "clearcoat = 0"),
    )


@inline_kernel
def mix(a, b, t):
    return a * (1.0 - t) + b * t


@kernel
def diffuse_albedo(p):
    w = 1.0 - p[METALLIC]
    return w * p[BASE], w * p[BASE + 1], w * p[BASE + 2]


@inline_kernel
def _tint(p, weights):
    """base / luminance (1 where the luminance is 0), for the luminance weights (3,)."""
    lum = weights[0] * p[BASE] + weights[1] * p[BASE + 1] + weights[2] * p[BASE + 2]
    if lum > 0.0:
        return p[BASE] / lum, p[BASE + 1] / lum, p[BASE + 2] / lum
    return 1.0, 1.0, 1.0


@inline_kernel
def _alphas(p):
    aspect = np.sqrt(1.0 - 0.9 * p[ANISOTROPIC])
    r2 = p[ROUGHNESS] * p[ROUGHNESS]
    return max(ALPHA_FLOOR, r2 / aspect), max(ALPHA_FLOOR, r2 * aspect)


@inline_kernel
def _sg_isotropic(n_dot_w, alpha):
    """The 2012 notes' smithG_GGX: 1 / (N.w + sqrt(a^2 + N.w^2 - a^2 N.w^2))."""
    a2 = alpha * alpha
    b = n_dot_w * n_dot_w
    return 1.0 / (n_dot_w + np.sqrt(a2 + b - a2 * b))


@inline_kernel
def _sga(wx, wy, wz, ax, ay):
    """The 2014 anisotropic smithG: 1 / (N.w + sqrt((w.X ax)^2 + (w.Y ay)^2 + (N.w)^2))."""
    return 1.0 / (wz + np.sqrt((wx * ax) ** 2 + (wy * ay) ** 2 + wz * wz))


LUMINANCE_REFERENCE = np.array([0.3, 0.6, 0.1])
LUMINANCE_709 = np.array([0.212671, 0.715160, 0.072169])


@kernel
def evaluate(p, lx, ly, lz, vx, vy, vz):
    """f(L, V) in the local frame (both above the surface: the caller checks); cosine not included."""
    return evaluate_lobe(p, LOBE_ALL, lx, ly, lz, vx, vy, vz)


@kernel
def evaluate_lobe(p, lobe, lx, ly, lz, vx, vy, vz):
    """One lobe of f (``LOBES``), or all of them (``LOBE_ALL``); cosine not included."""
    if p[VARIANT] == VMITSUBA:
        return _evaluate_mitsuba(p, lobe, lx, ly, lz, vx, vy, vz)
    return _evaluate_reference(p, lobe, lx, ly, lz, vx, vy, vz)


@kernel
def _evaluate_reference(p, lobe, lx, ly, lz, vx, vy, vz):
    """The 2014 and 2012 variants."""
    hx, hy, hz, exists = half_vector(lx, ly, lz, vx, vy, vz)
    if not exists:
        return 0.0, 0.0, 0.0
    l_dot_h = hx * lx + hy * ly + hz * lz
    fl, fv, fh = schlick_weight(lz), schlick_weight(vz), schlick_weight(l_dot_h)
    metallic, roughness = p[METALLIC], p[ROUGHNESS]
    tr, tg, tb = _tint(p, LUMINANCE_REFERENCE)
    spec_tint = p[SPECULAR_TINT]
    s = 0.08 * p[SPECULAR]
    c0r = mix(s * mix(1.0, tr, spec_tint), p[BASE], metallic)
    c0g = mix(s * mix(1.0, tg, spec_tint), p[BASE + 1], metallic)
    c0b = mix(s * mix(1.0, tb, spec_tint), p[BASE + 2], metallic)
    r = g = b = 0.0
    if metallic < 1.0 and (lobe == LOBE_ALL or lobe == LOBE_DIFFUSE or lobe == LOBE_SHEEN):
        fd90 = 0.5 + 2.0 * roughness * l_dot_h * l_dot_h
        diffuse = mix(1.0, fd90, fl) * mix(1.0, fd90, fv)
        if p[SUBSURFACE] > 0.0:
            fss90 = roughness * l_dot_h * l_dot_h
            fss = mix(1.0, fss90, fl) * mix(1.0, fss90, fv)
            ss = 1.25 * (fss * (1.0 / (lz + vz) - 0.5) + 0.5)
            diffuse = mix(diffuse, ss, p[SUBSURFACE])
        if lobe == LOBE_SHEEN:
            diffuse = 0.0
        sheen = fh * p[SHEEN] if lobe != LOBE_DIFFUSE else 0.0
        w = 1.0 - metallic
        r += w * (INV_PI * diffuse * p[BASE] + sheen * mix(1.0, tr, p[SHEEN_TINT]))
        g += w * (INV_PI * diffuse * p[BASE + 1] + sheen * mix(1.0, tg, p[SHEEN_TINT]))
        b += w * (INV_PI * diffuse * p[BASE + 2] + sheen * mix(1.0, tb, p[SHEEN_TINT]))
    if lobe == LOBE_ALL or lobe == LOBE_SPECULAR:
        ax, ay = _alphas(p)
        ds = ggx_d(hx, hy, hz, ax, ay)
        if p[VARIANT] == V2012:
            ag = (0.5 + 0.5 * roughness) ** 2
            gs = _sg_isotropic(lz, ag) * _sg_isotropic(vz, ag)
        else:
            gs = _sga(lx, ly, lz, ax, ay) * _sga(vx, vy, vz, ax, ay)
        r += gs * ds * mix(c0r, 1.0, fh)
        g += gs * ds * mix(c0g, 1.0, fh)
        b += gs * ds * mix(c0b, 1.0, fh)
    if p[CLEARCOAT] > 0.0 and (lobe == LOBE_ALL or lobe == LOBE_CLEARCOAT):
        coat = 0.25 * p[CLEARCOAT] * _sg_isotropic(lz, 0.25) * _sg_isotropic(vz, 0.25) * mix(0.04, 1.0, fh) \
            * gtr1(hz, mix(0.1, 0.001, p[CLEARCOAT_GLOSS]))
        r += coat
        g += coat
        b += coat
    return r, g, b


@inline_kernel
def _schlick_mitsuba(r0, cos_i, eta):
    """Mitsuba's calc_schlick (outside): R0 + (1 - R0) weight, the weight taken on the transmitted side when eta < 1."""
    if eta > 1.0:
        return mix(schlick_weight(abs(cos_i)), 1.0, r0)
    cos_t = safe_sqrt(1.0 - (1.0 - cos_i * cos_i) / (eta * eta))
    return mix(schlick_weight(cos_t), 1.0, r0)


@kernel
def _evaluate_mitsuba(p, lobe, lx, ly, lz, vx, vy, vz):
    """Mitsuba 3's principled (no transmission) for V = si.wi, L = wo, divided by N.L."""
    hx, hy, hz, exists = half_vector(lx, ly, lz, vx, vy, vz)
    if not exists:
        return 0.0, 0.0, 0.0
    metallic, roughness = p[METALLIC], p[ROUGHNESS]
    eta = 2.0 / (1.0 - np.sqrt(0.08 * p[SPECULAR])) - 1.0
    v_dot_h = hx * vx + hy * vy + hz * vz
    l_dot_h = hx * lx + hy * ly + hz * lz
    tr, tg, tb = _tint(p, LUMINANCE_709)
    r = g = b = 0.0
    f_dielectric = fresnel_dielectric(v_dot_h, eta)
    if f_dielectric > 0.0 and (lobe == LOBE_ALL or lobe == LOBE_SPECULAR):
        ax, ay = _alphas(p)
        common = ggx_d(hx, hy, hz, ax, ay) * smith_g1(vx, vy, vz, v_dot_h, ax, ay) \
            * smith_g1(lx, ly, lz, l_dot_h, ax, ay) / (4.0 * vz * lz)
        spec_tint = p[SPECULAR_TINT]
        r0 = ((eta - 1.0) / (eta + 1.0)) ** 2
        plain = (1.0 - metallic) * (1.0 - spec_tint) * f_dielectric
        tinted = (1.0 - metallic) * spec_tint
        r += common * (plain + metallic * _schlick_mitsuba(p[BASE], v_dot_h, eta)
                       + tinted * _schlick_mitsuba(tr * r0, v_dot_h, eta))
        g += common * (plain + metallic * _schlick_mitsuba(p[BASE + 1], v_dot_h, eta)
                       + tinted * _schlick_mitsuba(tg * r0, v_dot_h, eta))
        b += common * (plain + metallic * _schlick_mitsuba(p[BASE + 2], v_dot_h, eta)
                       + tinted * _schlick_mitsuba(tb * r0, v_dot_h, eta))
    if p[CLEARCOAT] > 0.0 and (lobe == LOBE_ALL or lobe == LOBE_CLEARCOAT):
        alpha = 0.25
        coat = 0.25 * p[CLEARCOAT] * _schlick_mitsuba(0.04, v_dot_h, eta) \
            * gtr1(hz, mix(0.1, 0.001, p[CLEARCOAT_GLOSS])) \
            * _g1_clearcoat(vz, v_dot_h, alpha) * _g1_clearcoat(lz, l_dot_h, alpha)
        r += coat
        g += coat
        b += coat
    w = 1.0 - metallic
    if w > 0.0 and (lobe == LOBE_ALL or lobe == LOBE_DIFFUSE):
        fo, fi = schlick_weight(lz), schlick_weight(vz)
        diffuse = (1.0 - 0.5 * fi) * (1.0 - 0.5 * fo)
        rr = 2.0 * roughness * l_dot_h * l_dot_h
        diffuse += rr * (fo + fi + fo * fi * (rr - 1.0))
        if p[SUBSURFACE] > 0.0:
            fss = mix(1.0, 0.5 * rr, fo) * mix(1.0, 0.5 * rr, fi)
            diffuse = mix(diffuse, 1.25 * (fss * (1.0 / (lz + vz) - 0.5) + 0.5), p[SUBSURFACE])
        r += w * p[BASE] * INV_PI * diffuse
        g += w * p[BASE + 1] * INV_PI * diffuse
        b += w * p[BASE + 2] * INV_PI * diffuse
    if w > 0.0 and p[SHEEN] > 0.0 and (lobe == LOBE_ALL or lobe == LOBE_SHEEN):
        sheen = p[SHEEN] * w * schlick_weight(abs(l_dot_h))
        r += sheen * mix(1.0, tr, p[SHEEN_TINT])
        g += sheen * mix(1.0, tg, p[SHEEN_TINT])
        b += sheen * mix(1.0, tb, p[SHEEN_TINT])
    return r, g, b


@inline_kernel
def _g1_clearcoat(cos_w, w_dot_h, alpha):
    """Mitsuba's smith_ggx1 for the clearcoat: 2 / (1 + sqrt(1 + a^2 tan^2)), 1 at normal incidence."""
    if w_dot_h * cos_w <= 0.0:
        return 0.0
    if cos_w >= 1.0:
        return 1.0
    c2 = cos_w * cos_w
    return 2.0 / (1.0 + np.sqrt(1.0 + alpha * alpha * (1.0 - c2) / c2))
