// A tile of samples as structure of arrays: what the shading stages read, gathered once per tile.
#pragma once

#include <cstdint>

namespace castline::shading {

inline constexpr int64_t tile_size = 64;

// What the vectorised lanes read of each sample (shading/simd/phong_lanes.h's PhongLanes): face, attribute
// weights, world position, eye point in lighting space.  As a kernel's input, lanes past `count` up to
// the next multiple of 8 hold a copy of lane 0 (so the loops run whole vectors); their results are
// never read.  A tile's own lanes past its count hold an earlier tile's until it is padded in place.
struct LaneInputs {
  int64_t count = 0;
  alignas(64) int64_t face[tile_size];
  alignas(64) double w0[tile_size], w1[tile_size], w2[tile_size];  // attribute weights
  alignas(64) double px[tile_size], py[tile_size], pz[tile_size];  // world position
  alignas(64) double ex[tile_size], ey[tile_size], ez[tile_size];  // eye point, lighting space
};

// The tile's hits, in row order: where each goes, its object, mode and material, and the lanes' inputs
// (a tile whose hits all take the lanes, of one object, is shaded from `lanes` in place).
struct SampleTile {
  int64_t count = 0;
  int64_t row[tile_size];  // the sample's row in the call
  int32_t obj[tile_size];
  int32_t mode[tile_size];
  int64_t material[tile_size];
  LaneInputs lanes;  // lanes.count is set where the tile is shaded in place
};

}  // namespace castline::shading
