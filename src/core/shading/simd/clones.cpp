// The clone table, the CPU's features (GCC's __builtin_cpu_supports) and the one choice.
#include "shading/simd/clones.h"

#include <atomic>
#include <cstdlib>
#include <stdexcept>

#include "shading/models.h"

namespace castline::shading::simd {
namespace {

struct Clone {
  const char* name;
  LaneKernels (*kernels)();
};

constexpr Clone clones[] = {{"reference", reference_kernels},
                            {"sse2", sse2_kernels},
                            {"avx2", avx2_kernels},
                            {"avx512f", avx512_kernels}};
constexpr int clone_count = sizeof(clones) / sizeof(clones[0]);

// Each clone's kernels, filled once.
const LaneKernels& kernels_of(int index) {
  static const LaneKernels table[clone_count] = {clones[0].kernels(), clones[1].kernels(), clones[2].kernels(),
                                                 clones[3].kernels()};
  return table[index];
}

bool cpu_runs(int index) {
  __builtin_cpu_init();
  const std::string name = clones[index].name;
  if (name == "avx2") return __builtin_cpu_supports("avx2");
  if (name == "avx512f") return __builtin_cpu_supports("avx512f");
  return true;
}

int index_of(const std::string& name) {
  for (int i = 0; i < clone_count; ++i)
    if (name == clones[i].name && cpu_runs(i)) return i;
  std::string known;
  for (const std::string& s : supported_clones()) known += (known.empty() ? "" : ", ") + s;
  throw std::invalid_argument("shading clone '" + name + "': not one this CPU runs (it runs: " + known + ")");
}

// The first choice: CASTLINE_SHADING_CLONE, else the widest clone the CPU runs.
int first_choice() {
  if (const char* name = std::getenv("CASTLINE_SHADING_CLONE"); name && *name) {
    try {
      return index_of(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("CASTLINE_SHADING_CLONE: ") + e.what());
    }
  }
  int best = 0;
  for (int i = 0; i < clone_count; ++i)
    if (cpu_runs(i)) best = i;
  return best;
}

std::atomic<int>& choice() {
  static std::atomic<int> chosen{first_choice()};
  return chosen;
}

}  // namespace

std::vector<std::string> supported_clones() {
  std::vector<std::string> names;
  for (int i = 0; i < clone_count; ++i)
    if (cpu_runs(i)) names.emplace_back(clones[i].name);
  return names;
}

void select_clone(const std::string& name) { choice() = index_of(name); }

std::string selected_clone() { return clones[choice().load()].name; }

PhongKernel lane_kernel(int32_t model) {
  if (!has_lanes(model)) return nullptr;
  return kernels_of(choice().load()).of[model];
}

PhongKernel kernel_of(const std::string& name, int32_t model) {
  if (!has_lanes(model)) throw std::invalid_argument("shading model " + std::to_string(model) + " has no lanes");
  return kernels_of(index_of(name)).of[model];
}

}  // namespace castline::shading::simd
