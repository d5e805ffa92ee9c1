#include "testing/exact.h"

#include <gmpxx.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace bvkit::testing {
namespace {

// The filters work in long double (64-bit significand on x86-64): its
// rounding error is about 2^-64 relative, some 2000 times finer than the
// outward rounding the library applies (>= 2^-50 relative), so the filters
// settle nearly every point and GMP sees only true boundary cases. The margins
// are derived from the type's own epsilon, so they stay valid where long double
// is plain double (MSVC), where a range check sends overflow and underflow to GMP.
using Ld = long double;
const Ld kEps = std::numeric_limits<Ld>::epsilon();
const Ld kLdTiny = std::numeric_limits<Ld>::min();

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

/// a * b exactly as a double, if it is one (error-free product via fma, and
/// no underflow that could hide an error).
bool ExactProduct(double a, double b, double* p) {
  *p = a * b;
  if (a == 0.0 || b == 0.0) return true;
  return std::fabs(*p) >= 0x1p-960 && std::isfinite(*p) && std::fma(a, b, -*p) == 0.0;
}

/// a + b exactly as a double, if it is one (TwoSum's error term is zero).
bool ExactSum(double a, double b, double* s) {
  *s = a + b;
  if (!std::isfinite(*s)) return false;
  const double bb = *s - a;
  return (a - (*s - bb)) + (b - bb) == 0.0;
}

/// 1: inside the slab, 0: outside, -1: undecided (ask the rationals).
int InSlabFiltered(const Vec3& n, double lo, double hi, double x, double y, double z) {
  if (std::isnan(lo) || std::isnan(hi)) return 0;
  // Three products (each rounded by at most eps / 2 in long double) and two
  // sums: error < 4 eps (|terms| + |f|); 8 eps also covers f -+ err.
  const Ld ta = Ld(n.x) * x, tb = Ld(n.y) * y, tc = Ld(n.z) * z;
  const Ld fl = (ta + tb) + tc;
  const Ld err = 8 * kEps * (std::fabs(ta) + std::fabs(tb) + std::fabs(tc) + std::fabs(fl)) + kLdTiny;
  if (fl - err >= lo && fl + err <= hi) return 1;
  if (fl + err < lo || fl - err > hi) return 0;
  // Within err of a bound. Axis and small-integer normals on short
  // coordinates often give an exact dot product in double: then the
  // comparison is exact too (points exactly on an axis bound end here).
  double a, b, c, ab, f;
  if (ExactProduct(n.x, x, &a) && ExactProduct(n.y, y, &b) && ExactProduct(n.z, z, &c) && ExactSum(a, b, &ab) &&
      ExactSum(ab, c, &f)) {
    return lo <= f && f <= hi ? 1 : 0;
  }
  return -1;
}

bool SphereValid(const Sphere& s) {
  return s.radius >= 0.0 && Finite(s.radius) && Finite(s.center.x) && Finite(s.center.y) && Finite(s.center.z);
}

/// An infinite radius about a finite center contains every finite point:
/// true as mathematics; tests check finiteness separately.
bool InfiniteBall(const Sphere& s, double x, double y, double z) {
  return s.radius == std::numeric_limits<double>::infinity() && Finite(s.center.x) && Finite(s.center.y) &&
         Finite(s.center.z) && Finite(x) && Finite(y) && Finite(z);
}

std::string Fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace

std::string FormatPoint(double x, double y, double z) { return "(" + Fmt(x) + ", " + Fmt(y) + ", " + Fmt(z) + ")"; }

bool ExactlyInAabb(const Aabb& box, double x, double y, double z) {
  // Double comparisons are exact; NaN compares false, so a NaN bound fails.
  return box.lo.x <= x && x <= box.hi.x && box.lo.y <= y && y <= box.hi.y && box.lo.z <= z && z <= box.hi.z;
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
    const int filtered = InSlabFiltered(n, kdop.lo[d], kdop.hi[d], x, y, z);
    if (filtered == 1) continue;
    if (filtered == 0) return false;
    if (!InSlabExact(kdop.lo[d], kdop.hi[d], ExactDot(n, x, y, z))) return false;
  }
  return true;
}

