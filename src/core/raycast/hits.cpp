// Hit reconstruction: the batch kernel of the clone in use (simd/rebuild_body.h holds the arithmetic).
#include "raycast/hits.h"

#include "raycast/simd/clones.h"

namespace castline::raycast {

void rebuild_batch(int64_t first, int64_t m, const embree::FirstHit* hits, const RayBatch& rays, const double frame[3],
                   const WorldView& world, const DepthTest& depth, const HitRows& rows) {
  simd::kernels().rebuild(first, m, hits, rays, frame, world, depth, rows);
}

}  // namespace castline::raycast
