// The vector clones of the lanes (every model with lanes): each body inlined into one function per
// instruction set, each auto-vectorised for its own (SSE2: the x86-64 baseline, 2 doubles; AVX2, 4;
// AVX-512, 8).  Only clones.cpp calls them, and only the ones the CPU runs.  No FMA: -ffp-contract=off
// holds for every clone, so they all compute the same doubles as the reference.
#include "shading/simd/physical_body.h"

namespace castline::shading::simd {
namespace {

template <int32_t M>
void sse2(const PhongObject& o, const ShadingMesh& mesh, const PhongLanes& in, LaneColors& out) {
  lanes_body<M>(o, mesh, in, out);
}

template <int32_t M>
[[gnu::target("avx2")]] void avx2(const PhongObject& o, const ShadingMesh& mesh, const PhongLanes& in,
                                  LaneColors& out) {
  lanes_body<M>(o, mesh, in, out);
}

template <int32_t M>
[[gnu::target("avx512f")]] void avx512(const PhongObject& o, const ShadingMesh& mesh, const PhongLanes& in,
                                       LaneColors& out) {
  lanes_body<M>(o, mesh, in, out);
}

}  // namespace

LaneKernels sse2_kernels() { return CASTLINE_LANE_KERNELS(sse2); }
LaneKernels avx2_kernels() { return CASTLINE_LANE_KERNELS(avx2); }
LaneKernels avx512_kernels() { return CASTLINE_LANE_KERNELS(avx512); }

}  // namespace castline::shading::simd
