// The shading pass, one tile at a time: misses get the background; hits are gathered into the tile
// (object, face, mode, material, attribute weights, position, eye), then shaded: flat and Gouraud blend
// their corner colours, Phong shades its interpolated normal through the one dispatch point.
#include "shading/samples.h"

#include <algorithm>
#include <vector>

#include "shading/physical.h"
#include "shading/simd/phong_tile.h"
#include "shading/textured.h"
#include "shading/tile.h"
#include "shading/tile_gather.h"

namespace castline::shading {
namespace {

template <typename T>
void write(T* out, int64_t s, const Rgb& c) {
  T* o = out + 3 * s;
  o[0] = static_cast<T>(c.r), o[1] = static_cast<T>(c.g), o[2] = static_cast<T>(c.b);
}

// The flat face colour (mode 0) or the Gouraud blend of its corners (1), times the texture's colour t.
Rgb corner_blend(const FaceColors& faces, int64_t f, int32_t mode, double w0, double w1, double w2, const Rgb& t) {
  const double* c = faces.corner_colors + 9 * faces.face_slot[f];
  double k0 = 1.0, k1 = 0.0, k2 = 0.0;
  if (mode != 0) k0 = w0, k1 = w1, k2 = w2;
  return {t.r * (k0 * c[0] + k1 * c[3] + k2 * c[6]), t.g * (k0 * c[1] + k1 * c[4] + k2 * c[7]),
          t.b * (k0 * c[2] + k1 * c[5] + k2 * c[8])};
}

// Sample k of the tile: flat and Gouraud from the corner colours (only a colour texture acts there, the
// others need per-sample normals), Phong through the dispatch with its textured material row.
Rgb shade_one(const SampleTile& tile, int64_t k, const SampleRows& rows, const ShadingMesh& mesh,
              const FaceColors& faces, const Lighting& lighting, const SampleTextures& textures, double* scratch) {
  const LaneInputs& in = tile.lanes;
  const int64_t s = tile.row[k], f = in.face[k], m = tile.material[k];
  const int32_t obj = tile.obj[k], mode = tile.mode[k];
  const Weights w{in.w0[k], in.w1[k], in.w2[k]};
  const double p[3] = {in.px[k], in.py[k], in.pz[k]};
  const double* b = rows.bary + 3 * s;
  const double* d = rows.bary_derivatives ? rows.bary_derivatives + 4 * s : nullptr;
  const int64_t* slot = textures.table ? textures.table->slot(m) : nullptr;
  if (mode != 2) {
    Rgb t{1.0, 1.0, 1.0};
    if (slot && slot[textures::slot_columns::color] >= 0) {
      const SampleUv uv = sample_uv(f, w, b[0], b[1], b[2], d, textures.footprint, mesh);
      t = textures::sample(*textures.table, slot[textures::slot_columns::color], obj, uv.u, uv.v, p,
                           {uv.dudx, uv.dvdx, uv.dudy, uv.dvdy});
    }
    return corner_blend(faces, f, mode, w.w0, w.w1, w.w2, t);
  }
  Vec3 n = shading_normal(f, w, mesh);
  Vec3 tangent{0.0, 0.0, 0.0};
  if (mesh.frames) tangent = {mesh.frames[6 * f], mesh.frames[6 * f + 1], mesh.frames[6 * f + 2]};
  const double* row = lighting.params + lighting.row_width * m;
  if (slot && any_texture(slot)) {
    const SampleUv uv = sample_uv(f, w, b[0], b[1], b[2], d, textures.footprint, mesh);
    std::copy(row, row + lighting.row_width, scratch);
    n = textured_sample(*textures.table, m, f, obj, uv, p, n, mesh, scratch);
    row = scratch;
  }
  const double eye[3] = {in.ex[k], in.ey[k], in.ez[k]};
  return shade_point(lighting, {p[0], p[1], p[2]}, n, tangent, obj, m, row, eye);
}

}  // namespace

template <typename T>
void shade_samples(const SampleRows& rows, const ShadingMesh& mesh, const FaceColors& faces, const Lighting& lighting,
                   const SampleTextures& textures, T* out) {
  const Rgb background{faces.background[0], faces.background[1], faces.background[2]};
  std::vector<double> scratch(lighting.row_width);  // a textured material row
  SampleTile tile;
  for (int64_t lo = 0; lo < rows.n; lo += tile_size) {
    const int64_t hi = std::min(rows.n, lo + tile_size);
    for (int64_t s = lo; s < hi; ++s)
      if (rows.object_id[s] < 0) write(out, s, background);
    gather_tile(rows, lo, hi, mesh, lighting, tile);
    bool vector[tile_size];
    for (int64_t k = 0; k < tile.count; ++k) vector[k] = simd::vector_lane(tile, k, lighting, textures);
    simd::shade_classic_phong(tile, vector, mesh, lighting, out);
    for (int64_t k = 0; k < tile.count; ++k)
      if (!vector[k]) write(out, tile.row[k], shade_one(tile, k, rows, mesh, faces, lighting, textures, scratch.data()));
  }
}

template void shade_samples<float>(const SampleRows&, const ShadingMesh&, const FaceColors&, const Lighting&,
                                   const SampleTextures&, float*);
template void shade_samples<double>(const SampleRows&, const ShadingMesh&, const FaceColors&, const Lighting&,
                                    const SampleTextures&, double*);

void shade_points(int64_t n, const double* points, const double* normals, const double* tangents, const int32_t* obj,
                  const Lighting& lighting, double* out) {
  for (int64_t s = 0; s < n; ++s) {
    const int64_t m = lighting.material(obj[s]);
    const double *p = points + 3 * s, *nn = normals + 3 * s, *t = tangents + 3 * s;
    const Rgb c = shade_point(lighting, {p[0], p[1], p[2]}, {nn[0], nn[1], nn[2]}, {t[0], t[1], t[2]}, obj[s], m,
                              lighting.params + lighting.row_width * m,
                              lighting.object(obj[s]) + object_columns::eye_point);
    write(out, s, c);
  }
}

}  // namespace castline::shading
