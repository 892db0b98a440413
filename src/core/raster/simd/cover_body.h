// The one body of the fixed-pattern coverage kernels (kernels.h), included by cover_reference.cpp and
// cover_clones.cpp only: each compiles it its own way, so it has internal linkage and is always inlined
// into the function that instantiates it.
//
// A fixed pattern's sample s lies on the integer grid of its snapped corners (sample_grid.h), so a
// triangle's samples are whole rows of the buffers.  Each row is found once (scan-line: the span between
// the exact integer bounds of the three edges, stepped from row to row by exact integer division with
// remainder; LEE: the three edge functions over the box, stepped by integer adds), then its samples are
// drawn in one loop over the lanes: the depth of each from the float plane in the scalar code's order,
// the z-buffer's test and write as selections (a sample's old value is written back where it loses),
// no branch on a sample's value.  The modes other than the z-buffer's test draw sample by sample
// through depth_test, as before.  -ffp-contract=off and no fast math: every depth is the scalar code's
// double, every buffer bit the same.
#pragma once

#include <cstdint>

#include "raster/coverage.h"

namespace castline::raster::simd {
namespace {

#define CASTLINE_ROW_LOOP(k, n) _Pragma("GCC ivdep") for (int k = 0; k < (n); ++k)

// floor(rest / d) for rest = rest0 + step, rest0 + 2 step, ...: a quotient and remainder advanced by the
// step's own (exact integer arithmetic: the same value as floor_div at every row, without a division).
struct SteppedFloor {
  int64_t d, q, r, dq, dr;  // divisor > 0; rest = q d + r with 0 <= r < d; step = dq d + dr likewise

  SteppedFloor(int64_t rest, int64_t step, int64_t divisor)
      : d(divisor), q(floor_div(rest, divisor)), r(rest - q * divisor), dq(floor_div(step, divisor)),
        dr(step - dq * divisor) {}

  void next() {
    q += dq;
    r += dr;
    if (r >= d) r -= d, q += 1;
  }
};

// One edge's bound on a row's span: the first covered column (a > 0), the last (a < 0), or, a == 0,
// every column or none by the sign of the edge there.
struct EdgeBound {
  int64_t a, rest, step;  // rest: E + bias at the row's column 0; step: its change from row to row
  SteppedFloor bound;

  EdgeBound(const Edge& e, int64_t py, int64_t step_y)
      : a(e.a), rest(e.b * py + e.c + e.bias), step(e.b * step_y),
        bound(rest, step, subpixel * (e.a < 0 ? -e.a : (e.a > 0 ? e.a : 1))) {}

  void clip(int64_t& lo, int64_t& hi) const {
    if (a > 0)
      lo = std::max(lo, -bound.q);  // ceil_div(-rest, subpixel a)
    else if (a < 0)
      hi = std::min(hi, bound.q);  // floor_div(rest, -subpixel a)
    else if (rest < 0)
      hi = lo - 1;
  }

  void next() {
    rest += step;
    bound.next();
  }
};

// Row j's depths: z(i) = z0 + gx (i + cx - x0) + gy (j + cy - y0), the last term the row's constant.
struct RowDepth {
  double z0, gx, cx, x0, row_term;
};

inline RowDepth row_depth(const Coverage& c, int64_t j) {
  return {c.z0, c.plane.gx, c.cx, c.plane.x0, c.plane.gy * (static_cast<double>(j) + c.cy - c.plane.y0)};
}

// z at column first + l, in the scalar code's order (first + l is an exact double: |i| < 2^53).
[[gnu::always_inline]] inline double depth_at(const RowDepth& d, double first, int l) {
  return d.z0 + d.gx * (first + static_cast<double>(l) + d.cx - d.x0) + d.row_term;
}

// The three edge functions (with bias) along a row, from column first: inside where all are >= 0.
struct RowEdges {
  int64_t v0, v1, v2, s0, s1, s2;  // the values at the first column, and their steps along the row
};

inline RowEdges row_edges(const Edges& e, int64_t first, int64_t py) {
  const auto at = [&](const Edge& k) { return k.a * subpixel * first + k.b * py + k.c + k.bias; };
  return {at(e.e[0]), at(e.e[1]), at(e.e[2]), subpixel * e.e[0].a, subpixel * e.e[1].a, subpixel * e.e[2].a};
}

// The edge functions of a masked row as inductions: inside where all three are >= 0, that is where
// their or is (the sign bit of an or is set iff one of them is negative).
template <bool Masked>
struct RowInside {
  int64_t v0, v1, v2;
  const RowEdges& e;

  explicit RowInside(const RowEdges& edges) : v0(edges.v0), v1(edges.v1), v2(edges.v2), e(edges) {}

  [[gnu::always_inline]] bool now() const { return !Masked || (v0 | v1 | v2) >= 0; }

