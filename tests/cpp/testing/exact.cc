#include "testing/exact.h"

#include <gmpxx.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace bvkit::testing {
namespace {

// The filters' margins. u = 2^-53; a three-term dot product errs by at most
// gamma_3 = 3u / (1 - 3u) times the sum of |terms|, and a sum of three squares
// of rounded differences by about 6u; 2^-50 = 8u and 2^-49 = 16u cover those
// plus the rounding of the filter's own comparisons.
constexpr double kDotMargin = 0x1p-50;
constexpr double kSquareMargin = 0x1p-49;
// Underflowed products err absolutely, by at most half the smallest subnormal
// each; this floor is far above that and far below any bound a test meets.
constexpr double kAbsFloor = 0x1p-1000;

bool Finite(double v) { return std::isfinite(v); }

mpq_class Q(double v) { return mpq_class(v); }  // mpq_set_d: exact

/// Exact n . p as a rational.
mpq_class ExactDot(const Vec3& n, double x, double y, double z) {
  return Q(n.x) * Q(x) + Q(n.y) * Q(y) + Q(n.z) * Q(z);
}

/// Whether lo <= exact <= hi, with infinite bounds meaning unbounded.
bool InSlabExact(double lo, double hi, const mpq_class& f) {
  if (std::isnan(lo) || std::isnan(hi)) return false;
  if (lo == std::numeric_limits<double>::infinity()) return false;
  if (hi == -std::numeric_limits<double>::infinity()) return false;
  if (lo != -std::numeric_limits<double>::infinity() && f < Q(lo)) return false;
  if (hi != std::numeric_limits<double>::infinity() && f > Q(hi)) return false;
  return true;
}

/// 1: certainly inside, 0: certainly outside or not decidable here; -1: undecided.
int InSlabFiltered(const Vec3& n, double lo, double hi, double x, double y, double z) {
  const double a = n.x * x, b = n.y * y, c = n.z * z;
  const double f = (a + b) + c;
  const double mag = std::fabs(a) + std::fabs(b) + std::fabs(c);
  if (!Finite(f) || !Finite(mag)) return -1;
  const double err = kDotMargin * (mag + std::fabs(f)) + kAbsFloor;
  if (f - err >= lo && f + err <= hi) return 1;
  return -1;
}

bool SphereValid(const Sphere& s) {
  return s.radius >= 0.0 && Finite(s.radius) && Finite(s.center.x) && Finite(s.center.y) &&
         Finite(s.center.z);
}

std::string Fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace

std::string FormatPoint(double x, double y, double z) {
  return "(" + Fmt(x) + ", " + Fmt(y) + ", " + Fmt(z) + ")";
}

bool ExactlyInAabb(const Aabb& box, double x, double y, double z) {
  // Double comparisons are exact; NaN compares false, so a NaN bound fails.
  return box.lo.x <= x && x <= box.hi.x && box.lo.y <= y && y <= box.hi.y && box.lo.z <= z &&
         z <= box.hi.z;
}

bool ExactlyInKdopRational(const Kdop& kdop, double x, double y, double z) {
  if (kdop.lo.size() != kdop.normals.size() || kdop.hi.size() != kdop.normals.size()) return false;
  for (size_t d = 0; d < kdop.normals.size(); ++d) {
    const Vec3& n = kdop.normals[d];
    if (!Finite(n.x) || !Finite(n.y) || !Finite(n.z)) return false;
    if (!InSlabExact(kdop.lo[d], kdop.hi[d], ExactDot(n, x, y, z))) return false;
  }
  return true;
}

bool ExactlyInKdop(const Kdop& kdop, double x, double y, double z) {
  if (kdop.lo.size() != kdop.normals.size() || kdop.hi.size() != kdop.normals.size()) return false;
  for (size_t d = 0; d < kdop.normals.size(); ++d) {
    const Vec3& n = kdop.normals[d];
    if (!Finite(n.x) || !Finite(n.y) || !Finite(n.z)) return false;
    if (InSlabFiltered(n, kdop.lo[d], kdop.hi[d], x, y, z) == 1) continue;
    if (!InSlabExact(kdop.lo[d], kdop.hi[d], ExactDot(n, x, y, z))) return false;
  }
  return true;
}

bool ExactlyInSphereRational(const Sphere& s, double x, double y, double z) {
  if (!SphereValid(s)) return false;
  const mpq_class dx = Q(x) - Q(s.center.x), dy = Q(y) - Q(s.center.y), dz = Q(z) - Q(s.center.z);
  const mpq_class r = Q(s.radius);
  return dx * dx + dy * dy + dz * dz <= r * r;
}

bool ExactlyInSphere(const Sphere& s, double x, double y, double z) {
  if (!SphereValid(s)) return false;
  const double dx = x - s.center.x, dy = y - s.center.y, dz = z - s.center.z;
  const double d2 = dx * dx + dy * dy + dz * dz;
  const double r2 = s.radius * s.radius;
  // In range, neither underflow nor overflow spoils the relative error bound.
  const bool in_range = d2 >= 0x1p-900 && d2 <= 0x1p900 && r2 >= 0x1p-900 && r2 <= 0x1p900;
  if (in_range && d2 * (1.0 + kSquareMargin) <= r2 * (1.0 - kSquareMargin)) return true;
  return ExactlyInSphereRational(s, x, y, z);
}

size_t FirstOutside(const Aabb& box, const std::vector<double>& xyz) {
  for (size_t i = 0; 3 * i < xyz.size(); ++i) {
    if (!ExactlyInAabb(box, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2])) return i;
  }
  return kAllInside;
}

