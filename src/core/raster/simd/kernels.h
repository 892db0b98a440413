// The rasterizer's vectorised kernels: fixed-pattern coverage with the z-buffer's test (cover_body.h)
// and the sample rebuild (rebuild_body.h), each one body compiled several ways: the scalar reference
// (one sample at a time, -fno-tree-vectorize) and the SSE2, AVX2 and AVX-512 clones ([[gnu::target]]).
// clones.h picks one at load.
#pragma once

#include "raster/coverage.h"
#include "raster/rebuild.h"

namespace castline::raster::simd {

// Triangle c's samples for a fixed pattern (the caller checks canvas.pattern is not jittered).
using CoverKernel = void (*)(const Coverage& c, const Canvas& canvas);

// rebuild_samples' rows lo .. hi - 1 (rebuild.h).
using RebuildKernel = void (*)(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris,
                               const SourceFaces& world, const sampling::PatternArguments& pattern,
                               const SurfaceRows& rows);

struct Kernels {
  CoverKernel scanline, lee;
  RebuildKernel rebuild;
};

// The instantiations (cover_reference.cpp, cover_clones.cpp, rebuild_reference.cpp, rebuild_clones.cpp).
void scanline_reference(const Coverage& c, const Canvas& canvas);
void scanline_sse2(const Coverage& c, const Canvas& canvas);
void scanline_avx2(const Coverage& c, const Canvas& canvas);
void scanline_avx512(const Coverage& c, const Canvas& canvas);
void lee_reference(const Coverage& c, const Canvas& canvas);
void lee_sse2(const Coverage& c, const Canvas& canvas);
void lee_avx2(const Coverage& c, const Canvas& canvas);
void lee_avx512(const Coverage& c, const Canvas& canvas);
void rebuild_reference(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris,
                       const SourceFaces& world, const sampling::PatternArguments& pattern, const SurfaceRows& rows);
void rebuild_sse2(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris, const SourceFaces& world,
                  const sampling::PatternArguments& pattern, const SurfaceRows& rows);
void rebuild_avx2(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris, const SourceFaces& world,
                  const sampling::PatternArguments& pattern, const SurfaceRows& rows);
void rebuild_avx512(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris,
                    const SourceFaces& world, const sampling::PatternArguments& pattern, const SurfaceRows& rows);

}  // namespace castline::raster::simd
