// The ray caster's vectorised kernels: a batch's primary rays (rays_body.h) and the rebuild of its hits
// (rebuild_body.h), each one body compiled several ways: the scalar reference (one lane at a time,
// -fno-tree-vectorize) and the SSE2, AVX2 and AVX-512 clones ([[gnu::target]]), the same bits.
// clones.h picks one at load.
#pragma once

#include <cstdint>

#include "raycast/hits.h"
#include "raycast/ray_batch.h"

namespace castline::raycast::simd {

// The rays through screen points (x, y) (m,) (m <= RAY_BATCH) from world_from_screen (4, 4) row-major,
// aimed at screen depth z_far, origins relative to frame (3,).
using RaysKernel = void (*)(int64_t m, const double* x, const double* y, const double* world_from_screen,
                            double z_far, const double frame[3], RayBatch& b);

// rebuild_batch (hits.h).
using RebuildKernel = void (*)(int64_t first, int64_t m, const embree::FirstHit* hits, const RayBatch& rays,
                               const double frame[3], const WorldView& world, const DepthTest& depth,
                               const HitRows& rows);

struct Kernels {
  RaysKernel rays;
  RebuildKernel rebuild;
};

// The instantiations (reference.cpp, batch_clones.cpp).
void rays_reference(int64_t m, const double* x, const double* y, const double* world_from_screen, double z_far,
                    const double frame[3], RayBatch& b);
void rays_sse2(int64_t m, const double* x, const double* y, const double* world_from_screen, double z_far,
               const double frame[3], RayBatch& b);
void rays_avx2(int64_t m, const double* x, const double* y, const double* world_from_screen, double z_far,
               const double frame[3], RayBatch& b);
void rays_avx512(int64_t m, const double* x, const double* y, const double* world_from_screen, double z_far,
                 const double frame[3], RayBatch& b);
void rebuild_reference(int64_t first, int64_t m, const embree::FirstHit* hits, const RayBatch& rays,
                       const double frame[3], const WorldView& world, const DepthTest& depth, const HitRows& rows);
void rebuild_sse2(int64_t first, int64_t m, const embree::FirstHit* hits, const RayBatch& rays,
                  const double frame[3], const WorldView& world, const DepthTest& depth, const HitRows& rows);
void rebuild_avx2(int64_t first, int64_t m, const embree::FirstHit* hits, const RayBatch& rays,
                  const double frame[3], const WorldView& world, const DepthTest& depth, const HitRows& rows);
void rebuild_avx512(int64_t first, int64_t m, const embree::FirstHit* hits, const RayBatch& rays,
                    const double frame[3], const WorldView& world, const DepthTest& depth, const HitRows& rows);

}  // namespace castline::raycast::simd
