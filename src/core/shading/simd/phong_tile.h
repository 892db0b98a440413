// The tile's lanes that the vectorised shading shades (phong_lanes.h), one object at a time.
#pragma once

#include <array>

#include "shading/context.h"
#include "shading/interpolation.h"
#include "shading/simd/phong_lanes.h"
#include "shading/tile.h"
#include "shading/tile_gather.h"

namespace castline::shading::simd {

// Lane k goes to the vectorised lanes: Phong mode, a model with lanes, no texture (inline: it runs once
// per lane).
inline bool vector_lane(const SampleTile& tile, int64_t k, const Lighting& lighting, const SampleTextures& textures) {
  const int64_t m = tile.material[k];
  if (tile.mode[k] != 2 || !has_lanes(lighting.model_of(m))) return false;
  return !(textures.table && any_texture(textures.table->slot(m)));
}

// The constants of object obj's lanes.
PhongObject phong_object(const Lighting& t, int32_t obj);

// Lane k of a tile's lanes into lane j of the kernel's input (inline: it runs once per lane).
inline void add_lane(const LaneInputs& tile, int64_t k, int64_t j, PhongLanes& in) {
  in.face[j] = tile.face[k];
  in.w0[j] = tile.w0[k], in.w1[j] = tile.w1[k], in.w2[j] = tile.w2[k];
  in.px[j] = tile.px[k], in.py[j] = tile.py[k], in.pz[j] = tile.pz[k];
  in.ex[j] = tile.ex[k], in.ey[j] = tile.ey[k], in.ez[j] = tile.ez[k];
}

// 0, 1, ..., tile_size - 1: the tile's lane of each kernel lane where a tile is shaded in place.
inline constexpr std::array<int64_t, tile_size> tile_lanes = [] {
  std::array<int64_t, tile_size> lanes{};
  for (int64_t k = 0; k < tile_size; ++k) lanes[k] = k;
  return lanes;
}();

// Whether every hit of the tile takes the lanes and all show one object.
inline bool one_object_in_lanes(const SampleTile& tile, const bool* vector) {
  for (int64_t k = 0; k < tile.count; ++k)
    if (!vector[k] || tile.obj[k] != tile.obj[0]) return false;
  return tile.count > 0;
}

// f(obj, in, lane_of) for each object of the lanes k of `tile` with vector[k] set: its lanes in the tile's
// order, padded to whole blocks with copies of the first, lane_of[j] the tile's lane of kernel lane j.
// A tile of one object's lanes only is shaded from its own lanes (padded in place), else each object's
// lanes are gathered into `in`.
template <typename F>
void for_each_object(SampleTile& tile, const bool* vector, PhongLanes& in, F&& f) {
  constexpr int64_t block = 8;  // phong_body.h's lane_block
  if (one_object_in_lanes(tile, vector)) {
    tile.lanes.count = tile.count;
    for (int64_t j = tile.count; j % block != 0; ++j) add_lane(tile.lanes, 0, j, tile.lanes);
    f(tile.obj[0], static_cast<const PhongLanes&>(tile.lanes), tile_lanes.data());
    return;
  }
  bool pending[tile_size];
  int64_t lane_of[tile_size];
  for (int64_t k = 0; k < tile.count; ++k) pending[k] = vector[k];
  for (int64_t first = 0; first < tile.count; ++first) {
    if (!pending[first]) continue;
    const int32_t obj = tile.obj[first];
    in.count = 0;
    for (int64_t k = first; k < tile.count; ++k) {
      if (!pending[k] || tile.obj[k] != obj) continue;
      pending[k] = false;
      lane_of[in.count] = k;
      add_lane(tile.lanes, k, in.count++, in);
    }
    for (int64_t j = in.count; j % block != 0; ++j) add_lane(tile.lanes, lane_of[0], j, in);
    f(obj, static_cast<const PhongLanes&>(in), static_cast<const int64_t*>(lane_of));
  }
}

// Lanes k of `tile` with vector[k] set (Phong mode, a model with lanes, no texture) shaded by the clone in
// use (clones.h), grouped by object; each colour written into out's row tile.row[k] (rgb, type T).
template <typename T>
void shade_classic_phong(SampleTile& tile, const bool* vector, const ShadingMesh& mesh, const Lighting& lighting,
                         T* out);

}  // namespace castline::shading::simd
