// The vector clones of the sample rebuild (rebuild_body.h), one per instruction set (SSE2: the x86-64
// baseline; AVX2; AVX-512), each auto-vectorised for its own; no FMA (-ffp-contract=off), so every clone
// computes the reference's doubles.
#include "raster/simd/rebuild_body.h"

namespace castline::raster::simd {

void rebuild_sse2(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris, const SourceFaces& world,
                  const sampling::PatternArguments& pattern, const SurfaceRows& rows) {
  rebuild_body(lo, hi, ids, tris, world, pattern, rows);
}

[[gnu::target("avx2")]] void rebuild_avx2(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris,
                                          const SourceFaces& world, const sampling::PatternArguments& pattern,
                                          const SurfaceRows& rows) {
  rebuild_body(lo, hi, ids, tris, world, pattern, rows);
}

[[gnu::target("avx512f")]] void rebuild_avx512(int64_t lo, int64_t hi, const IdBuffer& ids,
                                               const DrawnTriangles& tris, const SourceFaces& world,
                                               const sampling::PatternArguments& pattern, const SurfaceRows& rows) {
  rebuild_body(lo, hi, ids, tris, world, pattern, rows);
}

}  // namespace castline::raster::simd
