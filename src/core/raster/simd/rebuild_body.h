// The one body of the sample rebuild (kernels.h; the arithmetic of the per-sample rebuild it replaced),
// included by rebuild_reference.cpp and rebuild_clones.cpp only: each compiles it its own way, so it has
// internal linkage and is always inlined into the function that instantiates it.
//
// A row of samples goes through in runs: the samples in a row that show the same triangle (at most a
// block of lanes).  The run's triangle is loaded once (corners, 1/w, a clipped piece's corners in its
// source face, the source face's world corners, its object and primitive), the samples' screen points
// laid out as lanes, then the weights, the clipped blend and the world point in one loop over the
// lanes, with no branch on a lane's value (a flat sample's weights and the clamp are selections).
// Every lane keeps the per-sample order of operations under -ffp-contract=off, so its doubles are the
// scalar code's, bit for bit.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/rebuild.h"

namespace castline::raster::simd {
namespace {

constexpr int rebuild_block = 64;  // the longest run: lanes on the stack

#define CASTLINE_REBUILD_LOOP(k, n) _Pragma("GCC ivdep") for (int k = 0; k < (n); ++k)

// The triangle of a run.
struct RunTriangle {
  double x0, y0, x1, y1, x2, y2;  // screen corners
  double w0, w1, w2;              // their 1 / w
  bool clipped;                   // a clipped piece: its weights blend q's rows into the source face
  double q[9];                    // clip_bary's row (corner, source corner)
  double p[9];                    // the source face's world corners (corner, axis)
  int32_t object, prim;
};

inline RunTriangle run_triangle(int64_t t, const DrawnTriangles& tris, const SourceFaces& world) {
  RunTriangle r;
  const double* c = tris.xy + 6 * t;
  r.x0 = c[0], r.y0 = c[1], r.x1 = c[2], r.y1 = c[3], r.x2 = c[4], r.y2 = c[5];
  const double* inv_w = tris.inv_w + 3 * t;
  r.w0 = inv_w[0], r.w1 = inv_w[1], r.w2 = inv_w[2];
  const int64_t slot = tris.clip_slot[t];
  r.clipped = slot >= 0;
  for (int k = 0; k < 9; ++k) r.q[k] = r.clipped ? tris.clip_bary[9 * slot + k] : 0.0;
  const int64_t f = tris.face[t];
  for (int corner = 0; corner < 3; ++corner) {
    const double* p = world.positions + 3 * world.faces[3 * f + corner];
    for (int axis = 0; axis < 3; ++axis) r.p[3 * corner + axis] = p[axis];
  }
  r.object = world.face_object[f];
  r.prim = static_cast<int32_t>(f - world.face_offset[r.object]);
  return r;
}

// The run's lanes: each sample's screen point in, its barycentrics and world point out.
struct RunLanes {
  alignas(64) double px[rebuild_block], py[rebuild_block];
  alignas(64) double b0[rebuild_block], b1[rebuild_block], b2[rebuild_block];
  alignas(64) double wx[rebuild_block], wy[rebuild_block], wz[rebuild_block];
};

inline double clamp01(double v) { return std::min(std::max(v, 0.0), 1.0); }

// The perspective-correct weights of the corners (clamped to [0, 1], renormalised; equal where rounding
// at the sample cancelled a sliver's area), blended into the source face when clipped, and the world
// point: lane by lane, in the per-sample order.
template <bool Clipped>
[[gnu::always_inline]] inline void run_lanes(const RunTriangle& r, RunLanes& in, int count) {
  CASTLINE_REBUILD_LOOP(l, count) {
    const double xa = r.x0 - in.px[l], ya = r.y0 - in.py[l];
    const double xb = r.x1 - in.px[l], yb = r.y1 - in.py[l];
    const double xc = r.x2 - in.px[l], yc = r.y2 - in.py[l];
    double e0 = xb * yc - yb * xc, e1 = xc * ya - yc * xa, e2 = xa * yb - ya * xb;
    double area = e0 + e1 + e2;
    const bool flat = !(area != 0.0);
    e0 = flat ? 1.0 : e0, e1 = flat ? 1.0 : e1, e2 = flat ? 1.0 : e2, area = flat ? 1.0 : area;
    const double l0 = clamp01(e0 / area) * r.w0;
    const double l1 = clamp01(e1 / area) * r.w1;
    const double l2 = clamp01(e2 / area) * r.w2;
    const double inv_total = 1.0 / (l0 + l1 + l2);
    double b0 = l0 * inv_total, b1 = l1 * inv_total, b2 = l2 * inv_total;
    if constexpr (Clipped) {
      const double s0 = b0 * r.q[0] + b1 * r.q[3] + b2 * r.q[6];
      const double s1 = b0 * r.q[1] + b1 * r.q[4] + b2 * r.q[7];
      const double s2 = b0 * r.q[2] + b1 * r.q[5] + b2 * r.q[8];
      b0 = s0, b1 = s1, b2 = s2;
    }
    in.b0[l] = b0, in.b1[l] = b1, in.b2[l] = b2;
    in.wx[l] = b0 * r.p[0] + b1 * r.p[3] + b2 * r.p[6];
    in.wy[l] = b0 * r.p[1] + b1 * r.p[4] + b2 * r.p[7];
    in.wz[l] = b0 * r.p[2] + b1 * r.p[5] + b2 * r.p[8];
  }
}

// The samples n .. n + count - 1 (one row) show nothing.
inline void write_misses(int64_t n, int count, const SurfaceRows& rows) {
  std::fill_n(rows.object_id + n, count, -1);
  std::fill_n(rows.prim_id + n, count, -1);
  std::fill_n(rows.bary + 3 * n, 3 * count, 0.0);
  std::fill_n(rows.world_position + 3 * n, 3 * count, 0.0);
}

// The run's lanes into the rows (one row per sample: n .. n + count - 1).
inline void write_run(int64_t n, int count, const RunTriangle& r, const RunLanes& in, const SurfaceRows& rows) {
  std::fill_n(rows.object_id + n, count, r.object);
  std::fill_n(rows.prim_id + n, count, r.prim);
  double* bary = rows.bary + 3 * n;
  double* point = rows.world_position + 3 * n;
  for (int l = 0; l < count; ++l) {
    bary[3 * l] = in.b0[l], bary[3 * l + 1] = in.b1[l], bary[3 * l + 2] = in.b2[l];
    point[3 * l] = in.wx[l], point[3 * l + 1] = in.wy[l], point[3 * l + 2] = in.wz[l];
  }
}

// The screen points of samples s of pixels (i0 .. i0 + count - 1, j) into the lanes (a fixed pattern's
// column as i0 + l: the same exact double, in a loop the compiler vectorises).
inline void screen_points(const sampling::PatternArguments& pattern, int64_t s, int64_t i0, int64_t j, int64_t width,
                          int count, RunLanes& in) {
  if (pattern.jittered()) {
    for (int l = 0; l < count; ++l) {
      const sampling::Offset o = sampling::sample_offset(pattern, s, i0 + l, j, width);
      in.px[l] = static_cast<double>(i0 + l) + o.x, in.py[l] = static_cast<double>(j) + o.y;
    }
    return;
  }
  const sampling::Offset o = sampling::sample_offset(pattern, s, i0, j, width);
  const double first = static_cast<double>(i0), y = static_cast<double>(j) + o.y;
  CASTLINE_REBUILD_LOOP(l, count) in.px[l] = first + static_cast<double>(l) + o.x, in.py[l] = y;
}

// Row r = (s, j): each run of samples that show one triangle (at most rebuild_block long).
[[gnu::always_inline]] inline void rebuild_row(int64_t r, const IdBuffer& ids, const DrawnTriangles& tris,
                                               const SourceFaces& world, const sampling::PatternArguments& pattern,
                                               const SurfaceRows& rows, RunLanes& in) {
  const int64_t s = ids.sample0 + r / ids.height, j = ids.row0 + r % ids.height, row = r * ids.width;
  for (int64_t i0 = 0; i0 < ids.width;) {
    const int32_t t = ids.tri[row + i0];
    const int64_t end = std::min<int64_t>(ids.width, i0 + rebuild_block);
    int64_t i1 = i0 + 1;
    while (i1 < end && ids.tri[row + i1] == t) ++i1;
    const int count = static_cast<int>(i1 - i0);
    if (t < 0) {
      write_misses(row + i0, count, rows);
    } else {
      screen_points(pattern, s, i0, j, ids.width, count, in);
      const RunTriangle triangle = run_triangle(t, tris, world);
      if (triangle.clipped)
        run_lanes<true>(triangle, in, count);
      else
        run_lanes<false>(triangle, in, count);
      write_run(row + i0, count, triangle, in, rows);
    }
    i0 = i1;
  }
}

// The body: rows lo .. hi - 1 of the (k height) sample rows.
[[gnu::always_inline]] inline void rebuild_body(int64_t lo, int64_t hi, const IdBuffer& ids,
                                                const DrawnTriangles& tris, const SourceFaces& world,
                                                const sampling::PatternArguments& pattern,
                                                const SurfaceRows& rows) {
  RunLanes in;
  for (int64_t r = lo; r < hi; ++r) rebuild_row(r, ids, tris, world, pattern, rows, in);
}

}  // namespace
}  // namespace castline::raster::simd
