// The shading lanes' clone table and its one choice (clone_choice.h).
#include "shading/simd/clones.h"

#include <stdexcept>

#include "clone_choice.h"
#include "shading/models.h"

namespace castline::shading::simd {
namespace {

// Each clone's kernels, in clone_names' order, filled once.
const LaneKernels& kernels_of(int index) {
  static const LaneKernels tables[clone_count] = {reference_kernels(), sse2_kernels(), avx2_kernels(),
                                                  avx512_kernels()};
  return tables[index];
}

CloneChoice& choice() {
  static CloneChoice chosen("shading", "CASTLINE_SHADING_CLONE");
  return chosen;
}

}  // namespace

std::vector<std::string> supported_clones() { return clones_this_cpu_runs(); }

void select_clone(const std::string& name) { choice().select(name); }

std::string selected_clone() { return choice().selected(); }

PhongKernel lane_kernel(int32_t model) {
  if (!has_lanes(model)) return nullptr;
  return kernels_of(choice().index()).of[model];
}

PhongKernel kernel_of(const std::string& name, int32_t model) {
  if (!has_lanes(model)) throw std::invalid_argument("shading model " + std::to_string(model) + " has no lanes");
  return kernels_of(choice().index_of(name)).of[model];
}

}  // namespace castline::shading::simd
