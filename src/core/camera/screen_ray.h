// The ray through a screen point (castline.rays.screen_ray): the inverse of the rasterizer's matrices.
#pragma once

#include <cmath>

namespace castline::camera {

struct Ray {
  double ox, oy, oz;  // world point on the near plane (screen z = 0)
  double dx, dy, dz;  // unit direction towards screen z = z_far
};

// world_from_screen is (4, 4) row-major.  The same operations in the same order as the numba helper,
// so rays (and hence Embree's ids) are bit for bit those the numba kernels cast; always inlined, so the
// batch loops of raycast/simd/ vectorise it for their clone's instruction set.
[[gnu::always_inline]] inline Ray screen_ray(double x, double y, const double* world_from_screen, double z_far) {
  const double* m = world_from_screen;
  const double w0 = m[12] * x + m[13] * y + m[15];
  const double w1 = w0 + m[14] * z_far;
  const double bx = m[0] * x + m[1] * y + m[3];
  const double by = m[4] * x + m[5] * y + m[7];
  const double bz = m[8] * x + m[9] * y + m[11];
  const double ox = bx / w0, oy = by / w0, oz = bz / w0;
  const double dx = (bx + m[2] * z_far) / w1 - ox;
  const double dy = (by + m[6] * z_far) / w1 - oy;
  const double dz = (bz + m[10] * z_far) / w1 - oz;
  const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
  return {ox, oy, oz, dx / length, dy / length, dz / length};
}

}  // namespace castline::camera
