// Filling a shading tile (tile.h) from the rows of one call.
#pragma once

#include <cstdint>

#include "shading/context.h"
#include "shading/interpolation.h"
#include "shading/samples.h"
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

}  // namespace castline::shading
