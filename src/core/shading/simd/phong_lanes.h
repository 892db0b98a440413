// The lanes: one object's samples of a tile under Phong shading, structure of arrays, its constants
// hoisted, no textures, for the classic model (phong_body.h) and for every BRDF model but the mirror
// (physical_body.h).  The same arithmetic as classic_shade and physical_shade after shading_normal, lane
// by lane, so every lane's colour is the same double as the per-sample path's.
//
// Each body is compiled several ways: the scalar reference (one lane at a time, -fno-tree-vectorize)
// and the vector clones (SSE2, AVX2, AVX-512); clones.h picks one at load.
#pragma once

#include <cstdint>

#include "shading/context.h"
#include "shading/interpolation.h"
#include "shading/models.h"
#include "shading/tile.h"

namespace castline::shading::simd {

// What every lane of one object shares: its lighting space, eye, lights and classic material row.
struct PhongObject {
  bool in_world;                   // the lighting space is the world (no transform)
  const double* space_from_world;  // (4, 4)
  const double* normal_matrix;     // (3, 3)
  bool constant_eye;               // eye = "constant": eye_direction for every lane
  const double* eye_direction;     // (3,)
  const double* light_dirs;        // (lights, 3) this object's, lighting space
  const double* light_colors;      // (lights, 3)
  int64_t lights;
  const double* material;          // ka (3), kd (3), ks (3), spec; or the BRDF model's parameter row
  int64_t row_width;               // the row's columns
  const double* ambient;           // (3,), or null
};

// The lanes' inputs (tile.h): one object's lanes of a tile, gathered, or the tile's own.
using PhongLanes = LaneInputs;

struct LaneColors {
  alignas(64) double r[tile_size], g[tile_size], b[tile_size];
};

// The models with lanes: all but the mirror (a delta lobe: it shows the environment, per sample).
inline bool has_lanes(int32_t model) { return model >= classic && model <= disney && model != mirror; }

using PhongKernel = void (*)(const PhongObject&, const ShadingMesh&, const PhongLanes&, LaneColors&);

inline constexpr int32_t model_count = disney + 1;

// One clone's kernel of each model id (models.h), null where the model has no lanes.
struct LaneKernels {
  PhongKernel of[model_count];
};

// Each clone's kernels: the scalar reference (phong_reference.cpp), SSE2, AVX2, AVX-512 (phong_clones.cpp).
LaneKernels reference_kernels();
LaneKernels sse2_kernels();
LaneKernels avx2_kernels();
LaneKernels avx512_kernels();

}  // namespace castline::shading::simd