bool ExactlyInSphereRational(const Sphere& s, double x, double y, double z) {
  if (InfiniteBall(s, x, y, z)) return true;
  if (!SphereValid(s)) return false;
  const mpq_class dx = Q(x) - Q(s.center.x), dy = Q(y) - Q(s.center.y), dz = Q(z) - Q(s.center.z);
  const mpq_class r = Q(s.radius);
  return dx * dx + dy * dy + dz * dz <= r * r;
}

bool ExactlyInSphere(const Sphere& s, double x, double y, double z) {
  if (InfiniteBall(s, x, y, z)) return true;
  if (!SphereValid(s)) return false;
  // Each difference of two doubles rounds once in long double (eps / 2
  // relative), squares and sums add 2 eps, r * r eps / 2: 8 eps on each side
  // is a safe margin. Exact zeros stay exact, so a point at the center of a
  // zero-radius sphere is decided here too.
  const Ld dx = Ld(x) - s.center.x, dy = Ld(y) - s.center.y, dz = Ld(z) - s.center.z;
  const Ld d2 = dx * dx + dy * dy + dz * dz;
  const Ld r2 = Ld(s.radius) * s.radius;
  const Ld m = 8 * kEps;
  // Only where long double is double can these overflow or underflow.
  constexpr bool kWide = std::numeric_limits<Ld>::max_exponent > 4096;
  const bool in_range =
      std::isfinite(d2) && std::isfinite(r2) && (d2 == 0 || d2 >= 0x1p-900L) && (r2 == 0 || r2 >= 0x1p-900L);
  if (!kWide && !in_range) return ExactlyInSphereRational(s, x, y, z);
  if (d2 * (1 + m) <= r2 * (1 - m)) return true;
  if (d2 * (1 - m) > r2 * (1 + m)) return false;
  return ExactlyInSphereRational(s, x, y, z);
}

size_t FirstOutside(const Aabb& box, const std::vector<double>& xyz) {
  for (size_t i = 0; 3 * i < xyz.size(); ++i) {
    if (!ExactlyInAabb(box, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2])) return i;
  }
  return kAllInside;
}

size_t FirstOutside(const Kdop& kdop, const std::vector<double>& xyz) {
  // A static filter first: with M = max |coordinate| of the set, a double dot
  // product n . p errs by less than 4u |n|_1 M, so points that far inside
  // every slab need nothing more; the rest take the full per-point path.
  double m = 0.0;
  for (double v : xyz) m = std::fmax(m, std::fabs(v));
  const size_t slabs = kdop.normals.size();
  std::vector<double> inner_lo(slabs), inner_hi(slabs);
  const bool shapes_ok = kdop.lo.size() == slabs && kdop.hi.size() == slabs;
  for (size_t d = 0; shapes_ok && d < slabs; ++d) {
    const Vec3& n = kdop.normals[d];
    const double err = 0x1p-50 * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z)) * m + 0x1p-1000;
    // NaN bounds or normals leave NaN here, and NaN comparisons fail: full path.
    inner_lo[d] = kdop.lo[d] + err + 0x1p-50 * std::fabs(kdop.lo[d]);
    inner_hi[d] = kdop.hi[d] - err - 0x1p-50 * std::fabs(kdop.hi[d]);
  }
  const bool filter_ok = shapes_ok && std::isfinite(m) && m < 0x1p1000;
  for (size_t i = 0; 3 * i < xyz.size(); ++i) {
    const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    bool clear = filter_ok;
    for (size_t d = 0; clear && d < slabs; ++d) {
      const Vec3& n = kdop.normals[d];
      const double f = (n.x * x + n.y * y) + n.z * z;
      clear = inner_lo[d] <= f && f <= inner_hi[d];
    }
    if (!clear && !ExactlyInKdop(kdop, x, y, z)) return i;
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
  return ::testing::AssertionFailure() << "point " << i << " of " << xyz.size() / 3 << " "
                                       << FormatPoint(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2])
                                       << " is outside the box lo " << FormatPoint(box.lo.x, box.lo.y, box.lo.z)
                                       << " hi " << FormatPoint(box.hi.x, box.hi.y, box.hi.z);
}

