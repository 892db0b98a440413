// The batch: shade_samples' tiles gathered (tile_gather.h), their vector lanes kept per object.
#include "shading/simd/phong_batch.h"

#include <algorithm>

#include "shading/simd/phong_tile.h"
#include "shading/tile_gather.h"

namespace castline::shading::simd {

PhongBatch gather_phong_batch(const SampleRows& rows, const ShadingMesh& mesh, const Lighting& lighting,
                              int32_t model) {
  PhongBatch batch;
  batch.model = model;
  SampleTile tile;
  PhongLanes in;
  const SampleTextures none{nullptr, 1.0};
  for (int64_t lo = 0; lo < rows.n; lo += tile_size) {
    gather_tile(rows, lo, std::min(rows.n, lo + tile_size), mesh, lighting, tile);
    bool vector[tile_size];
    for (int64_t k = 0; k < tile.count; ++k)
      vector[k] = vector_lane(tile, k, lighting, none) && lighting.model_of(tile.material[k]) == model;
    for_each_object(tile, vector, in, [&](int32_t obj, const PhongLanes& lanes, const int64_t*) {
      batch.object.push_back(obj);
      batch.lanes.push_back(lanes);
      batch.hits += lanes.count;
      if (lanes.count > batch.lanes[batch.fullest].count) batch.fullest = batch.lanes.size() - 1;
    });
  }
  return batch;
}

double shade_phong_batch(const PhongBatch& batch, const ShadingMesh& mesh, const Lighting& lighting,
                         PhongKernel kernel, bool hot) {
  LaneColors colors;
  double red = 0.0;
  for (size_t call = 0; call < batch.lanes.size(); ++call) {
    const size_t i = hot ? batch.fullest : call;
    kernel(phong_object(lighting, batch.object[i]), mesh, batch.lanes[i], colors);
    for (int64_t j = 0; j < batch.lanes[i].count; ++j) red += colors.r[j];
  }
  return red;
}

}  // namespace castline::shading::simd
