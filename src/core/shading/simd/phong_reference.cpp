// The scalar reference of the lanes: phong_body.h and physical_body.h compiled one lane at a time
// (CMakeLists.txt gives this file -fno-tree-vectorize -fno-tree-slp-vectorize), the tested reference
// the clones are measured against (comparisons/bench_shading.py).
#include "shading/simd/physical_body.h"

namespace castline::shading::simd {
namespace {

template <int32_t M>
void reference(const PhongObject& o, const ShadingMesh& mesh, const PhongLanes& in, LaneColors& out) {
  lanes_body<M>(o, mesh, in, out);
}

}  // namespace

LaneKernels reference_kernels() { return CASTLINE_LANE_KERNELS(reference); }

}  // namespace castline::shading::simd
