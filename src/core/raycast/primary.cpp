// Primary rays: sample position -> screen ray -> Embree -> rebuilt hit, a batch of 64 at a time (the
// batch's rays and rebuild: the kernels of the clone in use, simd/clones.h).
#include "raycast/primary.h"

#include <algorithm>

#include "camera/screen_ray.h"
#include "raycast/simd/clones.h"
#include "sampling/position.h"
#include "threads.h"

namespace castline::raycast {
namespace {

// The ray through screen (x, y), its origin relative to the frame: o (3,), d (3,).
void frame_ray(double x, double y, const PrimaryRays& rays, double o[3], double d[3]) {
  const camera::Ray r = camera::screen_ray(x, y, rays.world_from_screen, rays.z_far);
  o[0] = r.ox - rays.frame[0], o[1] = r.oy - rays.frame[1], o[2] = r.oz - rays.frame[2];
  d[0] = r.dx, d[1] = r.dy, d[2] = r.dz;
}

// The rays of the next m (<= RAY_BATCH) samples from the cursor on, which moves past them.
void generate_batch(sampling::FrameCursor& sample, int64_t m, const PrimaryRays& rays, RayBatch& b) {
  double x[RAY_BATCH], y[RAY_BATCH];
  for (int64_t k = 0; k < m; ++k, sample.next(rays.width, rays.height)) {
    const sampling::ScreenPoint q = sampling::cursor_position(sample, rays.pattern, rays.width);
    x[k] = q.x, y[k] = q.y;
  }
  simd::kernels().rays(m, x, y, rays.world_from_screen, rays.z_far, rays.frame, b);
}

}  // namespace

void trace_pattern(int64_t lo, int64_t n, const PrimaryRays& rays, const embree::CommittedScene& scene,
                   const WorldView& world, const DepthTest& depth, const HitRows& rows) {
  sampling::FrameCursor sample(lo, rays.width, rays.height);
  RayBatch b;
  embree::FirstHit hits[RAY_BATCH];
  for (int64_t t = 0; t < n; t += RAY_BATCH) {
    const int64_t m = std::min(RAY_BATCH, n - t);
    generate_batch(sample, m, rays, b);
    for (int64_t k = 0; k < m; ++k)
      hits[k] = scene.intersect(static_cast<float>(b.o[0][k]), static_cast<float>(b.o[1][k]),
                                static_cast<float>(b.o[2][k]), static_cast<float>(b.d[0][k]),
                                static_cast<float>(b.d[1][k]), static_cast<float>(b.d[2][k]));
    rebuild_batch(t, m, hits, b, rays.frame, world, depth, rows);
  }
}

void trace_frame(int64_t n, int64_t tile_rows, int threads, const PrimaryRays& rays, const embree::CommittedScene& scene,
                 const WorldView& world, const DepthTest& depth, const HitRows& rows) {
  run_tiles(n, tile_rows, threads, [&](int64_t lo, int64_t hi) {
    const HitRows tile{rows.object_id + lo, rows.prim_id + lo, rows.bary + 3 * lo, rows.world_position + 3 * lo,
                       depth.int_depth ? rows.z_float : rows.z_float + lo, depth.int_depth ? rows.z_int + lo : rows.z_int};
    trace_pattern(lo, hi - lo, rays, scene, world, depth, tile);
  });
}

void generate_pattern_rays(int64_t lo, int64_t n, const PrimaryRays& rays, double* origins, double* directions) {
  sampling::FrameCursor sample(lo, rays.width, rays.height);
  RayBatch b;
  for (int64_t t = 0; t < n; t += RAY_BATCH) {
    const int64_t m = std::min(RAY_BATCH, n - t);
    generate_batch(sample, m, rays, b);
    for (int64_t k = 0; k < m; ++k)
      for (int c = 0; c < 3; ++c) origins[3 * (t + k) + c] = b.o[c][k], directions[3 * (t + k) + c] = b.d[c][k];
  }
}

void generate_rays(const double* positions, int64_t n, const PrimaryRays& rays, double* origins, double* directions) {
  for (int64_t r = 0; r < n; ++r) frame_ray(positions[2 * r], positions[2 * r + 1], rays, origins + 3 * r, directions + 3 * r);
}

void rebuild_hits(int64_t n, const int32_t* geom_id, const int32_t* prim_id, const float* u, const float* v,
                  const double* origins, const double* directions, const double frame[3], const WorldView& world,
                  const DepthTest& depth, const HitRows& rows) {
  RayBatch b;
  embree::FirstHit hits[RAY_BATCH];
  for (int64_t t = 0; t < n; t += RAY_BATCH) {
    const int64_t m = std::min(RAY_BATCH, n - t);
    for (int64_t k = 0; k < m; ++k) {
      const int64_t s = t + k;
      hits[k] = {geom_id[s], prim_id[s], u[s], v[s]};
      for (int c = 0; c < 3; ++c) b.o[c][k] = origins[3 * s + c], b.d[c][k] = directions[3 * s + c];
    }
    rebuild_batch(t, m, hits, b, frame, world, depth, rows);
  }
}

void intersect_rows(const embree::CommittedScene& scene, int64_t n, const float* origins, const float* directions,
                    int32_t* geom_id, int32_t* prim_id, float* u, float* v) {
  for (int64_t r = 0; r < n; ++r) {
    const float* o = origins + 3 * r;
    const float* d = directions + 3 * r;
    const embree::FirstHit hit = scene.intersect(o[0], o[1], o[2], d[0], d[1], d[2]);
    geom_id[r] = hit.geom_id, prim_id[r] = hit.prim_id, u[r] = hit.u, v[r] = hit.v;
  }
}

}  // namespace castline::raycast
