// Every hit of a call on one model's lanes gathered into the kernel's lanes once, so that the lanes alone can
// be timed per clone (comparisons/bench_shading.py: the vector loops without the tile gather and scatter).
#pragma once

#include <cstdint>
#include <vector>

#include "shading/models.h"
#include "shading/samples.h"
#include "shading/simd/phong_lanes.h"

namespace castline::shading::simd {

struct PhongBatch {
  int32_t model = classic;        // the model whose lanes these are (models.h)
  std::vector<int32_t> object;    // each kernel call's object
  std::vector<PhongLanes> lanes;  // and its lanes
  int64_t hits = 0;               // lanes in all (padding not counted)
  size_t fullest = 0;             // the call with the most lanes (the first such)
};

// The lanes shade_samples would give model `model`'s kernel for `rows` (camera samples; no textures).
PhongBatch gather_phong_batch(const SampleRows& rows, const ShadingMesh& mesh, const Lighting& lighting,
                              int32_t model);

// Every call of the batch through `kernel`; the sum of the red channel (so that no call is idle).  hot:
// as many calls, each on the fullest call's lanes (in cache, as are the mesh rows they read: the
// arithmetic alone).
double shade_phong_batch(const PhongBatch& batch, const ShadingMesh& mesh, const Lighting& lighting,
                         PhongKernel kernel, bool hot);

}  // namespace castline::shading::simd
