// The sample rebuild: screen-linear weights of the float corners, divided by w, renormalised.
//
// Screen-linear weights l come from the float corners; b ~ l_i / w_i normalised gives the
// perspective-correct blend of the corners' source barycentrics.  A covered sample lies inside the
// *snapped* corners, so it may sit up to 1/512 pixel outside the float triangle: its weights are clamped
// to [0, 1] (Embree's hits have weights in [0, 1] too), so a sliver never extrapolates; the clamped
// weights sum to at least 1, so the normalisation is finite.  Where rounding at the sample cancels a
// sliver's area exactly, the corners get equal screen weights.
#include "raster/rebuild.h"

#include "raster/simd/clones.h"

namespace castline::raster {

void rebuild_samples(int64_t lo, int64_t hi, const IdBuffer& ids, const DrawnTriangles& tris, const SourceFaces& world,
                     const sampling::PatternArguments& pattern, const SurfaceRows& rows) {
  simd::kernels().rebuild(lo, hi, ids, tris, world, pattern, rows);
}

}  // namespace castline::raster
