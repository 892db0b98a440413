// The tile's gather: attribute weights, position and eye per hit.
#include "shading/tile_gather.h"

namespace castline::shading {

void gather_tile(const SampleRows& rows, int64_t lo, int64_t hi, const ShadingMesh& mesh, const Lighting& lighting,
                 SampleTile& tile) {
  tile.count = 0;
  for (int64_t s = lo; s < hi; ++s) {
    const int32_t obj = rows.object_id[s];
    if (obj < 0) continue;
    const int64_t k = tile.count++;
    const int64_t f = mesh.face_offset[obj] + rows.prim_id[s];
    const double* b = rows.bary + 3 * s;
    const double* p = rows.world_position + 3 * s;
    const Weights w = vertex_weights(b[0], b[1], b[2], f, mesh);
    tile.row[k] = s, tile.obj[k] = obj, tile.lanes.face[k] = f, tile.mode[k] = mesh.object_mode[obj];
    tile.material[k] = lighting.material(obj);
    tile.lanes.w0[k] = w.w0, tile.lanes.w1[k] = w.w1, tile.lanes.w2[k] = w.w2;
    tile.lanes.px[k] = p[0], tile.lanes.py[k] = p[1], tile.lanes.pz[k] = p[2];
    const double* eye = lighting.object(obj) + object_columns::eye_point;
    if (rows.eye_points) {
      const double* e = rows.eye_points + 3 * s;
      Vec3 q{e[0], e[1], e[2]};
      if (lighting.object(obj)[object_columns::in_world] == 0.0) q = affine4(lighting.space_from_world + 16 * obj, q.x, q.y, q.z, 1.0);
      tile.lanes.ex[k] = q.x, tile.lanes.ey[k] = q.y, tile.lanes.ez[k] = q.z;
    } else {
      tile.lanes.ex[k] = eye[0], tile.lanes.ey[k] = eye[1], tile.lanes.ez[k] = eye[2];
    }
  }
}

}  // namespace castline::shading