  [[gnu::always_inline]] void next() {
    if constexpr (Masked) v0 += e.s0, v1 += e.s1, v2 += e.s2;
  }
};

// The float z-buffer's test and write over `count` samples from column `first` (buffers at z, tri).
template <bool Masked>
[[gnu::always_inline]] inline void float_row(float* z, int32_t* tri, int count, double first, const RowDepth& d,
                                             const RowEdges& e, int32_t t, Mode mode) {
  RowInside<Masked> inside(e);
  CASTLINE_ROW_LOOP(l, count) {
    const float zf = static_cast<float>(depth_at(d, first, l));
    const float stored = z[l];
    const bool wins = inside.now() & float_depth_wins(zf, stored, mode);
    z[l] = wins ? zf : stored;
    tri[l] = wins ? t : tri[l];
    inside.next();
  }
}

// The int z-buffer's.
template <bool Masked>
[[gnu::always_inline]] inline void int_row(int32_t* z, int32_t* tri, int count, double first, const RowDepth& d,
                                           const RowEdges& e, int32_t t, Mode mode) {
  RowInside<Masked> inside(e);
  CASTLINE_ROW_LOOP(l, count) {
    const int32_t zi = stored_int_depth(depth_at(d, first, l));
    const int32_t stored = z[l];
    const bool wins = inside.now() & int_depth_wins(zi, stored, mode);
    z[l] = wins ? zi : stored;
    tri[l] = wins ? t : tri[l];
    inside.next();
  }
}

// Any other mode: sample by sample through depth_test (the scalar path's own code).
template <bool Masked>
[[gnu::always_inline]] inline void mode_row(const Canvas& canvas, int64_t n, int count, double first,
                                            const RowDepth& d, const RowEdges& e, int32_t t) {
  RowInside<Masked> inside(e);
  for (int l = 0; l < count; ++l, inside.next())
    if (inside.now()) depth_test(canvas.buffers, n + l, depth_at(d, first, l), t, canvas.rule);
}

enum class Write { float_depth, int_depth, mode };  // the z-buffer's test in either format, or another mode

inline Write write_of(const Canvas& canvas) {
  const Mode mode = canvas.rule.mode;
  if (mode != Mode::depth_test && mode != Mode::depth_test_last) return Write::mode;
  return canvas.buffers.int_depth ? Write::int_depth : Write::float_depth;
}

// Samples lo .. hi of row j (masked: those inside e) drawn by write W.
template <Write W, bool Masked>
[[gnu::always_inline]] inline void draw_row(const Coverage& c, const Canvas& canvas, int64_t j, int64_t lo,
                                            int64_t hi, const RowEdges& e) {
  const SampleBuffers& b = canvas.buffers;
  const int64_t n = b.index(c.s, j, lo);
  const int count = static_cast<int>(hi - lo + 1);
  const RowDepth d = row_depth(c, j);
  const double first = static_cast<double>(lo);
  if constexpr (W == Write::float_depth)
    float_row<Masked>(b.z_float + n, b.tri + n, count, first, d, e, c.t, canvas.rule.mode);
  else if constexpr (W == Write::int_depth)
    int_row<Masked>(b.z_int + n, b.tri + n, count, first, d, e, c.t, canvas.rule.mode);
  else
    mode_row<Masked>(canvas, n, count, first, d, e, c.t);
}

// Scan-line: each row's span from the three edges' exact bounds (the edge a row's half does not meet
// bounds nothing there, so all three are applied), then drawn whole.
template <Write W>
[[gnu::always_inline]] inline void scanline_rows(const Coverage& c, const Canvas& canvas) {
  EdgeBound bounds[3] = {{c.edges.e[0], subpixel * c.j0, subpixel}, {c.edges.e[1], subpixel * c.j0, subpixel},
                         {c.edges.e[2], subpixel * c.j0, subpixel}};
  const RowEdges unused{};
  for (int64_t j = c.j0; j <= c.j1; ++j) {
    int64_t lo = c.i0, hi = c.i1;
    for (const EdgeBound& e : bounds) e.clip(lo, hi);
    if (lo <= hi) draw_row<W, false>(c, canvas, j, lo, hi, unused);
    for (EdgeBound& e : bounds) e.next();
  }
}

// LEE: each row of the box, its samples inside all three edges.
template <Write W>
[[gnu::always_inline]] inline void lee_rows(const Coverage& c, const Canvas& canvas) {
  for (int64_t j = c.j0; j <= c.j1; ++j)
    draw_row<W, true>(c, canvas, j, c.i0, c.i1, row_edges(c.edges, c.i0, subpixel * j));
}

template <bool Scanline, Write W>
[[gnu::always_inline]] inline void rows_of(const Coverage& c, const Canvas& canvas) {
  if constexpr (Scanline)
    scanline_rows<W>(c, canvas);
  else
    lee_rows<W>(c, canvas);
}

// The body: triangle c's rows under the canvas's write (one choice per triangle).
template <bool Scanline>
[[gnu::always_inline]] inline void cover_fixed_body(const Coverage& c, const Canvas& canvas) {
  switch (write_of(canvas)) {
    case Write::float_depth: return rows_of<Scanline, Write::float_depth>(c, canvas);
    case Write::int_depth: return rows_of<Scanline, Write::int_depth>(c, canvas);
    case Write::mode: return rows_of<Scanline, Write::mode>(c, canvas);
  }
}

}  // namespace
}  // namespace castline::raster::simd
