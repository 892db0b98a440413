// The body of the physically based lanes (phong_lanes.h): physical_shade over one object's lanes, for
// every BRDF model but the mirror (Lambert, normalised Phong, Blinn-Phong, GGX, Disney), included by
// phong_reference.cpp and phong_clones.cpp only, like phong_body.h (whose stages up to the eye vector it
// shares).
//
// Each lane keeps physical_shade's operation order: two-sided flip, the tangent frame (Gram-Schmidt on
// the face's dp/du, else Duff et al.'s basis: both computed, one selected), V and each L in the frame,
// f(L, V) pi c N.L added where N.L > 0 and N.V > 0.  A degenerate face (no normal) gets N.L = N.V = 0,
// so no light adds to it: the ambient term only, as physical_shade's early return.  Every choice is a
// blend() into another array, and a value a division reads is chosen in an earlier loop (phong_body.h
// says why).  The powers of normalised Phong and Blinn-Phong are guarded_pow's, lane by lane.  GGX and
// Disney call the per-sample code itself per lane (ggx.h, disney_reference.h, disney_mitsuba.h: inline,
// their branches if-converted by GCC into selections) on a copy of the material row on the stack (a
// load from the row under a lane's condition would be a masked load, which GCC does not vectorise; from
// a local array it is an ordinary one).
#pragma once

#include <cmath>

#include "shading/disney_mitsuba.h"
#include "shading/disney_reference.h"
#include "shading/frame.h"
#include "shading/ggx.h"
#include "shading/models.h"
#include "shading/simd/phong_body.h"

