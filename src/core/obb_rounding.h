// Directed rounding from round-to-nearest, for the frame form's padding
// (obb_finish.cc): each operation returns the nearest double on the safe side
// of the exact result, found from the operation's exact error (TwoSum, or an
// FMA residual), so an exact operation is not padded at all and an inexact
// one by one ulp. That is what lets an exact axis frame keep its exact
// half-extents (the corners of [0, 4]^3 give 2, 2, 2, not 2 + 20 ulps).
#pragma once

#include <cmath>
#include <limits>

#include "bvkit/vec3.h"

namespace bvkit::internal {

/// Below this magnitude an FMA residual may itself underflow (lose its
/// sign); products and quotients there are moved one ulp regardless.
inline constexpr double kResidualFloor = 0x1p-960;

inline double NextUp(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }
inline double NextDown(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }

/// The rounding error of s = RN(a + b) (Knuth's TwoSum): a + b = s + err exactly.
inline double SumError(double a, double b, double s) {
  const double bb = s - a;
  return (a - (s - bb)) + (b - bb);
}

/// The smallest double >= a + b (a, b finite; +inf when the sum overflows up).
inline double AddUp(double a, double b) {
  const double s = a + b;
  if (!std::isfinite(s)) return s > 0 ? s : -std::numeric_limits<double>::max();
  return SumError(a, b, s) > 0 ? NextUp(s) : s;
}
inline double AddDown(double a, double b) { return -AddUp(-a, -b); }
inline double SubUp(double a, double b) { return AddUp(a, -b); }

/// The smallest double >= a * b (a, b finite).
inline double MulUp(double a, double b) {
  const double p = a * b;
  if (!std::isfinite(p)) return p > 0 ? p : -std::numeric_limits<double>::max();
  if (std::fabs(p) < kResidualFloor) return (a == 0 || b == 0) ? p : NextUp(p);
  return std::fma(a, b, -p) > 0 ? NextUp(p) : p;
}
inline double MulDown(double a, double b) { return -MulUp(-a, b); }

/// Bounds [lo, hi] of the exact a . b (finite vectors), each product and sum
/// rounded outward.
inline void DotBounds(const Vec3& a, const Vec3& b, double& lo, double& hi) {
  lo = AddDown(AddDown(MulDown(a.x, b.x), MulDown(a.y, b.y)), MulDown(a.z, b.z));
  hi = AddUp(AddUp(MulUp(a.x, b.x), MulUp(a.y, b.y)), MulUp(a.z, b.z));
}

}  // namespace bvkit::internal
