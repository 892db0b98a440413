// castline._core's world and sampling functions (src/core/world/, src/core/sampling/).
#include <nanobind/nanobind.h>

#include "bindings/arrays.h"
#include "bindings/module.h"
#include "sampling/pattern.h"
#include "world/dropped_faces.h"
#include "world/face_geometry.h"

namespace castline::bindings {
namespace {

using namespace nb::literals;

void dropped_faces(In<double, nb::shape<-1, 3>> positions, In<int32_t, nb::shape<-1, 3>> faces,
                   In<double, nb::shape<-1, 3>> face_normals, In<bool, nb::shape<-1>> degenerate,
                   In<int32_t, nb::shape<-1>> face_object, In<bool, nb::shape<-1>> closed, In<double, nb::shape<3>> eye,
                   Out<bool, nb::shape<-1>> out, int threads) {
  const auto n = static_cast<int64_t>(faces.shape(0));
  require(face_normals.shape(0) == faces.shape(0) && degenerate.shape(0) == faces.shape(0) &&
              face_object.shape(0) == faces.shape(0) && out.shape(0) == faces.shape(0),
          "face_normals, degenerate, face_object, out: one per face");
  nb::gil_scoped_release release;
  castline::world::dropped_faces({positions.data(), faces.data(), face_normals.data(), degenerate.data(),
                                  face_object.data(), n},
                                 closed.data(), eye.data(), out.data(), threads);
}

void face_geometry(In<double, nb::shape<-1, 3>> positions, In<int32_t, nb::shape<-1, 3>> faces, double degenerate_area,
                   Out<double, nb::shape<-1, 3>> face_normals, Out<bool, nb::shape<-1>> degenerate, int threads) {
  require(face_normals.shape(0) == faces.shape(0) && degenerate.shape(0) == faces.shape(0),
          "face_normals, degenerate: one per face");
  nb::gil_scoped_release release;
  castline::world::face_geometry(positions.data(), faces.data(), static_cast<int64_t>(faces.shape(0)),
                                 degenerate_area, face_normals.data(), degenerate.data(), threads);
}

void sample_offsets(In<double, nb::shape<-1, 2>> offsets, In<int64_t, nb::shape<-1, 2>> jitter_first,
                    In<int64_t, nb::shape<-1, 2>> jitter_count, int64_t seed, In<int64_t, nb::shape<-1>> sample,
                    In<int64_t, nb::shape<-1>> col, In<int64_t, nb::shape<-1>> row, int64_t width,
                    Out<double, nb::shape<-1, 2>> out) {
  const auto n = static_cast<int64_t>(sample.shape(0));
  require(col.shape(0) == sample.shape(0) && row.shape(0) == sample.shape(0) && out.shape(0) == sample.shape(0),
          "sample, col, row, out: one per sample asked for");
  const auto pattern =
      pattern_arguments(offsets, jitter_first, jitter_count, seed, static_cast<int64_t>(offsets.shape(0)));
  nb::gil_scoped_release release;
  for (int64_t q = 0; q < n; ++q) {
    const auto o = castline::sampling::sample_offset(pattern, sample.data()[q], col.data()[q], row.data()[q], width);
    out.data()[2 * q] = o.x, out.data()[2 * q + 1] = o.y;
  }
}

}  // namespace

void bind_world(nb::module_& m) {
  m.def("dropped_faces", &dropped_faces, "positions"_a.noconvert(), "faces"_a.noconvert(), "face_normals"_a.noconvert(),
        "degenerate"_a.noconvert(), "face_object"_a.noconvert(), "closed"_a.noconvert(), "eye"_a.noconvert(),
        "out"_a.noconvert(), "threads"_a,
        "out[f]: face f has no area, or is a back face of a closed object seen from eye "
        "(castline.world.dropped_faces; src/core/world/dropped_faces.h).");
  m.def("face_geometry", &face_geometry, "positions"_a.noconvert(), "faces"_a.noconvert(), "degenerate_area"_a,
        "face_normals"_a.noconvert(), "degenerate"_a.noconvert(), "threads"_a,
        "face_normals[f], degenerate[f]: face f's unit geometric normal (zero without area), and whether its "
        "doubled area is not above degenerate_area times its longest edge squared "
        "(castline.world.build_world; src/core/world/face_geometry.h).");
  m.def("sample_offsets", &sample_offsets, "offsets"_a.noconvert(), "jitter_first"_a.noconvert(),
        "jitter_count"_a.noconvert(), "seed"_a, "sample"_a.noconvert(), "col"_a.noconvert(), "row"_a.noconvert(),
        "width"_a, "out"_a.noconvert(),
        "out[q]: where sample sample[q] of pixel (col[q], row[q]) lies from its integer grid point "
        "(castline.sampling.offsets_at; src/core/sampling/pattern.h).");
}

}  // namespace castline::bindings