namespace castline::shading::simd {
namespace {

struct FrameWork {
  alignas(64) double nx[tile_size], ny[tile_size], nz[tile_size];  // the normal, flipped towards the eye
  alignas(64) double tx[tile_size], ty[tile_size], tz[tile_size];  // the tangent guess, lighting space
  alignas(64) double ux[tile_size], uy[tile_size], uz[tile_size];  // Gram-Schmidt's X
  alignas(64) double divisor[tile_size], made[tile_size], sign[tile_size];
  alignas(64) double xx[tile_size], xy[tile_size], xz[tile_size];  // the frame's X
  alignas(64) double yx[tile_size], yy[tile_size], yz[tile_size];  // and Y
  alignas(64) double vx[tile_size], vy[tile_size], vz[tile_size];  // V in the frame
  alignas(64) double lx[tile_size], ly[tile_size], lz[tile_size];  // L in the frame
  alignas(64) double fr[tile_size], fg[tile_size], fb[tile_size];  // f(L, V)
  alignas(64) double base[tile_size], power[tile_size];
  alignas(64) double exists[tile_size];  // 1 where L + V has a half vector (half_vector)
};

constexpr int64_t lane_row_width = 16;  // the widest model's parameter row fits (parameters.ROW_WIDTH)

// The material row (the first lane_row_width columns, zeros past the row's end) on the stack.
struct LaneRow {
  alignas(64) double p[lane_row_width];
};

inline LaneRow lane_row(const PhongObject& o) {
  LaneRow row{};
  for (int64_t c = 0; c < lane_row_width && c < o.row_width; ++c) row.p[c] = o.material[c];
  return row;
}

// The normal flipped where it faces away from the eye; the face's tangent guess in the lighting space.
[[gnu::always_inline]] inline void lane_facing(const PhongObject& o, const ShadingMesh& mesh, const PhongLanes& in,
                                               const LaneWork& w, FrameWork& f, int64_t n) {
  CASTLINE_LANE_LOOP(k, n) {
    const bool away = w.ne[k] < 0.0;
    f.nx[k] = blend(away, -w.nx[k], w.nx[k]), f.ny[k] = blend(away, -w.ny[k], w.ny[k]);
    f.nz[k] = blend(away, -w.nz[k], w.nz[k]);
  }
  for (int64_t k = 0; k < n; ++k) {  // gathered: scalar
    const double* t = mesh.frames ? mesh.frames + 6 * in.face[k] : nullptr;
    f.tx[k] = t ? t[0] : 0.0, f.ty[k] = t ? t[1] : 0.0, f.tz[k] = t ? t[2] : 0.0;
  }
  if (o.in_world) return;
  const double* m = o.space_from_world;
  CASTLINE_LANE_LOOP(k, n) {  // affine4 at w = 0: the zero translation added
    const double x = f.tx[k], y = f.ty[k], z = f.tz[k];
    f.ux[k] = m[0] * x + m[1] * y + m[2] * z + 0.0;
    f.uy[k] = m[4] * x + m[5] * y + m[6] * z + 0.0;
    f.uz[k] = m[8] * x + m[9] * y + m[10] * z + 0.0;
  }
  CASTLINE_LANE_LOOP(k, n) f.tx[k] = f.ux[k], f.ty[k] = f.uy[k], f.tz[k] = f.uz[k];
}

// tangent_frame: Gram-Schmidt where the tangent keeps a length above tangent_min, else the basis of N.
[[gnu::always_inline]] inline void lane_frame(FrameWork& f, int64_t n) {
  CASTLINE_LANE_LOOP(k, n) {
    const double nx = f.nx[k], ny = f.ny[k], nz = f.nz[k];
    const double d = f.tx[k] * nx + f.ty[k] * ny + f.tz[k] * nz;
    const double ux = f.tx[k] - d * nx, uy = f.ty[k] - d * ny, uz = f.tz[k] - d * nz;
    const double length = std::sqrt(ux * ux + uy * uy + uz * uz);
    const bool made = length > tangent_min;
    f.ux[k] = ux, f.uy[k] = uy, f.uz[k] = uz;
    f.divisor[k] = blend(made, length, 1.0), f.made[k] = made ? 1.0 : 0.0;
    f.sign[k] = blend(nz >= 0.0, 1.0, -1.0);
  }
  lane_divide(f.ux, f.uy, f.uz, f.divisor, n);
  CASTLINE_LANE_LOOP(k, n) {
    const double nx = f.nx[k], ny = f.ny[k], nz = f.nz[k], sign = f.sign[k];
    const double a = -1.0 / (sign + nz);
    const double b = nx * ny * a;
    const double ux = f.ux[k], uy = f.uy[k], uz = f.uz[k];
    const bool made = f.made[k] != 0.0;
    f.xx[k] = blend(made, ux, 1.0 + sign * nx * nx * a), f.xy[k] = blend(made, uy, sign * b);
    f.xz[k] = blend(made, uz, -sign * nx);
    f.yx[k] = blend(made, ny * uz - nz * uy, b), f.yy[k] = blend(made, nz * ux - nx * uz, sign + ny * ny * a);
    f.yz[k] = blend(made, nx * uy - ny * ux, -ny);
  }
}

// V in the frame (physical.cpp's in_frame).
[[gnu::always_inline]] inline void lane_view(const LaneWork& w, FrameWork& f, int64_t n) {
  CASTLINE_LANE_LOOP(k, n) {
    const double ex = w.ex[k], ey = w.ey[k], ez = w.ez[k];
    f.vx[k] = ex * f.xx[k] + ey * f.xy[k] + ez * f.xz[k];
    f.vy[k] = ex * f.yx[k] + ey * f.yy[k] + ez * f.yz[k];
    f.vz[k] = ex * f.nx[k] + ey * f.ny[k] + ez * f.nz[k];
  }
}

// guarded_pow(base, e) of each lane into f.power.
[[gnu::always_inline]] inline void lane_guarded_pow(double e, FrameWork& f, int64_t n) {
  if (e == 0.0) {
    CASTLINE_LANE_LOOP(k, n) f.power[k] = 1.0;
    return;
  }
  if (e != std::floor(e) || e > math::max_squaring_exponent) {
    for (int64_t k = 0; k < n; ++k) f.power[k] = f.base[k] <= 0.0 ? 0.0 : std::pow(math::at_most(f.base[k], 1.0), e);
    return;
  }
  alignas(64) double x[tile_size];
  CASTLINE_LANE_LOOP(k, n) x[k] = math::at_most(f.base[k], 1.0), f.power[k] = 1.0;
  for (auto bits = static_cast<int64_t>(e); bits > 0; bits >>= 1) {
    if (bits & 1) CASTLINE_LANE_LOOP(k, n) f.power[k] *= x[k];
    CASTLINE_LANE_LOOP(k, n) x[k] *= x[k];
  }
  CASTLINE_LANE_LOOP(k, n) f.power[k] = blend(f.base[k] <= 0.0, 0.0, f.power[k]);
}

// The models whose lanes call the per-sample code itself.
enum class SharedBrdf { ggx, disney_reference, disney_mitsuba };

template <SharedBrdf B>
[[gnu::always_inline]] inline Rgb shared_value(const double* p, const Local& l, const Local& v) {
  if constexpr (B == SharedBrdf::ggx) return ggx_value(p, l, v);
  if constexpr (B == SharedBrdf::disney_reference) return disney_reference_value(p, lobe_all, l, v);
  if constexpr (B == SharedBrdf::disney_mitsuba) return disney_mitsuba_value(p, lobe_all, l, v);
}

// f(L, V) of each lane by model B's per-sample code.
template <SharedBrdf B>
[[gnu::always_inline]] inline void lane_values(const double* p, FrameWork& f, int64_t n) {
  CASTLINE_LANE_LOOP(k, n) {
    const Rgb c = shared_value<B>(p, Local{f.lx[k], f.ly[k], f.lz[k]}, Local{f.vx[k], f.vy[k], f.vz[k]});
    f.fr[k] = c.r, f.fg[k] = c.g, f.fb[k] = c.b;
  }
}

// Blinn-Phong (blinn_phong.cpp): kd / pi + ks C(n) (N.H)^n where H exists, kd / pi where it does not.
[[gnu::always_inline]] inline void lane_blinn_phong(const double* p, FrameWork& f, int64_t n) {
  using namespace blinn_phong_columns;
  CASTLINE_LANE_LOOP(k, n) {
    const HalfVector h = half_vector(Local{f.lx[k], f.ly[k], f.lz[k]}, Local{f.vx[k], f.vy[k], f.vz[k]});
    f.base[k] = h.z, f.exists[k] = h.exists ? 1.0 : 0.0;
  }
  lane_guarded_pow(p[exponent], f, n);
  const double c = blinn_phong_normalization(p[exponent], p[normalization] != 0.0);
  const double dr = p[kd] * inv_pi, dg = p[kd + 1] * inv_pi, db = p[kd + 2] * inv_pi;
  CASTLINE_LANE_LOOP(k, n) {
    const double lobe = blend(f.exists[k] != 0.0, c * f.power[k], 0.0);
    f.fr[k] = dr + p[ks] * lobe, f.fg[k] = dg + p[ks + 1] * lobe, f.fb[k] = db + p[ks + 2] * lobe;
  }
}

// f(L, V) of model M with parameter row p (on the stack: lane_row) into f.fr, fg, fb (lambert.cpp,
// phong.cpp, blinn_phong.cpp, ggx.h, disney.h).
template <int32_t M>
[[gnu::always_inline]] inline void lane_model(const double* p, FrameWork& f, int64_t n) {
  if constexpr (M == lambert) {
    using namespace lambert_columns;
    const double r = p[albedo] * inv_pi, g = p[albedo + 1] * inv_pi, b = p[albedo + 2] * inv_pi;
    CASTLINE_LANE_LOOP(k, n) f.fr[k] = r, f.fg[k] = g, f.fb[k] = b;
  } else if constexpr (M == blinn_phong) {
    lane_blinn_phong(p, f, n);
  } else if constexpr (M == ggx) {
    lane_values<SharedBrdf::ggx>(p, f, n);
  } else if constexpr (M == disney) {
    if (p[disney_columns::variant] == variant_mitsuba)  // disney_lobe's choice, once for the object
      lane_values<SharedBrdf::disney_mitsuba>(p, f, n);
    else
      lane_values<SharedBrdf::disney_reference>(p, f, n);
  } else {
    static_assert(M == phong);
    using namespace phong_columns;
    CASTLINE_LANE_LOOP(k, n) {  // R.V with R = 2 (N.L) N - L
      f.base[k] = 2.0 * f.lz[k] * f.vz[k] - (f.lx[k] * f.vx[k] + f.ly[k] * f.vy[k] + f.lz[k] * f.vz[k]);
    }
    lane_guarded_pow(p[exponent], f, n);
    const double scale = (p[exponent] + 2.0) * 0.5 * inv_pi;
    const double dr = p[kd] * inv_pi, dg = p[kd + 1] * inv_pi, db = p[kd + 2] * inv_pi;
    CASTLINE_LANE_LOOP(k, n) {
      const double lobe = scale * f.power[k];
      f.fr[k] = dr + p[ks] * lobe, f.fg[k] = dg + p[ks + 1] * lobe, f.fb[k] = db + p[ks + 2] * lobe;
    }
  }
}

// One light: L in the frame, f, and f pi c N.L added to the sums where N.L > 0 and N.V > 0 (in place, as
// lane_accumulate).
template <int32_t M>
[[gnu::always_inline]] inline void lane_light(const PhongObject& o, int64_t light, FrameWork& f, const LaneRow& row,
                                              LaneSums& s, int64_t n) {
  const double* d = o.light_dirs + 3 * light;
  const double* color = o.light_colors + 3 * light;
  CASTLINE_LANE_LOOP(k, n) {
    f.lz[k] = d[0] * f.nx[k] + d[1] * f.ny[k] + d[2] * f.nz[k];
    f.lx[k] = d[0] * f.xx[k] + d[1] * f.xy[k] + d[2] * f.xz[k];
    f.ly[k] = d[0] * f.yx[k] + d[1] * f.yy[k] + d[2] * f.yz[k];
  }
  lane_model<M>(row.p, f, n);
  CASTLINE_LANE_LOOP(k, n) {
    const double w = std::numbers::pi * f.lz[k];
    const bool on = both(f.lz[k] > 0.0, f.vz[k] > 0.0);
    s.sr[k] = blend(on, s.sr[k] + f.fr[k] * w * color[0], s.sr[k]);
    s.sg[k] = blend(on, s.sg[k] + f.fg[k] * w * color[1], s.sg[k]);
    s.sb[k] = blend(on, s.sb[k] + f.fb[k] * w * color[2], s.sb[k]);
  }
}

template <int32_t M>
[[gnu::always_inline]] inline void physical_body(const PhongObject& o, const ShadingMesh& mesh, const PhongLanes& in,
                                                 LaneColors& out) {
  const int64_t n = (in.count + lane_block - 1) / lane_block * lane_block;
  LaneWork w;
  FrameWork f;
  LaneSums sums;
  lane_gather(mesh, in, w, n);
  lane_normals(in, w, n);
  lane_space(o, in, w, n);
  lane_eye(o, in, w, n);
  lane_facing(o, mesh, in, w, f, n);
  lane_frame(f, n);
  lane_view(w, f, n);
  const LaneRow row = lane_row(o);
  const Rgb a = diffuse_albedo(M, row.p);
  const bool ambient = o.ambient != nullptr;
  const double r = ambient ? a.r * o.ambient[0] : 0.0, g = ambient ? a.g * o.ambient[1] : 0.0,
               b = ambient ? a.b * o.ambient[2] : 0.0;
  CASTLINE_LANE_LOOP(k, n) sums.sr[k] = r, sums.sg[k] = g, sums.sb[k] = b;
  for (int64_t light = 0; light < o.lights; ++light) lane_light<M>(o, light, f, row, sums, n);
  CASTLINE_LANE_LOOP(k, n) out.r[k] = sums.sr[k], out.g[k] = sums.sg[k], out.b[k] = sums.sb[k];
}

// Model M's lanes: the classic body (phong_body.h) or the BRDF one.
template <int32_t M>
[[gnu::always_inline]] inline void lanes_body(const PhongObject& o, const ShadingMesh& mesh, const PhongLanes& in,
                                              LaneColors& out) {
  if constexpr (M == classic)
    classic_phong_body(o, mesh, in, out);
  else
    physical_body<M>(o, mesh, in, out);
}

// A clone's table from its instantiation K<M> of each model with lanes (in model id order, models.h).
#define CASTLINE_LANE_KERNELS(K) \
  LaneKernels { {K<classic>, K<lambert>, K<phong>, K<blinn_phong>, K<ggx>, nullptr, K<disney>} }
static_assert(classic == 0 && lambert == 1 && phong == 2 && blinn_phong == 3 && ggx == 4 && mirror == 5 &&
              disney == 6 && model_count == 7);

#undef CASTLINE_LANE_LOOP

}  // namespace
}  // namespace castline::shading::simd
