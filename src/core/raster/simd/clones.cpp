// The clone table, the CPU's features (GCC's __builtin_cpu_supports) and the one choice.
#include "raster/simd/clones.h"

#include <atomic>
#include <cstdlib>
#include <stdexcept>

namespace castline::raster::simd {
namespace {

struct Clone {
  const char* name;
  const char* feature;  // what the CPU must support (__builtin_cpu_supports), or null: every x86-64
  Kernels kernels;
};

const Clone clones[] = {
    {"reference", nullptr, {scanline_reference, lee_reference, rebuild_reference}},
    {"sse2", nullptr, {scanline_sse2, lee_sse2, rebuild_sse2}},
    {"avx2", "avx2", {scanline_avx2, lee_avx2, rebuild_avx2}},
    {"avx512f", "avx512f", {scanline_avx512, lee_avx512, rebuild_avx512}}};
constexpr int clone_count = sizeof(clones) / sizeof(clones[0]);

bool cpu_runs(int index) {
  __builtin_cpu_init();
  const std::string feature = clones[index].feature ? clones[index].feature : "";
  if (feature == "avx2") return __builtin_cpu_supports("avx2");
  if (feature == "avx512f") return __builtin_cpu_supports("avx512f");
  return true;
}

int index_of(const std::string& name) {
  for (int i = 0; i < clone_count; ++i)
    if (name == clones[i].name && cpu_runs(i)) return i;
  std::string known;
  for (const std::string& s : supported_clones()) known += (known.empty() ? "" : ", ") + s;
  throw std::invalid_argument("raster clone '" + name + "': not one this CPU runs (it runs: " + known + ")");
}

// The first choice: CASTLINE_RASTER_CLONE, else the widest clone the CPU runs.
int first_choice() {
  if (const char* name = std::getenv("CASTLINE_RASTER_CLONE"); name && *name) {
    try {
      return index_of(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("CASTLINE_RASTER_CLONE: ") + e.what());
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

const Kernels& kernels() { return clones[choice().load()].kernels; }

}  // namespace castline::raster::simd
