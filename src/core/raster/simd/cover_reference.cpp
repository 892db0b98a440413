// The scalar reference of the fixed-pattern coverage: cover_body.h compiled one sample at a time
// (CMakeLists.txt gives this file -fno-tree-vectorize -fno-tree-slp-vectorize).
#include "raster/simd/cover_body.h"

namespace castline::raster::simd {

void scanline_reference(const Coverage& c, const Canvas& canvas) { cover_fixed_body<true>(c, canvas); }

void lee_reference(const Coverage& c, const Canvas& canvas) { cover_fixed_body<false>(c, canvas); }

}  // namespace castline::raster::simd
