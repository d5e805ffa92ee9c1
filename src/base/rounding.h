// Outward rounding helpers: the arithmetic behind the containment guarantee.
//
// Round-to-nearest double arithmetic with unit roundoff u = 2^-53. Each helper
// returns a bound that holds for the exact real value, by a margin that is a
// small multiple of the proven error (see docs/guarantees.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "bvkit/vec3.h"

namespace bvkit::internal {

inline constexpr double kUnitRoundoff = 0x1p-53;
inline constexpr double kFloatUnitRoundoff = 0x1p-24;
/// The absolute error floor of double arithmetic near zero (gradual underflow).
inline constexpr double kTiny = std::numeric_limits<double>::denorm_min();

/// std::fmax's value (a NaN argument is ignored; NaN only when both are),
/// inline: without -ffast-math GCC calls libm's fmax, a call per use in
/// loops over points.
inline double MaxIgnoringNaN(double a, double b) { return (a > b || b != b) ? a : b; }

/// A value >= x rounded up by a relative margin of 2^-50 (> 8u) plus the
/// subnormal floor: covers any bound derived with a few rounded operations.
inline double PadUp(double x) { return x + std::fabs(x) * 0x1p-50 + 4 * kTiny; }
inline double PadDown(double x) { return x - std::fabs(x) * 0x1p-50 - 4 * kTiny; }

/// An upper bound of the exact Euclidean distance |p - c|. Scales by a power
/// of two when the squares would overflow or underflow, so it is valid for all
/// finite doubles.
inline double UpperDistance(const Vec3& p, const Vec3& c) {
  double dx = p.x - c.x, dy = p.y - c.y, dz = p.z - c.z;
  double m = MaxIgnoringNaN(std::fabs(dx), MaxIgnoringNaN(std::fabs(dy), std::fabs(dz)));
  if (std::isinf(m) && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(c.x) &&
      std::isfinite(c.y) && std::isfinite(c.z)) {
    // A difference of finite values overflowed: halve both (exact, but for
    // subnormals, whose rounding the 8 * kTiny covers).
    return 2.0 * UpperDistance(p * 0.5, c * 0.5) + 8 * kTiny;
  }
  if (m == 0.0) {
    // Each difference rounded to zero only if it is exactly zero (Sterbenz or
    // exact cancellation); a difference never underflows to zero in double.
    return 0.0;
  }
  if (!std::isfinite(m)) return std::numeric_limits<double>::infinity();
  double scale = 1.0;
  if (m > 0x1p500 || m < 0x1p-500) {
    int e;
    std::frexp(m, &e);
    scale = std::ldexp(1.0, e - 1);         // 2^(e-1): 2^e itself overflows for m near the double maximum
    dx /= scale, dy /= scale, dz /= scale;  // exact: power of two
  }
  // |true diff| <= |d|(1+u); squares, two additions and sqrt add < 6u.
  double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double r = PadUp(d * (1.0 + 0x1p-50)) * scale;
  // Scaling back by 2^(e-1) < 1 can land among the subnormals, where the
  // product rounds to the nearest multiple of kTiny (5.196 kTiny -> 5 kTiny
  // for the distance between subnormal points): add that error back.
  return scale < 1.0 ? r + 4 * kTiny : r;
}

/// A power-of-two exponent s such that points scaled by 2^-s have
/// differences and squares far from overflow (0 for all ordinary data).
inline int SafeScaleExponent(const Vec3* pts, size_t n) {
  double m = 0.0;
  for (size_t i = 0; i < n; ++i) {
    m = MaxIgnoringNaN(m,
                       MaxIgnoringNaN(std::fabs(pts[i].x), MaxIgnoringNaN(std::fabs(pts[i].y), std::fabs(pts[i].z))));
  }
  return m > 0x1p1000 ? 24 : 0;
}
inline Vec3 Scaled(const Vec3& p, int e) {
  if (e == 0) return p;  // the usual case: ldexp's library calls are most of a small solve's setup
  return {std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)};
}

/// p with each coordinate clamped to [-DBL_MAX, DBL_MAX] (NaN kept). For a
/// computed center that should lie between finite points but rounded one ulp
/// past the double maximum: any finite center is valid once the radius is
/// taken as a proven enclosing radius about it.
inline Vec3 ClampFinite(const Vec3& p) {
  auto clamp = [](double v) {
    const double max = std::numeric_limits<double>::max();
    return std::isnan(v) ? v : std::min(max, std::max(-max, v));
  };
  return {clamp(p.x), clamp(p.y), clamp(p.z)};
}

}  // namespace bvkit::internal
