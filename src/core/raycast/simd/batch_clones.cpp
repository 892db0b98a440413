// The vector clones of the ray caster's batch kernels (rays_body.h, rebuild_body.h), one per instruction
// set (SSE2: the x86-64 baseline; AVX2; AVX-512), each auto-vectorised for its own; no FMA
// (-ffp-contract=off), and IEEE division and square root are exact in every lane, so every clone computes
// the reference's doubles.
#include "raycast/simd/kernels.h"
#include "raycast/simd/rays_body.h"
#include "raycast/simd/rebuild_body.h"

namespace castline::raycast::simd {

void rays_sse2(int64_t m, const double* x, const double* y, const double* world_from_screen, double z_far,
               const double frame[3], RayBatch& b) {
  rays_body(m, x, y, world_from_screen, z_far, frame, b);
}

[[gnu::target("avx2")]] void rays_avx2(int64_t m, const double* x, const double* y, const double* world_from_screen,
                                       double z_far, const double frame[3], RayBatch& b) {
  rays_body(m, x, y, world_from_screen, z_far, frame, b);
}

[[gnu::target("avx512f")]] void rays_avx512(int64_t m, const double* x, const double* y,
                                            const double* world_from_screen, double z_far, const double frame[3],
                                            RayBatch& b) {
  rays_body(m, x, y, world_from_screen, z_far, frame, b);
}

void rebuild_sse2(int64_t first, int64_t m, const embree::FirstHit* hits, const RayBatch& rays,
                  const double frame[3], const WorldView& world, const DepthTest& depth, const HitRows& rows) {
  rebuild_body(first, m, hits, rays, frame, world, depth, rows);
}

[[gnu::target("avx2")]] void rebuild_avx2(int64_t first, int64_t m, const embree::FirstHit* hits,
                                          const RayBatch& rays, const double frame[3], const WorldView& world,
                                          const DepthTest& depth, const HitRows& rows) {
  rebuild_body(first, m, hits, rays, frame, world, depth, rows);
}

[[gnu::target("avx512f")]] void rebuild_avx512(int64_t first, int64_t m, const embree::FirstHit* hits,
                                               const RayBatch& rays, const double frame[3], const WorldView& world,
                                               const DepthTest& depth, const HitRows& rows) {
  rebuild_body(first, m, hits, rays, frame, world, depth, rows);
}

}  // namespace castline::raycast::simd
