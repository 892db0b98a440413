// From a resolved id buffer to surface samples (castline.raster.pipeline.surface_samples): object,
// primitive, perspective-correct source barycentrics and world point per sample.
#pragma once

#include <cstdint>

#include "sampling/pattern.h"

namespace castline::raster {

// The screen triangles a rebuild reads (castline.raster.clip.ScreenTriangles).
struct DrawnTriangles {
  const double* xy;         // (T, 3, 2) screen corners
  const double* inv_w;      // (T, 3) 1 / clip w of the corners
  const int64_t* clip_slot;  // (T,) -1 unclipped, else a row of clip_bary
  const double* clip_bary;  // (C, 3, 3) each clipped corner's barycentrics in its source face
  const int64_t* face;      // (T,) the global source face
};

// The world's faces as the rebuild reads them (castline.world.WorldMesh).
struct SourceFaces {
  const int32_t* face_object;  // (F,)
  const int64_t* face_offset;  // (O + 1,)
  const int32_t* faces;        // (F, 3)
  const double* positions;     // (V, 3)
};

// The id buffer tri (k, height, width) int32 (-1: none): the frame's samples sample0 .. sample0 + k - 1 of
// rows row0 .. row0 + height - 1 (sample0 = row0 = 0: the whole frame).
struct IdBuffer {
  const int32_t* tri;
  int64_t k, height, width;
  int64_t sample0 = 0, row0 = 0;
};

// Where the rebuilt samples go, one row per sample (castline.surface.SurfaceSamples' arrays).
struct SurfaceRows {
  int32_t* object_id;
  int32_t* prim_id;
  double* bary;            // (n, 3)
  double* world_position;  // (n, 3)
};

// Rows lo .. hi - 1 of the (k height) sample rows into rows (one row per sample: n = row * width + col).
void rebuild_samples(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris, const SourceFaces& world,
                     const sampling::PatternArguments& pattern, const SurfaceRows& rows);

}  // namespace castline::raster
