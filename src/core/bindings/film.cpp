// castline._core's film functions (src/core/film/).
#include <nanobind/nanobind.h>

#include <algorithm>

#include "bindings/arrays.h"
#include "bindings/module.h"
#include "film/filters.h"
#include "film/resolve.h"

namespace castline::bindings {
namespace {

using namespace nb::literals;

void resolve_filtered(In<double, nb::shape<-1, -1, -1, 3>> samples, In<double, nb::shape<-1, 2>> offsets,
                      In<int64_t, nb::shape<-1, 2>> jitter_first, In<int64_t, nb::shape<-1, 2>> jitter_count,
                      int64_t seed, In<double, nb::shape<-1>> weights, int64_t code, double radius, int64_t reach,
                      Out<double, nb::shape<-1, -1, 3>> image, int threads, int64_t frame_height, int64_t row0,
                      int64_t first_row) {
  const auto held = static_cast<int64_t>(samples.shape(1)), out_rows = static_cast<int64_t>(image.shape(0));
  const int64_t height = frame_height >= 0 ? frame_height : held;
  const castline::film::SampleFrame frame{samples.data(), static_cast<int64_t>(samples.shape(0)), height,
                                          static_cast<int64_t>(samples.shape(2)), row0, held};
  const auto pattern = pattern_arguments(offsets, jitter_first, jitter_count, seed, frame.count);
  require(static_cast<int64_t>(weights.shape(0)) == frame.count, "weights: one per sample");
  require(static_cast<int64_t>(image.shape(1)) == frame.width, "image: (rows, width, 3) of the samples' frame");
  require(reach >= 0 && radius > 0.0, "reach >= 0 and radius > 0");
  // every source row within reach of an output row must be held
  require(first_row >= 0 && first_row + out_rows <= height && row0 <= std::max<int64_t>(0, first_row - reach) &&
              std::min(height, first_row + out_rows + reach) <= row0 + held,
          "row0, first_row: the samples hold every row within reach of the output rows");
  nb::gil_scoped_release release;
  castline::film::resolve_filtered(frame, pattern, weights.data(), {code, radius, reach}, {first_row, out_rows},
                                   image.data(), threads);
}

void filter_profile(int64_t code, double radius, In<double, nb::shape<-1>> u, Out<double, nb::shape<-1>> out) {
  require(out.shape(0) == u.shape(0), "out: one value per offset");
  nb::gil_scoped_release release;
  castline::film::profile_array(code, radius, u.data(), out.data(), static_cast<int64_t>(u.shape(0)));
}

}  // namespace

void bind_film(nb::module_& m) {
  m.def("resolve_filtered", &resolve_filtered, "samples"_a.noconvert(), "offsets"_a.noconvert(),
        "jitter_first"_a.noconvert(), "jitter_count"_a.noconvert(), "seed"_a, "weights"_a.noconvert(), "code"_a,
        "radius"_a, "reach"_a, "image"_a.noconvert(), "threads"_a, "frame_height"_a = -1, "row0"_a = 0,
        "first_row"_a = 0,
        "The film equation with a tent or Gaussian filter into image (rows, width, 3) float64 "
        "(castline.film.resolve; src/core/film/resolve.h): the output rows first_row .. of a frame of "
        "frame_height rows (-1: the samples' own), from samples holding its rows row0 ...");
  m.def("filter_profile", &filter_profile, "code"_a, "radius"_a, "u"_a.noconvert(), "out"_a.noconvert(),
        "out[n] = the 1-D profile of filter code at offset u[n] pixels (src/core/film/filters.h).");
}

}  // namespace castline::bindings
