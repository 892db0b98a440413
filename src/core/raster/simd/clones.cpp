// The rasterizer's clone table and its one choice (clone_choice.h).
#include "raster/simd/clones.h"

#include "clone_choice.h"

namespace castline::raster::simd {
namespace {

// Each clone's kernels, in clone_names' order.
const Kernels tables[clone_count] = {{scanline_reference, lee_reference, rebuild_reference},
                                     {scanline_sse2, lee_sse2, rebuild_sse2},
                                     {scanline_avx2, lee_avx2, rebuild_avx2},
                                     {scanline_avx512, lee_avx512, rebuild_avx512}};

CloneChoice& choice() {
  static CloneChoice chosen("raster", "CASTLINE_RASTER_CLONE");
  return chosen;
}

}  // namespace

std::vector<std::string> supported_clones() { return clones_this_cpu_runs(); }

void select_clone(const std::string& name) { choice().select(name); }

std::string selected_clone() { return choice().selected(); }

const Kernels& kernels() { return tables[choice().index()]; }

}  // namespace castline::raster::simd
