// A tile's lanes: each object's constants once, its lanes through the clone in use's kernel for its
// model, colours scattered into the output rows.
#include "shading/simd/phong_tile.h"

#include "shading/simd/clones.h"

namespace castline::shading::simd {

PhongObject phong_object(const Lighting& t, int32_t obj) {
  using namespace object_columns;
  const double* row = t.object(obj);
  const int64_t m = t.material(obj);
  return {row[in_world] != 0.0, t.space_from_world + 16 * obj, t.normal_matrix + 9 * obj, t.constant_eye[m] != 0.0,
          row + eye_direction,  t.light_dirs + 3 * (obj * t.lights), t.light_colors, t.lights,
          t.params + t.row_width * m, t.row_width, t.ambient};
}

template <typename T>
void shade_classic_phong(SampleTile& tile, const bool* vector, const ShadingMesh& mesh, const Lighting& lighting,
                         T* out) {
  PhongLanes in;
  LaneColors colors;
  for_each_object(tile, vector, in, [&](int32_t obj, const PhongLanes& lanes, const int64_t* lane_of) {
    lane_kernel(lighting.model_of(lighting.material(obj)))(phong_object(lighting, obj), mesh, lanes, colors);
    for (int64_t j = 0; j < lanes.count; ++j) {
      T* o = out + 3 * tile.row[lane_of[j]];
      o[0] = static_cast<T>(colors.r[j]), o[1] = static_cast<T>(colors.g[j]), o[2] = static_cast<T>(colors.b[j]);
    }
  });
}

template void shade_classic_phong<float>(SampleTile&, const bool*, const ShadingMesh&, const Lighting&, float*);
template void shade_classic_phong<double>(SampleTile&, const bool*, const ShadingMesh&, const Lighting&,
                                          double*);

}  // namespace castline::shading::simd
