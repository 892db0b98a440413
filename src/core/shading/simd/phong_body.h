// The one body of the classic Phong lanes (phong_lanes.h), included by phong_reference.cpp and
// phong_clones.cpp only: each compiles it its own way, so it has internal linkage (no copy of it is
// shared between the two files) and is always inlined into the function that instantiates it.
//
// Every stage is a loop over the lanes with no branch on a lane's value: both sides of a choice are
// computed and one is selected (masks), a selection comes before a division rather than after it and
// in an earlier loop (lane_divide says why), and the per-object values (matrices, lights, material) are loop constants.  Each lane keeps the per-sample
// path's operation order (shading_normal, surface_in_lighting_space, classic_shade), and the files are
// compiled with -ffp-contract=off and without fast math, so a lane's colour is the same double as the
// per-sample path's.  The power (R.E)^spec of an integer spec up to math::max_squaring_exponent is the
// same repeated squaring, one squaring per bit of spec for all lanes at once; any other spec calls
// std::pow per lane, as guarded_pow does.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "math/guards.h"
#include "shading/classic.h"
#include "shading/simd/phong_lanes.h"

namespace castline::shading::simd {
namespace {

constexpr int64_t lane_block = 8;  // the loops run whole blocks: 8 doubles, one AVX-512 vector

#define CASTLINE_LANE_LOOP(k, n) _Pragma("GCC ivdep") for (int64_t k = 0; k < (n); ++k)

struct LaneWork {
  alignas(64) double corner[3][3][tile_size];                      // the corners' normals (corner, axis, lane)
  alignas(64) double gx[tile_size], gy[tile_size], gz[tile_size];  // the face normal
  alignas(64) double nx[tile_size], ny[tile_size], nz[tile_size];  // the unit normal
  alignas(64) double qx[tile_size], qy[tile_size], qz[tile_size];  // the point, lighting space (moved)
  alignas(64) double ex[tile_size], ey[tile_size], ez[tile_size];  // the unit eye vector
  alignas(64) double ne[tile_size];                                // N.E
  alignas(64) double vx[tile_size], vy[tile_size], vz[tile_size];  // a vector before normalisation
  alignas(64) double divisor[tile_size];                           // its length, or 1
  alignas(64) double nl[tile_size], facing[tile_size], re[tile_size], power[tile_size];
};

struct LaneSums {
  alignas(64) double sr[tile_size], sg[tile_size], sb[tile_size];  // sum Le (R.E)^s
  alignas(64) double dr[tile_size], dg[tile_size], db[tile_size];  // sum Le (N.L)
};

inline bool both(bool a, bool b) { return a & b; }

// on ? a : b by the bits: GCC keeps this a blend (with a choice between two loads it may make the loads
// conditional, which SSE2 cannot vectorise).
inline double blend(bool on, double a, double b) {
  const uint64_t mask = -static_cast<uint64_t>(on);
  return std::bit_cast<double>((std::bit_cast<uint64_t>(a) & mask) | (std::bit_cast<uint64_t>(b) & ~mask));
}

// The lanes' corner normals and face normal, gathered (indexed loads: scalar code in every clone).
[[gnu::always_inline]] inline void lane_gather(const ShadingMesh& mesh, const PhongLanes& in, LaneWork& w, int64_t n) {
  for (int64_t k = 0; k < n; ++k) {
    const int32_t* c = mesh.corners(in.face[k]);
    for (int i = 0; i < 3; ++i) {
      const double* corner = mesh.normals + 3 * c[i];
      w.corner[i][0][k] = corner[0], w.corner[i][1][k] = corner[1], w.corner[i][2][k] = corner[2];
    }
    const double* g = mesh.face_normals + 3 * in.face[k];
    w.gx[k] = g[0], w.gy[k] = g[1], w.gz[k] = g[2];
  }
}

// Divide each lane's (x, y, z) by its divisor, in a loop of its own: the choices that made numerator and
// divisor are in memory, so GCC cannot fold a division into a choice (`c ? x / a : x / 1`), which it
// would not vectorise without masks under -ftrapping-math (the lanes do not rely on CMakeLists.txt's
// -fno-trapping-math).
[[gnu::always_inline]] inline void lane_divide(double* x, double* y, double* z, const double* divisor, int64_t n) {
  CASTLINE_LANE_LOOP(k, n) x[k] = x[k] / divisor[k], y[k] = y[k] / divisor[k], z[k] = z[k] / divisor[k];
}

// shading_normal: the interpolated vertex normal, unit; the face normal where the blend cancels (g / 1).
[[gnu::always_inline]] inline void lane_normals(const PhongLanes& in, LaneWork& w, int64_t n) {
  const auto &a = w.corner[0], &b = w.corner[1], &c = w.corner[2];
  CASTLINE_LANE_LOOP(k, n) {
    const double x = in.w0[k] * a[0][k] + in.w1[k] * b[0][k] + in.w2[k] * c[0][k];
    const double y = in.w0[k] * a[1][k] + in.w1[k] * b[1][k] + in.w2[k] * c[1][k];
    const double z = in.w0[k] * a[2][k] + in.w1[k] * b[2][k] + in.w2[k] * c[2][k];
    const double length = std::sqrt(x * x + y * y + z * z);
    const bool ok = length > normal_fallback;
    w.divisor[k] = ok ? length : 1.0;
    w.nx[k] = ok ? x : w.gx[k], w.ny[k] = ok ? y : w.gy[k], w.nz[k] = ok ? z : w.gz[k];
  }
  lane_divide(w.nx, w.ny, w.nz, w.divisor, n);
}

// safe_normalize(x, y, z, 0) of each lane of (vx, vy, vz) into (x, y, z), which may be the same arrays: zero
// where it has no length (0 / 1).  The lane's values are read into locals first, so every store is of a
// selection (`a[k] = c ? a[k] : 0` with a[k] read in place would be a conditional store to GCC, which it
// does not vectorise without masked stores).
[[gnu::always_inline]] inline void lane_unit(LaneWork& w, const double* vx, const double* vy, const double* vz,
                                             double* x, double* y, double* z, int64_t n) {
  CASTLINE_LANE_LOOP(k, n) {
    const double a = vx[k], b = vy[k], c = vz[k];
    const double length = std::sqrt(a * a + b * b + c * c);
    const bool ok = length > 0.0;
    w.divisor[k] = ok ? length : 1.0;
    x[k] = ok ? a : 0.0, y[k] = ok ? b : 0.0, z[k] = ok ? c : 0.0;
  }
  lane_divide(x, y, z, w.divisor, n);
}

// surface_in_lighting_space: the point and normal moved by the object's matrices (unless its lighting
// space is the world), the normal made unit (zero when it has no length).
[[gnu::always_inline]] inline void lane_space(const PhongObject& o, const PhongLanes& in, LaneWork& w, int64_t n) {
  if (o.in_world) {  // the point stays in (lane_eye reads in.px), the normal is made unit again in place
    lane_unit(w, w.nx, w.ny, w.nz, w.nx, w.ny, w.nz, n);
    return;
  }
  const double* m = o.space_from_world;
  const double* a = o.normal_matrix;
  const double t0 = 1.0 * m[3], t1 = 1.0 * m[7], t2 = 1.0 * m[11];  // affine4's w m[3] at w = 1
  CASTLINE_LANE_LOOP(k, n) {
    const double x = in.px[k], y = in.py[k], z = in.pz[k];
    w.qx[k] = m[0] * x + m[1] * y + m[2] * z + t0;
    w.qy[k] = m[4] * x + m[5] * y + m[6] * z + t1;
    w.qz[k] = m[8] * x + m[9] * y + m[10] * z + t2;
    const double nx = w.nx[k], ny = w.ny[k], nz = w.nz[k];
    w.vx[k] = a[0] * nx + a[1] * ny + a[2] * nz + 0.0;
    w.vy[k] = a[3] * nx + a[4] * ny + a[5] * nz + 0.0;
    w.vz[k] = a[6] * nx + a[7] * ny + a[8] * nz + 0.0;
  }
  lane_unit(w, w.vx, w.vy, w.vz, w.nx, w.ny, w.nz, n);
}

// The unit eye vector (the constant one, or towards the lane's eye point; zero on the eye) and N.E.
[[gnu::always_inline]] inline void lane_eye(const PhongObject& o, const PhongLanes& in, LaneWork& w, int64_t n) {
  if (o.constant_eye) {
    const double* d = o.eye_direction;
    CASTLINE_LANE_LOOP(k, n) w.ex[k] = d[0], w.ey[k] = d[1], w.ez[k] = d[2];
  } else {
    const double *qx = o.in_world ? in.px : w.qx, *qy = o.in_world ? in.py : w.qy, *qz = o.in_world ? in.pz : w.qz;
    CASTLINE_LANE_LOOP(k, n) w.vx[k] = in.ex[k] - qx[k], w.vy[k] = in.ey[k] - qy[k], w.vz[k] = in.ez[k] - qz[k];
    lane_unit(w, w.vx, w.vy, w.vz, w.ex, w.ey, w.ez, n);
  }
  CASTLINE_LANE_LOOP(k, n) w.ne[k] = w.nx[k] * w.ex[k] + w.ny[k] * w.ey[k] + w.nz[k] * w.ez[k];
}

// One light's N.L (flipped with N on the back), whether it shades (facing: 1), and R.E clamped to 1; the
// signed N.E goes through memory (re) for the reason lane_divide gives.
[[gnu::always_inline]] inline void lane_reflection(const double* l, LaneWork& w, int64_t n) {
  CASTLINE_LANE_LOOP(k, n) {
    const double nl = w.nx[k] * l[0] + w.ny[k] * l[1] + w.nz[k] * l[2];
    const double ne = w.ne[k];
    const bool front = both(nl > 0.0, ne > 0.0), back = both(nl < 0.0, ne < 0.0);
    w.nl[k] = back ? -nl : nl;
    w.re[k] = front ? ne : -ne;  // sign N.E with sign 1 or -1: exact
    w.facing[k] = (front | back) ? 1.0 : 0.0;
  }
  CASTLINE_LANE_LOOP(k, n) {
    const double re = 2.0 * w.nl[k] * w.re[k] - (l[0] * w.ex[k] + l[1] * w.ey[k] + l[2] * w.ez[k]);
    w.re[k] = math::at_most(re, 1.0);
  }
}

// (R.E)^spec where R.E > 0, else 0: guarded_pow's squaring for all lanes, or its std::pow per lane.
[[gnu::always_inline]] inline void lane_power(double spec, LaneWork& w, int64_t n) {
  if (spec != std::floor(spec) || spec > math::max_squaring_exponent) {
    for (int64_t k = 0; k < n; ++k) w.power[k] = w.re[k] > 0.0 ? std::pow(math::at_most(w.re[k], 1.0), spec) : 0.0;
    return;
  }
  alignas(64) double x[tile_size];
  CASTLINE_LANE_LOOP(k, n) x[k] = math::at_most(w.re[k], 1.0), w.power[k] = 1.0;
  for (auto e = static_cast<int64_t>(spec); e > 0; e >>= 1) {
    if (e & 1) CASTLINE_LANE_LOOP(k, n) w.power[k] *= x[k];
    CASTLINE_LANE_LOOP(k, n) x[k] *= x[k];
  }
  CASTLINE_LANE_LOOP(k, n) w.power[k] = blend(w.re[k] > 0.0, w.power[k], 0.0);
}

// The facing lanes add the light's colour times the power and times N.L to the sums, in place: every lane
// stores blend() of its sum with and without the light (a store of its bits, not a conditional store).
[[gnu::always_inline]] inline void lane_accumulate(const double* color, const LaneWork& w, LaneSums& s, int64_t n) {
  CASTLINE_LANE_LOOP(k, n) {
    const double p = w.power[k], d = w.nl[k];
    const bool on = w.facing[k] != 0.0;
    s.sr[k] = blend(on, s.sr[k] + color[0] * p, s.sr[k]), s.sg[k] = blend(on, s.sg[k] + color[1] * p, s.sg[k]);
    s.sb[k] = blend(on, s.sb[k] + color[2] * p, s.sb[k]), s.dr[k] = blend(on, s.dr[k] + color[0] * d, s.dr[k]);
    s.dg[k] = blend(on, s.dg[k] + color[1] * d, s.dg[k]), s.db[k] = blend(on, s.db[k] + color[2] * d, s.db[k]);
  }
}

// Ks sum + Kd sum (+ Ka La), clamped to [0, 1].
[[gnu::always_inline]] inline void lane_colors(const PhongObject& o, const LaneSums& s, LaneColors& out, int64_t n) {
  using namespace classic_columns;
  const double* mat = o.material;
  const bool ambient = o.ambient != nullptr;
  const double ar = ambient ? mat[ka] * o.ambient[0] : 0.0, ag = ambient ? mat[ka + 1] * o.ambient[1] : 0.0,
               ab = ambient ? mat[ka + 2] * o.ambient[2] : 0.0;
  CASTLINE_LANE_LOOP(k, n) {
    const double r = mat[ks] * s.sr[k] + mat[kd] * s.dr[k];
    const double g = mat[ks + 1] * s.sg[k] + mat[kd + 1] * s.dg[k];
    const double b = mat[ks + 2] * s.sb[k] + mat[kd + 2] * s.db[k];
    const double ra = r + ar, ga = g + ag, ba = b + ab;
    out.r[k] = math::at_most(math::at_least(ambient ? ra : r, 0.0), 1.0);
    out.g[k] = math::at_most(math::at_least(ambient ? ga : g, 0.0), 1.0);
    out.b[k] = math::at_most(math::at_least(ambient ? ba : b, 0.0), 1.0);
  }
}

[[gnu::always_inline]] inline void classic_phong_body(const PhongObject& o, const ShadingMesh& mesh,
                                                      const PhongLanes& in, LaneColors& out) {
  const int64_t n = (in.count + lane_block - 1) / lane_block * lane_block;
  LaneWork w;
  LaneSums sums;
  lane_gather(mesh, in, w, n);
  lane_normals(in, w, n);
  lane_space(o, in, w, n);
  lane_eye(o, in, w, n);
  CASTLINE_LANE_LOOP(k, n) sums.sr[k] = sums.sg[k] = sums.sb[k] = sums.dr[k] = sums.dg[k] = sums.db[k] = 0.0;
  for (int64_t light = 0; light < o.lights; ++light) {
    lane_reflection(o.light_dirs + 3 * light, w, n);
    lane_power(o.material[classic_columns::spec], w, n);
    lane_accumulate(o.light_colors + 3 * light, w, sums, n);
  }
  lane_colors(o, sums, out, n);
}

}  // namespace
}  // namespace castline::shading::simd