size_t FirstOutside(const Kdop& kdop, const std::vector<double>& xyz) {
  for (size_t i = 0; 3 * i < xyz.size(); ++i) {
    if (!ExactlyInKdop(kdop, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2])) return i;
  }
  return kAllInside;
}

size_t FirstOutside(const Sphere& sphere, const std::vector<double>& xyz) {
  for (size_t i = 0; 3 * i < xyz.size(); ++i) {
    if (!ExactlyInSphere(sphere, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2])) return i;
  }
  return kAllInside;
}

::testing::AssertionResult AllExactlyInside(const Aabb& box, const std::vector<double>& xyz) {
  const size_t i = FirstOutside(box, xyz);
  if (i == kAllInside) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "point " << i << " of " << xyz.size() / 3 << " "
         << FormatPoint(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) << " is outside the box lo "
         << FormatPoint(box.lo.x, box.lo.y, box.lo.z) << " hi " << FormatPoint(box.hi.x, box.hi.y, box.hi.z);
}

::testing::AssertionResult AllExactlyInside(const Kdop& kdop, const std::vector<double>& xyz) {
  const size_t i = FirstOutside(kdop, xyz);
  if (i == kAllInside) return ::testing::AssertionSuccess();
  const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
  auto failure = ::testing::AssertionFailure();
  failure << "point " << i << " of " << xyz.size() / 3 << " " << FormatPoint(x, y, z)
          << " is outside the " << kdop.k() << "-DOP";
  for (size_t d = 0; d < kdop.normals.size() && d < kdop.lo.size() && d < kdop.hi.size(); ++d) {
    const mpq_class f = ExactDot(kdop.normals[d], x, y, z);
    if (InSlabExact(kdop.lo[d], kdop.hi[d], f)) continue;
    const Vec3& n = kdop.normals[d];
    failure << "; slab " << d << " n = " << FormatPoint(n.x, n.y, n.z) << ": lo " << Fmt(kdop.lo[d])
            << ", n.p ~ " << Fmt(f.get_d()) << ", hi " << Fmt(kdop.hi[d]);
    break;
  }
  return failure;
}

::testing::AssertionResult AllExactlyInside(const Sphere& sphere, const std::vector<double>& xyz) {
  const size_t i = FirstOutside(sphere, xyz);
  if (i == kAllInside) return ::testing::AssertionSuccess();
  const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
  const long double dx = (long double)x - sphere.center.x, dy = (long double)y - sphere.center.y,
                    dz = (long double)z - sphere.center.z;
  const double dist = static_cast<double>(std::sqrt(dx * dx + dy * dy + dz * dz));
  return ::testing::AssertionFailure()
         << "point " << i << " of " << xyz.size() / 3 << " " << FormatPoint(x, y, z)
         << " is outside the sphere c " << FormatPoint(sphere.center.x, sphere.center.y, sphere.center.z)
         << " r " << Fmt(sphere.radius) << " (distance ~ " << Fmt(dist) << ", excess ~ "
         << Fmt(dist - sphere.radius) << ")";
}

}  // namespace bvkit::testing
