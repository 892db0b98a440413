// Each face's unit geometric normal, and whether it has no area (castline.world.build_world).
//
// The normal is e1 x e2 over its length, e1 = p1 - p0 and e2 = p2 - p0, in float64 and in numpy's order
// (np.cross, then np.linalg.norm's x, y, z sum).  A face has no area where that length is not above
// `degenerate_area` times its longest edge's squared length, summed x, y, z in order: a sliver's cross
// product vanishes against its size, whatever its scale.  Such a face's normal is zero.
#pragma once

#include <cstdint>

namespace castline::world {

// face_normals (F, 3) and degenerate (F,) of the faces (F, 3) over positions (V, 3); on `threads` threads.
void face_geometry(const double* positions, const int32_t* faces, int64_t count, double degenerate_area,
                   double* face_normals, bool* degenerate, int threads);

}  // namespace castline::world
