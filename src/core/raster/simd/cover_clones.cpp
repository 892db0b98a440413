// The vector clones of the fixed-pattern coverage (cover_body.h): the body inlined into one function per
// instruction set, each auto-vectorised for its own (SSE2: the x86-64 baseline; AVX2; AVX-512).  Only
// clones.cpp names them, and only the ones the CPU runs.  No FMA: -ffp-contract=off holds for every
// clone, so they all compute the reference's depths.
#include "raster/simd/cover_body.h"

namespace castline::raster::simd {

void scanline_sse2(const Coverage& c, const Canvas& canvas) { cover_fixed_body<true>(c, canvas); }

[[gnu::target("avx2")]] void scanline_avx2(const Coverage& c, const Canvas& canvas) {
  cover_fixed_body<true>(c, canvas);
}

[[gnu::target("avx512f")]] void scanline_avx512(const Coverage& c, const Canvas& canvas) {
  cover_fixed_body<true>(c, canvas);
}

void lee_sse2(const Coverage& c, const Canvas& canvas) { cover_fixed_body<false>(c, canvas); }

[[gnu::target("avx2")]] void lee_avx2(const Coverage& c, const Canvas& canvas) { cover_fixed_body<false>(c, canvas); }

[[gnu::target("avx512f")]] void lee_avx512(const Coverage& c, const Canvas& canvas) {
  cover_fixed_body<false>(c, canvas);
}

}  // namespace castline::raster::simd
