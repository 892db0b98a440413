// Triangles binned to the screen's tiles, in submission order within each tile (castline.raster.traverse).
//
// A triangle goes into every tile that its bounding box, widened by the sample offsets and one pixel,
// touches (clamped to the viewport); the traversal then tests exact fixed-point bounds, so a spare tile
// costs only time.
#pragma once

#include <cstdint>

namespace castline::raster {

// The screen cut into square tiles of `tile` pixels, tiles_x to a row.
struct TileGrid {
  int64_t tile, tiles_x, width, height;
};

// The range of the sample offsets from the integer grid point, in pixels.
struct OffsetReach {
  double lo_x, hi_x, lo_y, hi_y;
};

// Binning runs in chunks of bin_chunk triangles, one task of the pool each: chunk c counts its triangles
// per tile, and then fills its own slots of each tile's list (after the earlier chunks' ones), so the
// bins are those of one pass in submission order, whatever the thread count.
inline constexpr int64_t bin_chunk = 8192;

inline int64_t bin_chunks(int64_t triangles) { return (triangles + bin_chunk - 1) / bin_chunk; }

// counts[c * tiles + b] = the triangles of chunk c of xy (T, 3, 2) that tile b receives.
void count_bins(const double* xy, int64_t triangles, const OffsetReach& reach, const TileGrid& grid,
                int64_t* counts, int threads);

// items[start[b] ...] = the triangles of tile b in submission order (start: (tiles + 1,), the prefix sum of
// the counts' column sums; counts: count_bins').
void fill_bins(const double* xy, int64_t triangles, const OffsetReach& reach, const TileGrid& grid,
               const int64_t* start, const int64_t* counts, int64_t* items, int threads);

}  // namespace castline::raster
