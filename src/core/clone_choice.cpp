// The CPU's features (GCC's __builtin_cpu_supports) and a family's one choice of clone.
#include "clone_choice.h"

#include <cstdlib>
#include <stdexcept>

namespace castline {
namespace {

bool cpu_runs(int index) {
  __builtin_cpu_init();
  const std::string name = clone_names[index];
  if (name == "avx2") return __builtin_cpu_supports("avx2");
  if (name == "avx512f") return __builtin_cpu_supports("avx512f");
  return true;
}

}  // namespace

std::vector<std::string> clones_this_cpu_runs() {
  std::vector<std::string> names;
  for (int i = 0; i < clone_count; ++i)
    if (cpu_runs(i)) names.emplace_back(clone_names[i]);
  return names;
}

CloneChoice::CloneChoice(const char* family, const char* variable)
    : family_(family), chosen_(first_choice(variable)) {}

int CloneChoice::index_of(const std::string& name) const {
  for (int i = 0; i < clone_count; ++i)
    if (name == clone_names[i] && cpu_runs(i)) return i;
  std::string known;
  for (const std::string& s : clones_this_cpu_runs()) known += (known.empty() ? "" : ", ") + s;
  throw std::invalid_argument(std::string(family_) + " clone '" + name + "': not one this CPU runs (it runs: " +
                              known + ")");
}

int CloneChoice::first_choice(const char* variable) const {
  if (const char* name = std::getenv(variable); name && *name) {
    try {
      return index_of(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(variable) + ": " + e.what());
    }
  }
  int best = 0;
  for (int i = 0; i < clone_count; ++i)
    if (cpu_runs(i)) best = i;
  return best;
}

}  // namespace castline
