// Directed rounding from round-to-nearest, for the frame form's padding
// (obb_finish.cc): each operation returns the nearest double on the safe side
// of the exact result, found from the operation's exact error (TwoSum, or an
// FMA residual), so an exact operation is not padded at all and an inexact
// one by one ulp. That is what lets an exact axis frame keep its exact
// half-extents (the corners of [0, 4]^3 give 2, 2, 2, not 2 + 20 ulps).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "bvkit/vec3.h"

namespace bvkit::internal {

/// Below this magnitude an FMA residual may itself underflow (lose its
/// sign); products and quotients there are moved one ulp regardless.
inline constexpr double kResidualFloor = 0x1p-960;

/// std::nextafter toward +inf / -inf, by the bits (the libm call was most of
/// the frame form's cost in an OBB tree, one call a node).
inline double NextUp(double x) {
  if (!(x < std::numeric_limits<double>::infinity())) return x;  // +inf, NaN
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  uint64_t b;
  std::memcpy(&b, &x, 8);
  b += x > 0.0 ? 1 : uint64_t(-1);
  std::memcpy(&x, &b, 8);
  return x;
}
inline double NextDown(double x) { return -NextUp(-x); }

/// The sign of the exact a * b - p for p = RN(a * b): Dekker's TwoProduct
/// (exact, without an FMA instruction in the baseline build) while the
/// splitting cannot overflow, the libm fma beyond.
inline double ProductErrorSign(double a, double b, double p) {
  constexpr double kSplitBelow = 0x1p995;
  if (!(std::fabs(a) < kSplitBelow && std::fabs(b) < kSplitBelow && std::fabs(p) < 0x1p1020)) {
    return std::fma(a, b, -p);
  }
  constexpr double kSplitter = 134217729.0;  // 2^27 + 1
  const double ca = kSplitter * a, cb = kSplitter * b;
  const double ah = ca - (ca - a), al = a - ah;
  const double bh = cb - (cb - b), bl = b - bh;
  return ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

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
  return ProductErrorSign(a, b, p) > 0 ? NextUp(p) : p;
}
inline double MulDown(double a, double b) { return -MulUp(-a, b); }

/// Bounds [lo, hi] of the exact a . b (finite vectors), each product and sum
/// rounded outward.
inline void DotBounds(const Vec3& a, const Vec3& b, double& lo, double& hi) {
  lo = AddDown(AddDown(MulDown(a.x, b.x), MulDown(a.y, b.y)), MulDown(a.z, b.z));
  hi = AddUp(AddUp(MulUp(a.x, b.x), MulUp(a.y, b.y)), MulUp(a.z, b.z));
}

}  // namespace bvkit::internal
