// Scan-line spans: corners sorted by y; the long edge joins top and bottom (opposite the middle corner),
// the short edge switches at the middle corner's row.
//
// Each span end is the exact integer ceiling (or floor) of where an edge function plus its bias turns
// non-negative, so the spans hold exactly the samples LEE covers.  A fixed pattern's spans are drawn
// by the vectorised kernels (simd/cover_body.h).  Jittered, a row's span holds every step its samples
// can take (a superset) and each sample is then tested on its own, here.
#include <algorithm>

#include "raster/coverage.h"
#include "raster/simd/clones.h"

namespace castline::raster {
namespace {

struct Corners {
  int top, mid, bottom;
  int64_t y_mid;
};

// The corners' order in y (equal ys keep their index order).
Corners sorted_by_y(const SnappedTriangle& v) {
  const int64_t* ys = v.y;
  int top = 0, mid = 1, bottom = 2;
  if (ys[mid] < ys[top]) std::swap(top, mid);
  if (ys[bottom] < ys[mid]) std::swap(mid, bottom);
  if (ys[mid] < ys[top]) std::swap(top, mid);
  return {top, mid, bottom, ys[mid]};
}

struct Span {
  int64_t lo, hi;  // inclusive; empty when lo > hi
};

// Row j's span: the upper half between the long edge and the edge opposite the bottom corner, the lower
// half between the long edge and the edge opposite the top corner, the middle row all three.
Span row_span(const Coverage& c, const Corners& corners, int64_t py) {
  const StepRange& q = c.q;
  Span span{c.i0, c.i1};
  for (int e = 0; e < 3; ++e) {
    if ((py + q.y_hi < corners.y_mid && e == corners.top) || (py + q.y_lo > corners.y_mid && e == corners.bottom))
      continue;
    const Edge& edge = c.edges.e[e];
    // the edge at the row's start, at the steps that reach furthest inside
    const int64_t rest = edge.b * py + edge.c + edge.bias + std::max(edge.b * q.y_lo, edge.b * q.y_hi) +
                         std::max(edge.a * q.x_lo, edge.a * q.x_hi);
    if (edge.a > 0)
      span.lo = std::max(span.lo, ceil_div(-rest, subpixel * edge.a));
    else if (edge.a < 0)
      span.hi = std::min(span.hi, floor_div(rest, -subpixel * edge.a));
    else if (rest < 0)
      span.hi = span.lo - 1;
  }
  return span;
}

}  // namespace

void cover_scanline(const Coverage& c, const Canvas& canvas) {
  if (!canvas.pattern.jittered()) return simd::kernels().scanline(c, canvas);
  const Corners corners = sorted_by_y(c.corners);
  for (int64_t j = c.j0; j <= c.j1; ++j) {
    const int64_t py = subpixel * j;
    const Span span = row_span(c, corners, py);
    for (int64_t i = span.lo; i <= span.hi; ++i) {
      const sampling::Steps q = sampling::jitter_steps(canvas.pattern, c.s, i, j, canvas.buffers.width);
      if (!c.edges.covers(subpixel * i + q.x, py + q.y)) continue;
      const double z = c.z0 + c.plane.gx * (static_cast<double>(i) + c.cx + step_pixels(q.x) - c.plane.x0) +
                       c.plane.gy * (static_cast<double>(j) + c.cy + step_pixels(q.y) - c.plane.y0);
      depth_test(canvas.buffers, canvas.buffers.index(c.s, j, i), z, c.t, canvas.rule);
    }
  }
}

}  // namespace castline::raster
