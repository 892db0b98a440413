// Which instantiation of the ray caster's batch kernels runs (kernels.h): chosen once, at the first use, as
// the widest clone the CPU runs, or the one CASTLINE_RAYCAST_CLONE names; select_clone changes it (tests and
// benchmarks run each clone in turn).  Every clone gives the same bits.
#pragma once

#include <string>
#include <vector>

#include "raycast/simd/kernels.h"

namespace castline::raycast::simd {

// The clones this CPU runs, narrowest first, of "reference" (scalar), "sse2", "avx2", "avx512f".
std::vector<std::string> supported_clones();

// Use clone `name` from now on; std::invalid_argument when it is no clone or the CPU lacks it.
void select_clone(const std::string& name);

// The clone in use.
std::string selected_clone();

// The clone in use's kernels.
const Kernels& kernels();

}  // namespace castline::raycast::simd
