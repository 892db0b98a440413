// One tile: clear it, then each binned triangle, for each sample of the pattern, snapped and covered.
#include "raster/traverse.h"

#include <algorithm>

#include "raster/coverage.h"
#include "threads.h"

namespace castline::raster {
namespace {

struct TileBox {
  int64_t x0, y0, x1, y1;  // inclusive pixel bounds
};

TileBox tile_box(int64_t b, const TileGrid& grid) {
  const int64_t x0 = (b % grid.tiles_x) * grid.tile, y0 = (b / grid.tiles_x) * grid.tile;
  return {x0, y0, std::min(x0 + grid.tile, grid.width) - 1, std::min(y0 + grid.tile, grid.height) - 1};
}

void clear_tile(const TileBox& box, int64_t k, const SampleBuffers& buffers, Mode mode) {
  for (int64_t s = 0; s < k; ++s)
    for (int64_t j = box.y0; j <= box.y1; ++j)
      clear_row(buffers, buffers.index(s, j, box.x0), box.x1 - box.x0 + 1, mode);
}

// Triangle t for sample s inside the tile, or false when its fixed-point box covers none of the tile's
// pixels (or it has no area once snapped).  Culled back faces never get here: a clockwise one is reordered.
bool setup(const ScreenTriangles& tris, int64_t t, const DepthPlane& plane, int64_t s,
           const sampling::PatternArguments& pattern, const TileBox& box, bool inclusive, Coverage& c) {
  const sampling::Offset origin = snap_origin(pattern, s);
  const StepRange q = step_range(pattern, s);
  const SnappedTriangle v = snapped_corners(tris.xy, t, origin.x, origin.y);
  if (v.area == 0) return false;  // degenerate after snapping: covers nothing
  const int64_t i0 = std::max(ceil_div(v.x_lo() - q.x_hi, subpixel), box.x0);
  const int64_t i1 = std::min(floor_div(v.x_hi() - q.x_lo, subpixel), box.x1);
  const int64_t j0 = std::max(ceil_div(v.y_lo() - q.y_hi, subpixel), box.y0);
  const int64_t j1 = std::min(floor_div(v.y_hi() - q.y_lo, subpixel), box.y1);
  if (i0 > i1 || j0 > j1) return false;
  c = {.t = static_cast<int32_t>(t), .s = s, .corners = v, .edges = triangle_edges(v, inclusive),
       .i0 = i0, .i1 = i1, .j0 = j0, .j1 = j1, .cx = origin.x, .cy = origin.y, .q = q,
       .z0 = tris.z[3 * t], .plane = plane};
  return true;
}

void traverse_tile(int64_t b, const ScreenTriangles& tris, int64_t k, const Bins& bins, const TileGrid& grid,
                   const Traversal& traversal, const Canvas& canvas) {
  const TileBox box = tile_box(b, grid);
  clear_tile(box, k, canvas.buffers, traversal.rule.mode);
  for (int64_t item = bins.start[b]; item < bins.start[b + 1]; ++item) {
    const int64_t t = bins.items[item];
    const DepthPlane plane = depth_plane(tris.xy, tris.z, t);
    if (!plane.has_area()) continue;  // no area on screen (edge-on, or collapsed by float rounding)
    if (traversal.float_coverage) {
      const FloatCoverage base{static_cast<int32_t>(t), 0, float_triangle(tris.xy, t), box.x0, box.x1, box.y0,
                               box.y1, tris.z[3 * t], plane, traversal.inclusive};
      for (int64_t s = 0; s < k; ++s) {
        FloatCoverage c = base;
        c.s = s;
        cover_float(c, canvas);
      }
      continue;
    }
    for (int64_t s = 0; s < k; ++s) {
      Coverage c;
      if (!setup(tris, t, plane, s, canvas.pattern, box, traversal.inclusive, c)) continue;
      if (traversal.scanline)
        cover_scanline(c, canvas);
      else
        cover_lee(c, canvas);
    }
  }
}

}  // namespace

void traverse_tiles(const int64_t* order, int64_t tiles, const ScreenTriangles& tris,
                    const sampling::PatternArguments& pattern, int64_t k, const Bins& bins, const TileGrid& grid,
                    const Traversal& traversal, const SampleBuffers& buffers, int threads) {
  const Canvas canvas{buffers, traversal.rule, pattern};
  run_tiles(tiles, 1, threads, [&](int64_t lo, int64_t hi) {
    for (int64_t q = lo; q < hi; ++q) traverse_tile(order[q], tris, k, bins, grid, traversal, canvas);
  });
}

}  // namespace castline::raster
