// The tile's gather: attribute weights, position and eye per hit.
#include "shading/tile_gather.h"

namespace castline::shading {

namespace {

// What a tile's hits of one object share, looked up once per run of that object's hits.
struct ObjectLookups {
  int32_t obj = -1;
  int64_t first_face = 0, material = 0;
  int32_t mode = 0;
  const double* eye = nullptr;              // the object's eye point, lighting space
  const double* space_from_world = nullptr;  // null where the lighting space is the world

  ObjectLookups() = default;  // none yet: obj -1 matches no hit
  ObjectLookups(int32_t o, const ShadingMesh& mesh, const Lighting& lighting)
      : obj(o), first_face(mesh.face_offset[o]), material(lighting.material(o)), mode(mesh.object_mode[o]),
        eye(lighting.object(o) + object_columns::eye_point),
        space_from_world(lighting.object(o)[object_columns::in_world] == 0.0 ? lighting.space_from_world + 16 * o
                                                                             : nullptr) {}
};

}  // namespace

void gather_tile(const SampleRows& rows, int64_t lo, int64_t hi, const ShadingMesh& mesh, const Lighting& lighting,
                 SampleTile& tile) {
  int64_t count = 0;
  ObjectLookups object;
  for (int64_t s = lo; s < hi; ++s) {
    const int32_t obj = rows.object_id[s];
    if (obj < 0) continue;
    if (obj != object.obj) object = ObjectLookups(obj, mesh, lighting);
    const int64_t k = count++;
    const int64_t f = object.first_face + rows.prim_id[s];
    const double* b = rows.bary + 3 * s;
    const double* p = rows.world_position + 3 * s;
    const Weights w = vertex_weights(b[0], b[1], b[2], f, mesh);
    tile.row[k] = s, tile.obj[k] = obj, tile.lanes.face[k] = f, tile.mode[k] = object.mode;
    tile.material[k] = object.material;
    tile.lanes.w0[k] = w.w0, tile.lanes.w1[k] = w.w1, tile.lanes.w2[k] = w.w2;
    tile.lanes.px[k] = p[0], tile.lanes.py[k] = p[1], tile.lanes.pz[k] = p[2];
    if (rows.eye_points) {
      const double* e = rows.eye_points + 3 * s;
      Vec3 q{e[0], e[1], e[2]};
      if (object.space_from_world) q = affine4(object.space_from_world, q.x, q.y, q.z, 1.0);
      tile.lanes.ex[k] = q.x, tile.lanes.ey[k] = q.y, tile.lanes.ez[k] = q.z;
    } else {
      tile.lanes.ex[k] = object.eye[0], tile.lanes.ey[k] = object.eye[1], tile.lanes.ez[k] = object.eye[2];
    }
  }
  tile.count = count;
}

}  // namespace castline::shading
