// Binning: each triangle's widened screen box, clamped to the viewport, as a range of tiles; the
// triangles in chunks on the pool (bin.h).
#include "raster/bin.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "threads.h"

namespace castline::raster {
namespace {

struct TileRange {
  int64_t x0, x1, y0, y1;  // inclusive; empty when the box misses the viewport
  bool empty;
};

// The tiles triangle t's box touches once widened by the offsets' reach and one pixel.
TileRange tiles_touched(const double* xy, int64_t t, const OffsetReach& reach, const TileGrid& grid) {
  const double* c = xy + 6 * t;
  const double x_lo = std::min(std::min(c[0], c[2]), c[4]) - reach.hi_x - 1.0;
  const double x_hi = std::max(std::max(c[0], c[2]), c[4]) - reach.lo_x + 1.0;
  const double y_lo = std::min(std::min(c[1], c[3]), c[5]) - reach.hi_y - 1.0;
  const double y_hi = std::max(std::max(c[1], c[3]), c[5]) - reach.lo_y + 1.0;
  const double right = static_cast<double>(grid.width) - 1.0, bottom = static_cast<double>(grid.height) - 1.0;
  if (x_hi < 0.0 || y_hi < 0.0 || x_lo > right || y_lo > bottom) return {0, 0, 0, 0, true};
  const int64_t i0 = std::max<int64_t>(static_cast<int64_t>(std::floor(x_lo)), 0);
  const int64_t i1 = std::min<int64_t>(static_cast<int64_t>(std::ceil(x_hi)), grid.width - 1);
  const int64_t j0 = std::max<int64_t>(static_cast<int64_t>(std::floor(y_lo)), 0);
  const int64_t j1 = std::min<int64_t>(static_cast<int64_t>(std::ceil(y_hi)), grid.height - 1);
  return {i0 / grid.tile, i1 / grid.tile, j0 / grid.tile, j1 / grid.tile, false};
}

// visit(tile, t) for triangles lo .. hi - 1 and each tile they touch, in order.
template <typename Visit>
void for_each_bin(const double* xy, int64_t lo, int64_t hi, const OffsetReach& reach, const TileGrid& grid,
                  Visit visit) {
  for (int64_t t = lo; t < hi; ++t) {
    const TileRange r = tiles_touched(xy, t, reach, grid);
    if (r.empty) continue;
    for (int64_t ty = r.y0; ty <= r.y1; ++ty)
      for (int64_t tx = r.x0; tx <= r.x1; ++tx) visit(ty * grid.tiles_x + tx, t);
  }
}

int64_t tile_count(const TileGrid& grid) { return grid.tiles_x * ((grid.height + grid.tile - 1) / grid.tile); }

}  // namespace

void count_bins(const double* xy, int64_t triangles, const OffsetReach& reach, const TileGrid& grid,
                int64_t* counts, int threads) {
  const int64_t tiles = tile_count(grid);
  run_tiles(bin_chunks(triangles), 1, threads, [&](int64_t c, int64_t) {
    int64_t* chunk = counts + c * tiles;
    std::fill_n(chunk, tiles, 0);
    for_each_bin(xy, c * bin_chunk, std::min(triangles, (c + 1) * bin_chunk), reach, grid,
                 [&](int64_t b, int64_t) { chunk[b] += 1; });
  });
}

void fill_bins(const double* xy, int64_t triangles, const OffsetReach& reach, const TileGrid& grid,
               const int64_t* start, const int64_t* counts, int64_t* items, int threads) {
  const int64_t tiles = tile_count(grid), chunks = bin_chunks(triangles);
  std::vector<int64_t> cursors(chunks * tiles);  // chunk c's first slot in tile b: after the earlier chunks'
  for (int64_t b = 0; b < tiles; ++b)
    for (int64_t c = 0, next = start[b]; c < chunks; next += counts[c * tiles + b], ++c) cursors[c * tiles + b] = next;
  run_tiles(chunks, 1, threads, [&](int64_t c, int64_t) {
    int64_t* cursor = cursors.data() + c * tiles;
    for_each_bin(xy, c * bin_chunk, std::min(triangles, (c + 1) * bin_chunk), reach, grid,
                 [&](int64_t b, int64_t t) { items[cursor[b]++] = t; });
  });
}

}  // namespace castline::raster
