// Which instruction-set clone of a family of vectorised kernels runs: "reference" (scalar), "sse2", "avx2"
// or "avx512f".  The first choice is the clone an environment variable names, else the widest the CPU
// runs; select changes it (tests and benchmarks run each clone in turn).  One per family (raster/simd,
// raycast/simd, shading/simd), each indexing its own kernel table in clone_names' order.
#pragma once

#include <atomic>
#include <string>
#include <vector>

namespace castline {

inline constexpr int clone_count = 4;

// The clones, narrowest first: the index of a clone in every family's kernel table.
inline constexpr const char* clone_names[clone_count] = {"reference", "sse2", "avx2", "avx512f"};

// The clones this CPU runs, narrowest first (the reference and SSE2 always).
std::vector<std::string> clones_this_cpu_runs();

class CloneChoice {
 public:
  // family: the name errors give ("raster"); variable: the environment variable of the first choice.
  // std::invalid_argument, prefixed with the variable, when it names no clone this CPU runs.
  CloneChoice(const char* family, const char* variable);

  // The index of clone `name`; std::invalid_argument when it is no clone or the CPU lacks it.
  int index_of(const std::string& name) const;

  void select(const std::string& name) { chosen_ = index_of(name); }
  int index() const { return chosen_.load(); }
  std::string selected() const { return clone_names[index()]; }

 private:
  int first_choice(const char* variable) const;

  const char* family_;
  std::atomic<int> chosen_;
};

}  // namespace castline
