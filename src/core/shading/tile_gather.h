// Filling a shading tile (tile.h) from the rows of one call, and which of its lanes the vectorised
// classic Phong (shading/simd/) shades.
#pragma once

#include <cstdint>

#include "shading/context.h"
#include "shading/interpolation.h"
#include "shading/samples.h"
#include "shading/simd/phong_lanes.h"
#include "shading/tile.h"

namespace castline::shading {

// The hits of rows [lo, hi) (at most tile_size) into the tile.  A secondary ray's hit is shaded for the
// ray's origin: its eye point moved into the object's lighting space.
void gather_tile(const SampleRows& rows, int64_t lo, int64_t hi, const ShadingMesh& mesh, const Lighting& lighting,
                 SampleTile& tile);

// Whether a material's texture slots (textures::slot_columns) hold any texture.
inline bool any_texture(const int64_t* slot) {
  using namespace textures::slot_columns;
  return slot[color] >= 0 || slot[roughness] >= 0 || slot[bump] >= 0 || slot[normal_map] >= 0;
}

// Lane k goes to the vectorised lanes (shading/simd/): Phong mode, a model with lanes, no texture
// (inline: it runs once per lane).
inline bool vector_lane(const SampleTile& tile, int64_t k, const Lighting& lighting, const SampleTextures& textures) {
  const int64_t m = tile.material[k];
  if (tile.mode[k] != 2 || !simd::has_lanes(lighting.model_of(m))) return false;
  return !(textures.table && any_texture(textures.table->slot(m)));
}

}  // namespace castline::shading
