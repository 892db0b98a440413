// LEE: the three edge functions over the triangle's box in the tile.
//
// A fixed pattern's samples lie on the integer grid: the edge functions step by integer adds along a
// row, vectorised (simd/cover_body.h).  A jittered sample sits its own steps from its grid point: the
// edges are evaluated there.
#include "raster/coverage.h"
#include "raster/simd/clones.h"

namespace castline::raster {
namespace {

void cover_jittered(const Coverage& c, const Canvas& canvas) {
  const int64_t width = canvas.buffers.width;
  for (int64_t j = c.j0; j <= c.j1; ++j) {
    const int64_t py = subpixel * j;
    for (int64_t i = c.i0; i <= c.i1; ++i) {
      const sampling::Steps q = sampling::jitter_steps(canvas.pattern, c.s, i, j, width);
      if (c.edges.covers(subpixel * i + q.x, py + q.y)) {
        const double z = c.z0 + c.plane.gx * (static_cast<double>(i) + c.cx + step_pixels(q.x) - c.plane.x0) +
                         c.plane.gy * (static_cast<double>(j) + c.cy + step_pixels(q.y) - c.plane.y0);
        depth_test(canvas.buffers, canvas.buffers.index(c.s, j, i), z, c.t, canvas.rule);
      }
    }
  }
}

}  // namespace

void cover_lee(const Coverage& c, const Canvas& canvas) {
  if (canvas.pattern.jittered())
    cover_jittered(c, canvas);
  else
    simd::kernels().lee(c, canvas);
}

}  // namespace castline::raster
