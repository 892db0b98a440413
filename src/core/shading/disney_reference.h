// The Disney BRDF's 2014 and 2012 variants (the reference shader disney.brdf).
//
// F_D90 and F_ss90 use theta_d = angle(L, H); the specular D is the anisotropic GTR2 that integrates to
// 1; G is the 2014 SGa(w) = 1 / (N.w + sqrt((w.X ax)^2 + (w.Y ay)^2 + (N.w)^2)), or in 2012 the
// isotropic G of alpha_g = (0.5 + 0.5 r)^2; the clearcoat (weight 0.25) uses N.H in its GTR1.
//
// Inline, so that the per-sample disney_reference_lobe (disney_reference.cpp) and the vectorised lanes
// (simd/physical_body.h) call the same code and compute the same doubles.
#pragma once

#include "math/guards.h"
#include "shading/disney.h"

namespace castline::shading {
namespace disney_reference_parts {

using namespace disney_columns;

inline constexpr double luminance_reference[3] = {0.3, 0.6, 0.1};

// The 2014 anisotropic smithG.
[[gnu::always_inline]] inline double sga(const Local& w, double ax, double ay) {
  return 1.0 / (w.z + std::sqrt(math::power<2>(w.x * ax) + math::power<2>(w.y * ay) + w.z * w.z));
}

[[gnu::always_inline]] inline bool wants(int64_t lobe, int64_t a) { return lobe == lobe_all || lobe == a; }

// The retro-reflective diffuse (with the subsurface blend) and the sheen, times (1 - metallic): adds to c.
[[gnu::always_inline]] inline void add_diffuse_and_sheen(const double* p, int64_t lobe, const Local& l, const Local& v,
                                                       const HalfVector& h, double fl, double fv, double fh,
                                                       const Rgb& tint, Rgb& c) {
  const double metallic_ = p[metallic], roughness_ = p[roughness];
  const double l_dot_h = h.x * l.x + h.y * l.y + h.z * l.z;  // cos theta_d
  const double fd90 = 0.5 + 2.0 * roughness_ * l_dot_h * l_dot_h;
  double diffuse = mix(1.0, fd90, fl) * mix(1.0, fd90, fv);
  if (p[subsurface] > 0.0) {
    const double fss90 = roughness_ * l_dot_h * l_dot_h;
    const double fss = mix(1.0, fss90, fl) * mix(1.0, fss90, fv);
    const double ss = 1.25 * (fss * (1.0 / (l.z + v.z) - 0.5) + 0.5);
    diffuse = mix(diffuse, ss, p[subsurface]);
  }
  if (lobe == lobe_sheen) diffuse = 0.0;
  const double sheen_ = lobe != lobe_diffuse ? fh * p[sheen] : 0.0;
  const double w = 1.0 - metallic_;
  c.r += w * (inv_pi * diffuse * p[base] + sheen_ * mix(1.0, tint.r, p[sheen_tint]));
  c.g += w * (inv_pi * diffuse * p[base + 1] + sheen_ * mix(1.0, tint.g, p[sheen_tint]));
  c.b += w * (inv_pi * diffuse * p[base + 2] + sheen_ * mix(1.0, tint.b, p[sheen_tint]));
}

}  // namespace disney_reference_parts

[[gnu::always_inline]] inline Rgb disney_reference_value(const double* p, int64_t lobe, const Local& l,
                                                          const Local& v) {
  using namespace disney_reference_parts;
  const HalfVector h = half_vector(l, v);
  if (!h.exists) return {0.0, 0.0, 0.0};
  const double l_dot_h = h.x * l.x + h.y * l.y + h.z * l.z;
  const double fl = schlick_weight(l.z), fv = schlick_weight(v.z), fh = schlick_weight(l_dot_h);
  const double metallic_ = p[metallic], roughness_ = p[roughness];
  const Rgb tint = disney_tint(p, luminance_reference[0], luminance_reference[1], luminance_reference[2]);
  const double spec_tint = p[specular_tint];
  const double s = 0.08 * p[specular];
  const double c0r = mix(s * mix(1.0, tint.r, spec_tint), p[base], metallic_);
  const double c0g = mix(s * mix(1.0, tint.g, spec_tint), p[base + 1], metallic_);
  const double c0b = mix(s * mix(1.0, tint.b, spec_tint), p[base + 2], metallic_);
  Rgb c{0.0, 0.0, 0.0};
  if (metallic_ < 1.0 && (lobe == lobe_all || lobe == lobe_diffuse || lobe == lobe_sheen))
    add_diffuse_and_sheen(p, lobe, l, v, h, fl, fv, fh, tint, c);
  if (wants(lobe, lobe_specular)) {
    const Alphas a = disney_alphas(p);
    const double ds = ggx_d(h.x, h.y, h.z, a.x, a.y);
    double gs;
    if (p[variant] == variant_2012) {
      const double ag = math::power<2>(0.5 + 0.5 * roughness_);
      gs = sg_isotropic(l.z, ag) * sg_isotropic(v.z, ag);
    } else {
      gs = sga(l, a.x, a.y) * sga(v, a.x, a.y);
    }
    c.r += gs * ds * mix(c0r, 1.0, fh);
    c.g += gs * ds * mix(c0g, 1.0, fh);
    c.b += gs * ds * mix(c0b, 1.0, fh);
  }
  if (p[clearcoat] > 0.0 && wants(lobe, lobe_clearcoat)) {
    const double coat = 0.25 * p[clearcoat] * sg_isotropic(l.z, 0.25) * sg_isotropic(v.z, 0.25) * mix(0.04, 1.0, fh) *
                        gtr1(h.z, mix(0.1, 0.001, p[clearcoat_gloss]));
    c.r += coat;
    c.g += coat;
    c.b += coat;
  }
  return c;
}

}  // namespace castline::shading
