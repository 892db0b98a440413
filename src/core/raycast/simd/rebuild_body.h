// The one body of the hit rebuild (kernels.h): Moller-Trumbore in float64 on the world corners, then the
// far-plane test, a batch at a time.  The corners are gathered lane by lane, the arithmetic runs over all
// lanes at once (branch-free, so it vectorises; each lane's operations and their order are the scalar
// ones), the few lanes whose weights sum past 1 are scaled in a pass of their own, and the rows are
// written lane by lane.  Included by reference.cpp and batch_clones.cpp only: each compiles it its own
// way, so it has internal linkage, and its lane loops (refine, place) are always inlined into the function
// that instantiates it; the lane-by-lane gathers and writes may stay calls.
#pragma once

#include <algorithm>
#include <cmath>

#include "raycast/hits.h"

namespace castline::raycast::simd {
namespace {

// Python's max(x, 0.0), as the numba kernel computed it: x unless 0 is greater (NaN stays NaN).
[[gnu::always_inline]] inline double at_least_zero(double x) { return 0.0 > x ? 0.0 : x; }

// Each lane's hit face's world corners a, b, c and Embree's float32 (u, v); zeros for a miss.
struct Corners {
  double a[3][RAY_BATCH], b[3][RAY_BATCH], c[3][RAY_BATCH];
  double u[RAY_BATCH], v[RAY_BATCH];
};

inline void gather_corners(int64_t m, const embree::FirstHit* hits, const WorldView& world, Corners& k) {
  for (int64_t l = 0; l < m; ++l) {
    if (hits[l].geom_id < 0) {  // a miss: nothing to read (the world may have no faces at all)
      for (int i = 0; i < 3; ++i) k.a[i][l] = k.b[i][l] = k.c[i][l] = 0.0;
      k.u[l] = k.v[l] = 0.0;
      continue;
    }
    const int64_t f = world.face_offset[hits[l].geom_id] + hits[l].prim_id;
    const double* a = world.positions + 3 * world.faces[3 * f];
    const double* b = world.positions + 3 * world.faces[3 * f + 1];
    const double* c = world.positions + 3 * world.faces[3 * f + 2];
    for (int i = 0; i < 3; ++i) k.a[i][l] = a[i], k.b[i][l] = b[i], k.c[i][l] = c[i];
    k.u[l] = hits[l].u, k.v[l] = hits[l].v;
  }
}

// What each lane rebuilds: barycentrics b0, b1, b2 of the float64 ray, the world point p, the screen depth.
struct Rebuilt {
  double b0[RAY_BATCH], b1[RAY_BATCH], b2[RAY_BATCH], p[3][RAY_BATCH], zs[RAY_BATCH];
  double weight_sum[RAY_BATCH];  // r1 + r2 of the float64 ray's weights (1 where Embree's u, v stand)
};

// The float64 ray's barycentrics on its face, for Embree's float32 (u, v) of the same hit.
//
// Embree sees float32 corners relative to the camera and returns float32 u, v: far away through a
// narrow view that is half a pixel (castline stress: fov-1e-3, huge-1e7px).  Clamped to the face;
// Embree's values stand where the ray is parallel to it (det 0, or a sum inf or nan).  Edges are
// differences of world corners, only the corner-to-origin vector goes through `frame`.
[[gnu::always_inline]] inline void refine(int64_t m, const RayBatch& r, const double frame[3], const Corners& k,
                                          Rebuilt& out) {
  const double fx = frame[0], fy = frame[1], fz = frame[2];
  for (int64_t l = 0; l < m; ++l) {
    const double e1x = k.b[0][l] - k.a[0][l], e1y = k.b[1][l] - k.a[1][l], e1z = k.b[2][l] - k.a[2][l];
    const double e2x = k.c[0][l] - k.a[0][l], e2y = k.c[1][l] - k.a[1][l], e2z = k.c[2][l] - k.a[2][l];
    const double dx = r.d[0][l], dy = r.d[1][l], dz = r.d[2][l];
    const double px = dy * e2z - dz * e2y, py = dz * e2x - dx * e2z, pz = dx * e2y - dy * e2x;
    const double det = e1x * px + e1y * py + e1z * pz;
    const double inverse = 1.0 / det;
    // corner 0 to the origin
    const double sx = r.o[0][l] - (k.a[0][l] - fx), sy = r.o[1][l] - (k.a[1][l] - fy), sz = r.o[2][l] - (k.a[2][l] - fz);
    const double qx = sy * e1z - sz * e1y, qy = sz * e1x - sx * e1z, qz = sx * e1y - sy * e1x;
    const double r1 = at_least_zero((sx * px + sy * py + sz * pz) * inverse);
    const double r2 = at_least_zero((dx * qx + dy * qy + dz * qz) * inverse);
    const double total = r1 + r2;
    const bool embree = (det == 0.0) | !(total <= 1e300);
    out.b1[l] = embree ? k.u[l] : r1;
    out.b2[l] = embree ? k.v[l] : r2;
    out.weight_sum[l] = embree ? 1.0 : total;
  }
  // a float64 ray crossing the plane just outside the face (r1 + r2 > 1): its weights scaled back onto the edge
  for (int64_t l = 0; l < m; ++l)
    if (out.weight_sum[l] > 1.0) out.b1[l] /= out.weight_sum[l], out.b2[l] /= out.weight_sum[l];
}

// The world point of each lane's barycentrics and its screen depth (screen_from_world row-major).
[[gnu::always_inline]] inline void place(int64_t m, const Corners& k, const double* screen_from_world, Rebuilt& out) {
  double s[16];
  std::copy(screen_from_world, screen_from_world + 16, s);  // a local copy: the lanes' stores cannot alias it
  for (int64_t l = 0; l < m; ++l) {
    const double b1 = out.b1[l], b2 = out.b2[l], b0 = out.b0[l] = 1.0 - b1 - b2;
    for (int i = 0; i < 3; ++i) out.p[i][l] = b0 * k.a[i][l] + b1 * k.b[i][l] + b2 * k.c[i][l];
    const double x = out.p[0][l], y = out.p[1][l], z = out.p[2][l];
    out.zs[l] = (s[8] * x + s[9] * y + s[10] * z + s[11]) / (s[12] * x + s[13] * y + s[14] * z + s[15]);
  }
}

inline void write_miss(int64_t s, const DepthTest& depth, const HitRows& rows) {
  rows.object_id[s] = rows.prim_id[s] = -1;
  for (int c = 0; c < 3; ++c) rows.bary[3 * s + c] = rows.world_position[3 * s + c] = 0.0;
  if (depth.int_depth)
    rows.z_int[s] = static_cast<int32_t>(depth.maxint);
  else
    rows.z_float[s] = static_cast<float>(depth.maxint);
}

// Visible only below MAXINT in the buffer's own format (float32 rounds z up to MAXINT near it).
inline bool before_far_plane(double zs, const DepthTest& depth) {
  const double maxint = static_cast<double>(depth.maxint);
  return depth.int_depth ? zs < maxint : static_cast<float>(zs) < static_cast<float>(depth.maxint);
}

inline void write_hit(int64_t s, const embree::FirstHit& hit, const Rebuilt& q, int64_t l, const DepthTest& depth,
                      const HitRows& rows) {
  rows.object_id[s] = hit.geom_id;
  rows.prim_id[s] = hit.prim_id;
  rows.bary[3 * s] = q.b0[l], rows.bary[3 * s + 1] = q.b1[l], rows.bary[3 * s + 2] = q.b2[l];
  for (int c = 0; c < 3; ++c) rows.world_position[3 * s + c] = q.p[c][l];
  if (depth.int_depth)
    rows.z_int[s] = static_cast<int32_t>(std::floor(q.zs[l]));
  else
    rows.z_float[s] = static_cast<float>(q.zs[l]);
}

[[gnu::always_inline]] inline void rebuild_body(int64_t first, int64_t m, const embree::FirstHit* hits,
                                                const RayBatch& rays, const double frame[3], const WorldView& world,
                                                const DepthTest& depth, const HitRows& rows) {
  Corners corners;
  Rebuilt rebuilt;
  gather_corners(m, hits, world, corners);
  refine(m, rays, frame, corners, rebuilt);
  place(m, corners, depth.screen_from_world, rebuilt);
  for (int64_t l = 0; l < m; ++l) {
    if (hits[l].geom_id >= 0 && before_far_plane(rebuilt.zs[l], depth))
      write_hit(first + l, hits[l], rebuilt, l, depth, rows);
    else
      write_miss(first + l, depth, rows);
  }
}

}  // namespace
}  // namespace castline::raycast::simd
