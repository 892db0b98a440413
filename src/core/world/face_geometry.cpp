// Face normals and areas, one face at a time.
#include "world/face_geometry.h"

#include <algorithm>
#include <cmath>

#include "threads.h"

namespace castline::world {
namespace {

constexpr int64_t face_rows = 8192;  // faces a task (castline.threads.FACE_ROWS)

struct Vec {
  double x, y, z;
};

Vec corner(const double* positions, int32_t vertex) {
  const double* p = positions + 3 * static_cast<int64_t>(vertex);
  return {p[0], p[1], p[2]};
}

Vec minus(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

double squared_length(Vec a) { return a.x * a.x + a.y * a.y + a.z * a.z; }

void one_face(const double* positions, const int32_t* face, double degenerate_area, double* normal,
              bool* degenerate) {
  const Vec p0 = corner(positions, face[0]), p1 = corner(positions, face[1]), p2 = corner(positions, face[2]);
  const Vec e1 = minus(p1, p0), e2 = minus(p2, p0);
  const Vec cross = {e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
  const double length = std::sqrt(squared_length(cross));
  const double longest = std::max({squared_length(e1), squared_length(minus(p2, p1)), squared_length(minus(p0, p2))});
  *degenerate = !(length > degenerate_area * longest);  // NaN corners have no area either
  const Vec n = *degenerate ? Vec{0.0, 0.0, 0.0} : Vec{cross.x / length, cross.y / length, cross.z / length};
  normal[0] = n.x, normal[1] = n.y, normal[2] = n.z;
}

}  // namespace

void face_geometry(const double* positions, const int32_t* faces, int64_t count, double degenerate_area,
                   double* face_normals, bool* degenerate, int threads) {
  run_tiles(count, face_rows, threads, [&](int64_t lo, int64_t hi) {
    for (int64_t f = lo; f < hi; ++f)
      one_face(positions, faces + 3 * f, degenerate_area, face_normals + 3 * f, degenerate + f);
  });
}

}  // namespace castline::world
