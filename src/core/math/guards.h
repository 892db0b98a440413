// The named numerical guards (castline.numerics before the port): each stiff spot of the arithmetic
// goes through one of these, so a guard is written once.  `castline stress` drives them to their edges.
#pragma once

#include <cmath>
#include <cstdint>

namespace castline::math {

// Integer exponents up to this are raised by repeated squaring; each squaring doubles the relative
// rounding error, so the result is within about n eps (<= 1.5e-11 here) of the exact power.
inline constexpr double max_squaring_exponent = 65536.0;  // 2^16

// Python's max(x, 0.0) and min(x, 1.0) as numba compiled them: x unless the bound wins (NaN stays NaN).
inline double at_least(double x, double bound) { return bound > x ? bound : x; }
inline double at_most(double x, double bound) { return bound < x ? bound : x; }

// sqrt(max(x, 0)): a difference such as 1 - cos^2 that rounding leaves at -1e-17 is 0, not NaN.
inline double safe_sqrt(double x) { return std::sqrt(at_least(x, 0.0)); }

// acos of x clamped to [-1, 1]: a unit vector's component may round a hair past 1 (the lat-long poles).
inline double safe_acos(double x) { return std::acos(at_most(at_least(x, -1.0), 1.0)); }

struct Direction {
  double x, y, z;
  bool ok;  // false: the vector had no direction (length not above `shortest`), x = y = z = 0
};

// (x, y, z) / |(x, y, z)|, or (0, 0, 0) and not ok when the length is not above `shortest`.
// The caller decides what a vector with no direction means.
inline Direction safe_normalize(double x, double y, double z, double shortest) {
  const double length = std::sqrt(x * x + y * y + z * z);
  if (length > shortest) return {x / length, y / length, z / length, true};
  return {0.0, 0.0, 0.0, false};
}

// base^n for base in [0, 1] (clamped), n >= 0: 1 at n = 0 (also at base 0), 0 at base 0.  Integer n up
// to max_squaring_exponent by repeated squaring (within n eps); other n by pow.
inline double guarded_pow(double base, double n) {
  if (n == 0.0) return 1.0;
  if (base <= 0.0) return 0.0;
  double x = at_most(base, 1.0);
  if (n != std::floor(n) || n > max_squaring_exponent) return std::pow(x, n);
  double result = 1.0;
  for (auto k = static_cast<int64_t>(n); k > 0; k >>= 1) {
    if (k & 1) result *= x;
    x *= x;
  }
  return result;
}

// result x^e by repeated squaring, one step per bit of e, unrolled at compile time (no loop: a loop over
// lanes that calls it stays one loop, which GCC can vectorise).
template <int e>
inline double power_steps(double result, double square) {
  if constexpr (e == 0) {
    return result;
  } else {
    if constexpr ((e & 1) != 0) result *= square;
    return power_steps<(e >> 1)>(result, square * square);
  }
}

// x^k for a literal integer k >= 1 as numba unrolls `x ** k`: repeated squaring, x^5 = x (x^2 x^2).
template <int k>
inline double power(double x) {
  return power_steps<k>(1.0, x);
}

// a^b for an integer b as numba computes `float ** int`: repeated squaring, 1 / a^-b for b < 0.
inline double int_power(double a, int64_t b) {
  const bool invert = b < 0;
  uint64_t e = invert ? -static_cast<uint64_t>(b) : static_cast<uint64_t>(b);
  if (e > 0x10000) return std::pow(a, static_cast<double>(b));
  double result = 1.0;
  for (; e != 0; e >>= 1) {
    if (e & 1) result *= a;
    a *= a;
  }
  return invert ? 1.0 / result : result;
}

// Python's i % n for n > 0: the result in [0, n) whatever the sign of i.
inline int64_t floor_mod(int64_t i, int64_t n) {
  const int64_t r = i % n;
  return r < 0 ? r + n : r;
}

// numba's int64(x) of a float: truncation (x86's cvttsd2si; out of range: INT64_MIN on both).
inline int64_t to_int(double x) { return static_cast<int64_t>(x); }

}  // namespace castline::math
