// Which instantiation of the vectorised shading runs (phong_lanes.h): chosen once, at the first use,
// as the widest clone the CPU runs, or the one CASTLINE_SHADING_CLONE names; select_clone changes it
// (tests and benchmarks run each clone in turn).
#pragma once

#include <string>
#include <vector>

#include "shading/simd/phong_lanes.h"

namespace castline::shading::simd {

// The clones this CPU runs, narrowest first, of "reference" (scalar), "sse2", "avx2", "avx512f" (the
// reference and SSE2 always).
std::vector<std::string> supported_clones();

// Use clone `name` from now on; std::invalid_argument when it is no clone or the CPU lacks it.
void select_clone(const std::string& name);

// The clone in use.
std::string selected_clone();

// The clone in use's kernel for the lanes of model `model` (models.h), or null: the model has no lanes.
PhongKernel lane_kernel(int32_t model);

// Clone `name`'s kernel for model `model` (std::invalid_argument as select_clone, or: the model has no lanes).
PhongKernel kernel_of(const std::string& name, int32_t model);

}  // namespace castline::shading::simd
