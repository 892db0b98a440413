// The ray caster's clone table and its one choice (clone_choice.h).
#include "raycast/simd/clones.h"

#include "clone_choice.h"

namespace castline::raycast::simd {
namespace {

// Each clone's kernels, in clone_names' order.
const Kernels tables[clone_count] = {{rays_reference, rebuild_reference},
                                     {rays_sse2, rebuild_sse2},
                                     {rays_avx2, rebuild_avx2},
                                     {rays_avx512, rebuild_avx512}};

CloneChoice& choice() {
  static CloneChoice chosen("raycast", "CASTLINE_RAYCAST_CLONE");
  return chosen;
}

}  // namespace

std::vector<std::string> supported_clones() { return clones_this_cpu_runs(); }

void select_clone(const std::string& name) { choice().select(name); }

std::string selected_clone() { return choice().selected(); }

const Kernels& kernels() { return tables[choice().index()]; }

}  // namespace castline::raycast::simd
