// What the traversal does at a covered sample: the z-buffer's depth test, or another mode.
//
// DEPTH_TEST writes only if the new z is less in the buffer's own format (ties keep the first drawn);
// COUNT counts the covering triangles; OVERWRITE keeps the last drawn (the painter's algorithm, the
// BSP tree's back-to-front order); LAYER keeps the layer-th visible one drawn (depth peeling of
// triangles submitted front to back).  Nothing is drawn at or beyond MAXINT (past a pinhole's far plane).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace castline::raster {

enum class Mode : int64_t { depth_test = 0, count = 1, overwrite = 2, layer = 3, depth_test_last = 4 };  // castline.raster.traverse's codes

inline constexpr int32_t maxint = 2147483647;  // castline.camera.MAXINT: the empty z-buffer
inline constexpr double maxint_z = 2147483647.0;

// The per-sample buffers (k, height, width), row-major: the winner (or count) and the depth in the
// camera's format (z_int or z_float; the other is unused), and (mode LAYER) the visible ones drawn so far.
// They hold the frame's rows row0 .. row0 + height - 1 (a band of whole tiles; row0 = 0: the whole frame).
struct SampleBuffers {
  int32_t* tri;
  int32_t* z_int;
  float* z_float;
  int32_t* seen;
  int64_t height, width;
  bool int_depth;
  int64_t row0 = 0;

  int64_t index(int64_t s, int64_t j, int64_t i) const { return (s * height + j - row0) * width + i; }
};

// The mode and its argument, as the traversal applies them.
struct DepthRule {
  Mode mode;
  int64_t layer;  // LAYER: which visible triangle drawn wins, from 0
};

// The int z-buffer's value of screen depth z: its floor, MAXINT at or beyond MAXINT.
inline int32_t stored_int_depth(double z) { return z < maxint_z ? static_cast<int32_t>(std::floor(z)) : maxint; }

// Store triangle t and its depth z (in the camera's format) at sample n, if it is below MAXINT;
// returns whether it was stored.
inline bool write_depth(const SampleBuffers& b, int64_t n, double z, int32_t t) {
  if (b.int_depth) {
    const int32_t zi = stored_int_depth(z);
    if (zi == maxint) return false;
    b.z_int[n] = zi;
  } else {
    const float zf = static_cast<float>(z);
    if (!(zf < static_cast<float>(maxint_z))) return false;
    b.z_float[n] = zf;
  }
  b.tri[n] = t;
  return true;
}

// Modes OVERWRITE and LAYER at sample n.
inline void draw_in_order(const SampleBuffers& b, int64_t n, double z, int32_t t, const DepthRule& rule) {
  if (rule.mode == Mode::overwrite)
    write_depth(b, n, z, t);
  else if (b.seen[n] == rule.layer)
    b.seen[n] += write_depth(b, n, z, t);
  else if (z < maxint_z && (b.int_depth || static_cast<float>(z) < static_cast<float>(maxint_z)))
    b.seen[n] += 1;
}

// Whether a new depth takes the sample from the stored one: less (ties keep the first drawn), or in mode
// DEPTH_TEST_LAST less or equal below MAXINT (ties go to the last drawn, as homework that writes on z <= stored).
template <typename Z>
inline bool nearer(Z z, Z stored, Z beyond, Mode mode) {
  return z < stored || (mode == Mode::depth_test_last && z == stored && z < beyond);
}

// The z-buffer's test in its two formats (mode DEPTH_TEST or DEPTH_TEST_LAST): whether a new stored
// depth takes the sample from the stored one.  The traversal's vectorised rows test through these too.
inline bool int_depth_wins(int32_t zi, int32_t stored, Mode mode) { return nearer(zi, stored, maxint, mode); }

inline bool float_depth_wins(float zf, float stored, Mode mode) {
  return nearer(zf, stored, static_cast<float>(maxint_z), mode);
}

// The z-buffer's own test: write only if the new z is nearer; or another mode.
inline void depth_test(const SampleBuffers& b, int64_t n, double z, int32_t t, const DepthRule& rule) {
  if (rule.mode == Mode::count) {
    b.tri[n] += 1;
  } else if (rule.mode != Mode::depth_test && rule.mode != Mode::depth_test_last) {
    draw_in_order(b, n, z, t, rule);
  } else if (b.int_depth) {
    const int32_t zi = stored_int_depth(z);
    if (int_depth_wins(zi, b.z_int[n], rule.mode)) b.z_int[n] = zi, b.tri[n] = t;
  } else {
    const float zf = static_cast<float>(z);
    if (float_depth_wins(zf, b.z_float[n], rule.mode)) b.z_float[n] = zf, b.tri[n] = t;
  }
}

// The empty buffers at sample n: no triangle (count 0 in mode COUNT), z at MAXINT.
inline void clear_sample(const SampleBuffers& b, int64_t n, Mode mode) {
  b.tri[n] = mode == Mode::count ? 0 : -1;
  if (mode == Mode::layer) b.seen[n] = 0;
  if (b.int_depth)
    b.z_int[n] = maxint;
  else
    b.z_float[n] = static_cast<float>(maxint_z);
}

// clear_sample over the count samples from n of one row, a buffer at a time (each a fill the compiler
// vectorises; the buffers are distinct arrays, which it cannot know of a loop storing to two of them).
inline void clear_row(const SampleBuffers& b, int64_t n, int64_t count, Mode mode) {
  std::fill_n(b.tri + n, count, mode == Mode::count ? 0 : -1);
  if (mode == Mode::layer) std::fill_n(b.seen + n, count, 0);
  if (b.int_depth)
    std::fill_n(b.z_int + n, count, maxint);
  else
    std::fill_n(b.z_float + n, count, static_cast<float>(maxint_z));
}

}  // namespace castline::raster
