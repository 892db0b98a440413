// The film: weighted samples -> pixels with a tent or Gaussian filter (castline.film.resolve).
//
//   I(p) = sum_q sum_s f(x_qs - c_p) a_s L_qs  /  sum_q sum_s f(x_qs - c_p) a_s
//
// over the pixels q within `reach` of p and their samples s (README, "The film"); pixels at the
// border are normalised by the weights that exist.  The box filter stays in Python (a weighted sum).
#pragma once

#include <cstdint>

#include "sampling/pattern.h"

namespace castline::film {

// The samples of one frame of height rows: colours (count, rows, width, 3) float64, ordered (sample, row, col),
// of its rows row0 .. row0 + rows - 1 (a band and the margin its filter reaches; rows = height: the whole frame).
struct SampleFrame {
  const double* colors;
  int64_t count, height, width;
  int64_t row0, rows;

  const double* color(int64_t s, int64_t j, int64_t i) const {
    return colors + ((s * rows + j - row0) * width + i) * 3;
  }
};

// The output rows first .. first + count - 1 of the frame; image holds them alone.
struct OutputRows {
  int64_t first, count;
};

// A separable filter: its profile code (filters.h), radius in pixels, and how many pixels it reaches.
struct Reconstruction {
  int64_t code;
  double radius;
  int64_t reach;
};

// image (out.count, width, 3) float64 from the frame's samples, weighted by the pattern's weights (count,):
// the output rows `out`, whose source rows within reach the frame's samples must hold.
void resolve_filtered(const SampleFrame& frame, const sampling::PatternArguments& pattern, const double* weights,
                      const Reconstruction& filter, const OutputRows& out, double* image, int threads);

}  // namespace castline::film
