// The Disney BRDF's "mitsuba" variant: Mitsuba 3's principled (no transmission) for V = si.wi, L = wo,
// divided by N.L so that, like the others, it excludes the cosine.
//
// The exact dielectric Fresnel of the index that `specular` maps to, Rec.709 luminance for tints, the
// clearcoat without 1 / (4 N.L N.V), no specular lobe at specular = 0.
//
// Inline, so that the per-sample disney_mitsuba_lobe (disney_mitsuba.cpp) and the vectorised lanes
// (simd/physical_body.h) call the same code and compute the same doubles.
#pragma once

#include "math/guards.h"
#include "shading/disney.h"

namespace castline::shading {
namespace disney_mitsuba_parts {

using namespace disney_columns;

inline constexpr double luminance_709[3] = {0.212671, 0.715160, 0.072169};

[[gnu::always_inline]] inline bool wants(int64_t lobe, int64_t a) { return lobe == lobe_all || lobe == a; }

// Mitsuba's calc_schlick (outside): R0 + (1 - R0) weight, the weight on the transmitted side when eta < 1.
[[gnu::always_inline]] inline double schlick_mitsuba(double r0, double cos_i, double eta) {
  if (eta > 1.0) return mix(schlick_weight(std::fabs(cos_i)), 1.0, r0);
  const double cos_t = math::safe_sqrt(1.0 - (1.0 - cos_i * cos_i) / (eta * eta));
  return mix(schlick_weight(cos_t), 1.0, r0);
}

// Mitsuba's smith_ggx1 for the clearcoat: 2 / (1 + sqrt(1 + a^2 tan^2)), 1 at normal incidence.
[[gnu::always_inline]] inline double g1_clearcoat(double cos_w, double w_dot_h, double alpha) {
  if (w_dot_h * cos_w <= 0.0) return 0.0;
  if (cos_w >= 1.0) return 1.0;
  const double c2 = cos_w * cos_w;
  return 2.0 / (1.0 + std::sqrt(1.0 + alpha * alpha * (1.0 - c2) / c2));
}

struct Angles {
  HalfVector h;
  double v_dot_h, l_dot_h, eta;
};

[[gnu::always_inline]] inline void add_specular(const double* p, const Local& l, const Local& v, const Angles& a,
                                              double f_dielectric, const Rgb& tint, Rgb& c) {
  const double metallic_ = p[metallic], eta = a.eta, v_dot_h = a.v_dot_h;
  const Alphas al = disney_alphas(p);
  const double common = ggx_d(a.h.x, a.h.y, a.h.z, al.x, al.y) * smith_g1(v.x, v.y, v.z, v_dot_h, al.x, al.y) *
                        smith_g1(l.x, l.y, l.z, a.l_dot_h, al.x, al.y) / (4.0 * v.z * l.z);
  const double spec_tint = p[specular_tint];
  const double r0 = math::power<2>((eta - 1.0) / (eta + 1.0));
  const double plain = (1.0 - metallic_) * (1.0 - spec_tint) * f_dielectric;
  const double tinted = (1.0 - metallic_) * spec_tint;
  c.r += common * (plain + metallic_ * schlick_mitsuba(p[base], v_dot_h, eta) +
                   tinted * schlick_mitsuba(tint.r * r0, v_dot_h, eta));
  c.g += common * (plain + metallic_ * schlick_mitsuba(p[base + 1], v_dot_h, eta) +
                   tinted * schlick_mitsuba(tint.g * r0, v_dot_h, eta));
  c.b += common * (plain + metallic_ * schlick_mitsuba(p[base + 2], v_dot_h, eta) +
                   tinted * schlick_mitsuba(tint.b * r0, v_dot_h, eta));
}

[[gnu::always_inline]] inline void add_clearcoat(const double* p, const Local& l, const Local& v, const Angles& a,
                                               Rgb& c) {
  const double alpha = 0.25;
  const double coat = 0.25 * p[clearcoat] * schlick_mitsuba(0.04, a.v_dot_h, a.eta) *
                      gtr1(a.h.z, mix(0.1, 0.001, p[clearcoat_gloss])) * g1_clearcoat(v.z, a.v_dot_h, alpha) *
                      g1_clearcoat(l.z, a.l_dot_h, alpha);
  c.r += coat;
  c.g += coat;
  c.b += coat;
}

[[gnu::always_inline]] inline void add_diffuse(const double* p, const Local& l, const Local& v, const Angles& a,
                                             double w, Rgb& c) {
  const double fo = schlick_weight(l.z), fi = schlick_weight(v.z);
  double diffuse = (1.0 - 0.5 * fi) * (1.0 - 0.5 * fo);
  const double rr = 2.0 * p[roughness] * a.l_dot_h * a.l_dot_h;
  diffuse += rr * (fo + fi + fo * fi * (rr - 1.0));
  if (p[subsurface] > 0.0) {
    const double fss = mix(1.0, 0.5 * rr, fo) * mix(1.0, 0.5 * rr, fi);
    diffuse = mix(diffuse, 1.25 * (fss * (1.0 / (l.z + v.z) - 0.5) + 0.5), p[subsurface]);
  }
  c.r += w * p[base] * inv_pi * diffuse;
  c.g += w * p[base + 1] * inv_pi * diffuse;
  c.b += w * p[base + 2] * inv_pi * diffuse;
}

[[gnu::always_inline]] inline void add_sheen(const double* p, const Angles& a, double w, const Rgb& tint, Rgb& c) {
  const double sheen_ = p[sheen] * w * schlick_weight(std::fabs(a.l_dot_h));
  c.r += sheen_ * mix(1.0, tint.r, p[sheen_tint]);
  c.g += sheen_ * mix(1.0, tint.g, p[sheen_tint]);
  c.b += sheen_ * mix(1.0, tint.b, p[sheen_tint]);
}

}  // namespace disney_mitsuba_parts

[[gnu::always_inline]] inline Rgb disney_mitsuba_value(const double* p, int64_t lobe, const Local& l, const Local& v) {
  using namespace disney_mitsuba_parts;
  const HalfVector h = half_vector(l, v);
  if (!h.exists) return {0.0, 0.0, 0.0};
  const double eta = 2.0 / (1.0 - std::sqrt(0.08 * p[specular])) - 1.0;
  const Angles a{h, h.x * v.x + h.y * v.y + h.z * v.z, h.x * l.x + h.y * l.y + h.z * l.z, eta};
  const Rgb tint = disney_tint(p, luminance_709[0], luminance_709[1], luminance_709[2]);
  Rgb c{0.0, 0.0, 0.0};
  const double f_dielectric = fresnel_dielectric(a.v_dot_h, eta);
  if (f_dielectric > 0.0 && wants(lobe, lobe_specular)) add_specular(p, l, v, a, f_dielectric, tint, c);
  if (p[clearcoat] > 0.0 && wants(lobe, lobe_clearcoat)) add_clearcoat(p, l, v, a, c);
  const double w = 1.0 - p[metallic];
  if (w > 0.0 && wants(lobe, lobe_diffuse)) add_diffuse(p, l, v, a, w, c);
  if (w > 0.0 && p[sheen] > 0.0 && wants(lobe, lobe_sheen)) add_sheen(p, a, w, tint, c);
  return c;
}

}  // namespace castline::shading
