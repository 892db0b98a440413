// The one body of primary ray generation (kernels.h): each lane's screen point through the inverse camera
// matrix (camera/screen_ray.h), origins made relative to the frame.  Included by reference.cpp and
// batch_clones.cpp only: each compiles it its own way, so it has internal linkage and is inlined into the
// function that instantiates it.
#pragma once

#include <algorithm>
#include <cstdint>

#include "camera/screen_ray.h"
#include "raycast/ray_batch.h"

namespace castline::raycast::simd {
namespace {

[[gnu::always_inline]] inline void rays_body(int64_t m, const double* x, const double* y,
                                             const double* world_from_screen, double z_far, const double frame[3],
                                             RayBatch& b) {
  // local copies of the matrix and the frame: the batch's stores cannot alias them, so the loop vectorises
  double matrix[16];
  std::copy(world_from_screen, world_from_screen + 16, matrix);
  const double fx = frame[0], fy = frame[1], fz = frame[2];
  for (int64_t k = 0; k < m; ++k) {
    const camera::Ray r = camera::screen_ray(x[k], y[k], matrix, z_far);
    b.o[0][k] = r.ox - fx, b.o[1][k] = r.oy - fy, b.o[2][k] = r.oz - fz;
    b.d[0][k] = r.dx, b.d[1][k] = r.dy, b.d[2][k] = r.dz;
  }
}

}  // namespace
}  // namespace castline::raycast::simd
