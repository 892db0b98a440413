// The sample rebuild: screen-linear weights of the float corners, divided by w, renormalised.
//
// Screen-linear weights l come from the float corners; b ~ l_i / w_i normalised gives the
// perspective-correct blend of the corners' source barycentrics.  A covered sample lies inside the
// *snapped* corners, so it may sit up to 1/512 pixel outside the float triangle: its weights are clamped
// to [0, 1] (Embree's hits have weights in [0, 1] too), so a sliver never extrapolates; the clamped
// weights sum to at least 1, so the normalisation is finite.  Where rounding at the sample cancels a
// sliver's area exactly, the corners get equal screen weights.
#include "raster/rebuild.h"

#include <algorithm>

namespace castline::raster {
namespace {

void write_miss(int64_t n, const SurfaceRows& rows) {
  rows.object_id[n] = rows.prim_id[n] = -1;
  for (int c = 0; c < 3; ++c) rows.bary[3 * n + c] = rows.world_position[3 * n + c] = 0.0;
}

struct Weights {
  double b0, b1, b2;
};

// Perspective-correct weights of triangle t's corners at screen point (px, py).
Weights corner_weights(const DrawnTriangles& tris, int64_t t, double px, double py) {
  const double* c = tris.xy + 6 * t;
  const double* inv_w = tris.inv_w + 3 * t;
  const double xa = c[0] - px, ya = c[1] - py;
  const double xb = c[2] - px, yb = c[3] - py;
  const double xc = c[4] - px, yc = c[5] - py;
  double e0 = xb * yc - yb * xc, e1 = xc * ya - yc * xa, e2 = xa * yb - ya * xb;
  double area = e0 + e1 + e2;  // the float area (the traversal draws no triangle without one)
  if (!(area != 0.0)) e0 = e1 = e2 = area = 1.0;  // rounding at this sample cancelled a sliver's area
  const double l0 = std::min(std::max(e0 / area, 0.0), 1.0) * inv_w[0];
  const double l1 = std::min(std::max(e1 / area, 0.0), 1.0) * inv_w[1];
  const double l2 = std::min(std::max(e2 / area, 0.0), 1.0) * inv_w[2];
  const double inv_total = 1.0 / (l0 + l1 + l2);
  return {l0 * inv_total, l1 * inv_total, l2 * inv_total};
}

// A clipped piece's weights blended into its source face's barycentrics (q: its row of clip_bary).
Weights source_barycentrics(const double* q, const Weights& w) {
  return {w.b0 * q[0] + w.b1 * q[3] + w.b2 * q[6], w.b0 * q[1] + w.b1 * q[4] + w.b2 * q[7],
          w.b0 * q[2] + w.b1 * q[5] + w.b2 * q[8]};
}

void write_hit(int64_t n, int64_t t, double px, double py, const DrawnTriangles& tris, const SourceFaces& world,
               const SurfaceRows& rows) {
  Weights b = corner_weights(tris, t, px, py);
  const int64_t f = tris.face[t], slot = tris.clip_slot[t];
  if (slot >= 0) b = source_barycentrics(tris.clip_bary + 9 * slot, b);
  rows.bary[3 * n] = b.b0, rows.bary[3 * n + 1] = b.b1, rows.bary[3 * n + 2] = b.b2;
  const double* p0 = world.positions + 3 * world.faces[3 * f];
  const double* p1 = world.positions + 3 * world.faces[3 * f + 1];
  const double* p2 = world.positions + 3 * world.faces[3 * f + 2];
  for (int c = 0; c < 3; ++c) rows.world_position[3 * n + c] = b.b0 * p0[c] + b.b1 * p1[c] + b.b2 * p2[c];
  const int32_t o = world.face_object[f];
  rows.object_id[n] = o;
  rows.prim_id[n] = static_cast<int32_t>(f - world.face_offset[o]);
}

}  // namespace

void rebuild_samples(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris, const SourceFaces& world,
                     const sampling::PatternArguments& pattern, const SurfaceRows& rows) {
  for (int64_t r = lo; r < hi; ++r) {
    const int64_t s = ids.sample0 + r / ids.height, j = ids.row0 + r % ids.height;
    for (int64_t i = 0; i < ids.width; ++i) {
      const int64_t n = r * ids.width + i;
      const int32_t t = ids.tri[n];
      if (t < 0) {
        write_miss(n, rows);
        continue;
      }
      const sampling::Offset o = sampling::sample_offset(pattern, s, i, j, ids.width);
      write_hit(n, t, static_cast<double>(i) + o.x, static_cast<double>(j) + o.y, tris, world, rows);
    }
  }
}

}  // namespace castline::raster
