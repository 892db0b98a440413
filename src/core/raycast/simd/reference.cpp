// The scalar reference of the ray caster's batch kernels: rays_body.h and rebuild_body.h compiled one lane
// at a time (CMakeLists.txt gives this file -fno-tree-vectorize -fno-tree-slp-vectorize).
#include "raycast/simd/kernels.h"
#include "raycast/simd/rays_body.h"
#include "raycast/simd/rebuild_body.h"

namespace castline::raycast::simd {

void rays_reference(int64_t m, const double* x, const double* y, const double* world_from_screen, double z_far,
                    const double frame[3], RayBatch& b) {
  rays_body(m, x, y, world_from_screen, z_far, frame, b);
}

void rebuild_reference(int64_t first, int64_t m, const embree::FirstHit* hits, const RayBatch& rays,
                       const double frame[3], const WorldView& world, const DepthTest& depth, const HitRows& rows) {
  rebuild_body(first, m, hits, rays, frame, world, depth, rows);
}

}  // namespace castline::raycast::simd