::testing::AssertionResult AllExactlyInside(const Kdop& kdop, const std::vector<double>& xyz) {
  const size_t i = FirstOutside(kdop, xyz);
  if (i == kAllInside) return ::testing::AssertionSuccess();
  const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
  auto failure = ::testing::AssertionFailure();
  failure << "point " << i << " of " << xyz.size() / 3 << " " << FormatPoint(x, y, z) << " is outside the " << kdop.k()
          << "-DOP";
  for (size_t d = 0; d < kdop.normals.size() && d < kdop.lo.size() && d < kdop.hi.size(); ++d) {
    const mpq_class f = ExactDot(kdop.normals[d], x, y, z);
    if (InSlabExact(kdop.lo[d], kdop.hi[d], f)) continue;
    const Vec3& n = kdop.normals[d];
    failure << "; slab " << d << " n = " << FormatPoint(n.x, n.y, n.z) << ": lo " << Fmt(kdop.lo[d]) << ", n.p ~ "
            << Fmt(f.get_d()) << ", hi " << Fmt(kdop.hi[d]);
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
  return ::testing::AssertionFailure() << "point " << i << " of " << xyz.size() / 3 << " " << FormatPoint(x, y, z)
                                       << " is outside the sphere c "
                                       << FormatPoint(sphere.center.x, sphere.center.y, sphere.center.z) << " r "
                                       << Fmt(sphere.radius) << " (distance ~ " << Fmt(dist) << ", excess ~ "
                                       << Fmt(dist - sphere.radius) << ")";
}

::testing::AssertionResult FrameContainsExactly(const Obb& obb, const std::vector<double>& xyz) {
  mpq_class a[3][3], g[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 3; ++c) a[i][c] = mpq_class(obb.axes[i][c]);
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) g[i][j] = a[i][0] * a[j][0] + a[i][1] * a[j][1] + a[i][2] * a[j][2];
  }
  auto det3 = [](const mpq_class m[3][3]) -> mpq_class {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const mpq_class det = det3(g);
  if (det <= 0) return ::testing::AssertionFailure() << "Gram matrix not positive";
  const mpq_class c[3] = {mpq_class(obb.center.x), mpq_class(obb.center.y), mpq_class(obb.center.z)};
  const size_t n = xyz.size() / 3;
  // A double filter first: points well inside need no rationals.
  for (size_t k = 0; k < n; ++k) {
    const double* p = &xyz[3 * k];
    bool clear = true;
    for (int i = 0; i < 3 && clear; ++i) {
      const Vec3 d(p[0] - obb.center.x, p[1] - obb.center.y, p[2] - obb.center.z);
      const double t = Dot(obb.axes[i], d);
      const double scale = std::fabs(p[0]) + std::fabs(p[1]) + std::fabs(p[2]) + std::fabs(obb.center.x) +
                           std::fabs(obb.center.y) + std::fabs(obb.center.z) + obb.half_extents[i];
      clear = std::fabs(t) <= obb.half_extents[i] - 1e-9 * scale;
    }
    if (clear && k % 97 != 0) continue;  // and a sample regardless
    mpq_class s[3];
    for (int i = 0; i < 3; ++i) {
      s[i] = 0;
      for (int q = 0; q < 3; ++q) s[i] += a[i][q] * (mpq_class(p[q]) - c[q]);
    }
    for (int i = 0; i < 3; ++i) {
      mpq_class m[3][3];
      for (int r = 0; r < 3; ++r) {
        for (int q = 0; q < 3; ++q) m[r][q] = q == i ? s[r] : g[r][q];
      }
      const mpq_class t = det3(m) / det;
      const mpq_class h(obb.half_extents[i]);
      if (t > h || t < -h) {
        return ::testing::AssertionFailure()
               << "point " << k << " " << FormatPoint(p[0], p[1], p[2]) << " outside the frame along axis " << i;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace bvkit::testing
