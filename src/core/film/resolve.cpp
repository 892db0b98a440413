// The film equation with a tent or Gaussian filter, one output row at a time.
//
// Each source sample's offset (fixed, or jittered per pixel) is computed once per output row and
// spread over the row's pixels within reach.  The sums run in the order of the numba kernel this
// replaced (source row, source column, sample), so images are bit for bit the same.
#include "film/resolve.h"

#include <algorithm>
#include <vector>

#include "film/filters.h"
#include "threads.h"

namespace castline::film {
namespace {

constexpr int64_t tile_rows = 4;  // output rows per task: a fixed tiling, so threads never change a result

// One output row's running sums: colour (width, 3) and weight (width,).
struct RowSums {
  std::vector<double> total, norm;

  explicit RowSums(int64_t width) : total(width * 3), norm(width) {}

  void clear() {
    std::fill(total.begin(), total.end(), 0.0);
    std::fill(norm.begin(), norm.end(), 0.0);
  }
};

// Spread sample s of source pixel (ii, jj) over output row j: weight f(x - c) for each pixel i in reach.
void spread_sample(const SampleFrame& frame, const sampling::PatternArguments& pattern, const double* weights,
                   const Reconstruction& filter, int64_t s, int64_t ii, int64_t jj, int64_t j, RowSums& sums) {
  const sampling::Offset o = sampling::sample_offset(pattern, s, ii, jj, frame.width);
  const double x = static_cast<double>(ii) + o.x, y = static_cast<double>(jj) + o.y;  // pixel centres: integers
  const double wy = profile(filter.code, filter.radius, y - static_cast<double>(j)) * weights[s];
  if (wy == 0.0) return;
  const double* color = frame.color(s, jj, ii);
  const int64_t first = std::max<int64_t>(0, ii - filter.reach), last = std::min(frame.width, ii + filter.reach + 1);
  for (int64_t i = first; i < last; ++i) {
    const double f = wy * profile(filter.code, filter.radius, x - static_cast<double>(i));
    if (f == 0.0) continue;
    sums.norm[i] += f;
    for (int c = 0; c < 3; ++c) sums.total[i * 3 + c] += f * color[c];
  }
}

// Output row j: the samples of the source rows within reach, normalised by the weight that reached each pixel.
void resolve_row(const SampleFrame& frame, const sampling::PatternArguments& pattern, const double* weights,
                 const Reconstruction& filter, int64_t j, RowSums& sums, double* row) {
  sums.clear();
  const int64_t first = std::max<int64_t>(0, j - filter.reach), last = std::min(frame.height, j + filter.reach + 1);
  for (int64_t jj = first; jj < last; ++jj)
    for (int64_t ii = 0; ii < frame.width; ++ii)
      for (int64_t s = 0; s < frame.count; ++s) spread_sample(frame, pattern, weights, filter, s, ii, jj, j, sums);
  for (int64_t i = 0; i < frame.width; ++i)
    for (int c = 0; c < 3; ++c) row[i * 3 + c] = sums.total[i * 3 + c] / sums.norm[i];
}

}  // namespace

void resolve_filtered(const SampleFrame& frame, const sampling::PatternArguments& pattern, const double* weights,
                      const Reconstruction& filter, const OutputRows& out, double* image, int threads) {
  run_tiles(out.count, tile_rows, threads, [&](int64_t lo, int64_t hi) {
    RowSums sums(frame.width);
    for (int64_t j = lo; j < hi; ++j)
      resolve_row(frame, pattern, weights, filter, out.first + j, sums, image + j * frame.width * 3);
  });
}

}  // namespace castline::film
