// The scalar reference of the sample rebuild: rebuild_body.h compiled one lane at a time
// (CMakeLists.txt gives this file -fno-tree-vectorize -fno-tree-slp-vectorize).
#include "raster/simd/rebuild_body.h"

namespace castline::raster::simd {

void rebuild_reference(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris,
                       const SourceFaces& world, const sampling::PatternArguments& pattern, const SurfaceRows& rows) {
  rebuild_body(lo, hi, ids, tris, world, pattern, rows);
}

}  // namespace castline::raster::simd
