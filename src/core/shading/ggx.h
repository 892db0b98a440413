// GGX conductor (Mitsuba's roughconductor, ggx): f = F(V.H) D(H) G1(L) G1(V) / (4 N.L N.V), cosine not included.
//
// F the exact conductor Fresnel of eta + i k per channel, D the GGX distribution of alpha, G1 Smith's masking.
// Inline and branch-free enough to be if-converted: the per-sample ggx_evaluate and the vectorised lanes
// (simd/physical_body.h) both call ggx_value, so both compute the same doubles.
#pragma once

#include "math/guards.h"
#include "shading/models.h"

namespace castline::shading {

[[gnu::always_inline]] inline Rgb ggx_value(const double* p, const Local& l, const Local& v) {
  using namespace ggx_columns;
  const HalfVector h = half_vector(l, v);
  if (!h.exists) return {0.0, 0.0, 0.0};
  const double a = p[alpha];
  const double d = ggx_d(h.x, h.y, h.z, a, a);
  const double h_dot_v = math::at_most(h.x * v.x + h.y * v.y + h.z * v.z, 1.0);  // = H.L >= 0 for a reflection pair
  const double g =
      smith_g1(l.x, l.y, l.z, h.x * l.x + h.y * l.y + h.z * l.z, a, a) * smith_g1(v.x, v.y, v.z, h_dot_v, a, a);
  const double common = d * g / (4.0 * l.z * v.z);
  return {common * fresnel_conductor(h_dot_v, p[eta], p[k]), common * fresnel_conductor(h_dot_v, p[eta + 1], p[k + 1]),
          common * fresnel_conductor(h_dot_v, p[eta + 2], p[k + 2])};
}

}  // namespace castline::shading
