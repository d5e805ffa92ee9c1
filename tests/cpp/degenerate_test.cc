// Degenerate geometry for the exact sphere and EPOS: sets whose minimum
// enclosing sphere is known in closed form, so the radius is compared with an
// independent exact answer (GMP rationals), not with another bvkit result.
//
// Sets: all points equal, two distinct points repeated, exactly collinear,
// coplanar, co-circular, 100k points exactly on a sphere (Euler's
// four-square parametrisation: integer points of norm m^2), a 50x50x50
// lattice, the 8 corners of a 1-ulp box repeated, and a float32 lattice 1e7
// from the origin. For each: the exact sphere's radius r satisfies
// R <= r <= R (1 + 1e-14) with R the known answer (r >= R in rationals), it
// contains every point exactly, every target returns the same bits, and every
// heuristic sphere contains every point exactly with radius >= R. The
// solver's pivot-round bound (64 + 4 ceil(log2(n + 1))) is checked on the
// same sets through the internal solver.
#include <gmpxx.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "base/min_sphere_solver.h"
#include "bvkit/compute.h"
#include "bvkit/targets.h"
#include "testing/exact.h"
#include "testing/point_sets.h"

namespace bvkit {
namespace {

using testing::AllExactlyInside;

struct KnownSet {
  std::string name;
  std::vector<double> xyz;
  Vec3 center;   ///< the exact center (exactly representable for these sets)
  mpq_class r2;  ///< the exact squared radius
  bool float32 = false;
  /// r <= limit_factor R: 1 (+1e-14) where the exact center is a double; 2 for
  /// the 1-ulp box, whose center is no double: moving it to the nearest one
  /// (at most half an ulp per coordinate, |shift| <= R) costs up to R more.
  double limit_factor = 1;
};

constexpr SphereMethod kHeuristics[] = {SphereMethod::kRitter, SphereMethod::kEpos6, SphereMethod::kEpos14,
                                        SphereMethod::kEpos26, SphereMethod::kEpos98};

mpq_class Q(double v) { return mpq_class(v); }

/// Points on the sphere |p| = m^2: (a^2+b^2-c^2-d^2, 2(ad+bc), 2(bd-ac)) over
/// all integer a, b, c, d with a^2+b^2+c^2+d^2 = m, distinct ones only, the
/// first `limit` of them plus the 6 axis points (so that the origin is in
/// their hull and the minimum sphere is exactly this one).
std::vector<double> CosphericalPoints(long m, size_t limit) {
  std::set<std::tuple<long, long, long>> seen;
  std::vector<double> xyz;
  auto add = [&](long x, long y, long z) {
    if (seen.insert({x, y, z}).second) xyz.insert(xyz.end(), {double(x), double(y), double(z)});
  };
  const long r = m * m;
  add(r, 0, 0), add(-r, 0, 0), add(0, r, 0), add(0, -r, 0), add(0, 0, r), add(0, 0, -r);
  const long s = static_cast<long>(std::sqrt(double(m))) + 1;
  for (long a = -s; a <= s && seen.size() < limit; ++a) {
    for (long b = -s; b <= s && seen.size() < limit; ++b) {
      for (long c = -s; c <= s && seen.size() < limit; ++c) {
        const long rest = m - a * a - b * b - c * c;
        if (rest < 0) continue;
        const long d = std::lround(std::sqrt(double(rest)));
        if (d * d != rest) continue;
        for (long dd : {d, -d}) { add(a * a + b * b - c * c - dd * dd, 2 * (a * dd + b * c), 2 * (b * dd - a * c)); }
      }
    }
  }
  return xyz;
}

std::vector<KnownSet> KnownSets() {
  std::vector<KnownSet> sets;
  {  // all equal: radius 0
    KnownSet s{"all_equal", {}, {1.5, -2.25, 1e3}, 0};
    for (int i = 0; i < 1000; ++i) s.xyz.insert(s.xyz.end(), {1.5, -2.25, 1e3});
    sets.push_back(s);
  }
  {  // two distinct points repeated: the midpoint, half the distance
    KnownSet s{"two_repeated", {}, {0.5, 2, -1}, 0};
    for (int i = 0; i < 999; ++i) {
      if (i % 7 < 3) s.xyz.insert(s.xyz.end(), {-1, 4, -3});
      else s.xyz.insert(s.xyz.end(), {2, 0, 1});
    }
    s.r2 = mpq_class(9 + 16 + 16, 4);
    sets.push_back(s);
  }
  {  // exactly collinear along (1, 2, -2) (length 3): t in [-40, 60]
    KnownSet s{"collinear", {}, {10, 20, -20}, 0};
    for (int i = 0; i < 1001; ++i) {
      const double t = -40 + (i * 37) % 101;
      s.xyz.insert(s.xyz.end(), {t, 2 * t, -2 * t});
    }
    s.r2 = mpq_class(50 * 3) * (50 * 3);
    sets.push_back(s);
  }
  {  // coplanar: the square [-8, 8]^2 at z = 3 and points inside it
    KnownSet s{"coplanar", {}, {0, 0, 3}, 128};
    for (double c : {-8.0, 8.0}) {
      for (double d : {-8.0, 8.0}) s.xyz.insert(s.xyz.end(), {c, d, 3});
    }
    testing::Rng rng(5);
    for (int i = 0; i < 5000; ++i) s.xyz.insert(s.xyz.end(), {rng.Uniform(-8, 8), rng.Uniform(-8, 8), 3});
    sets.push_back(s);
  }
  {  // co-circular: the 12 integer points of x^2 + y^2 = 625 (+ rotations), shifted, many times
    KnownSet s{"cocircular", {}, {100, -7, 1}, 625};
    const int pts[][2] = {{7, 24}, {24, 7}, {15, 20}, {20, 15}, {25, 0}, {0, 25}};
    for (int rep = 0; rep < 50; ++rep) {
      for (auto& p : pts) {
        for (int sx : {-1, 1}) {
          for (int sy : {-1, 1}) s.xyz.insert(s.xyz.end(), {100.0 + sx * p[0], -7.0 + sy * p[1], 1.0});
        }
      }
    }
    sets.push_back(s);
  }
  {  // 100k points exactly on the sphere of radius 45045^2
    const long m = 45045;
    KnownSet s{"cospherical_100k", CosphericalPoints(m, 100000), {0, 0, 0}, 0};
    s.r2 = mpq_class(double(m * m)) * mpq_class(double(m * m));
    sets.push_back(s);
  }
  {  // the 50^3 integer lattice: the corners decide, R^2 = 3 (24.5)^2
    KnownSet s{"lattice_50", {}, {24.5, 24.5, 24.5}, mpq_class(3 * 49 * 49, 4)};
    for (int i = 0; i < 50; ++i) {
      for (int j = 0; j < 50; ++j) {
        for (int k = 0; k < 50; ++k) s.xyz.insert(s.xyz.end(), {double(i), double(j), double(k)});
      }
    }
    sets.push_back(s);
  }
  {  // the 8 corners of a 1-ulp box, repeated: R^2 = (ux^2 + uy^2 + uz^2) / 4
    const double b[3] = {1e6 + 0.1, -3.7, 1e-3};
    double t[3];
    for (int c = 0; c < 3; ++c) t[c] = std::nextafter(b[c], 1e300);
    KnownSet s{"one_ulp_box", {}, {}, 0};
    for (int rep = 0; rep < 100; ++rep) {
      for (int corner = 0; corner < 8; ++corner) {
        for (int c = 0; c < 3; ++c) s.xyz.push_back(corner >> c & 1 ? t[c] : b[c]);
      }
    }
    s.center = {(b[0] + t[0]) / 2, (b[1] + t[1]) / 2, (b[2] + t[2]) / 2};  // inexact: not compared
    for (int c = 0; c < 3; ++c) s.r2 += (Q(t[c]) - Q(b[c])) * (Q(t[c]) - Q(b[c])) / 4;
    s.center = {std::nan(""), 0, 0};
    s.limit_factor = 2;
    sets.push_back(s);
  }
  {  // float32, 1e7 from the origin (1 ulp there is 1): the cube 1e7 + [0, 20]^3 and points inside
    KnownSet s{"offset_1e7_f32", {}, {1e7 + 10, -1e7 + 10, 1e7 + 10}, 300, true};
    for (int corner = 0; corner < 8; ++corner) {
      s.xyz.insert(s.xyz.end(),
                   {1e7 + 20.0 * (corner & 1), -1e7 + 20.0 * (corner >> 1 & 1), 1e7 + 20.0 * (corner >> 2 & 1)});
    }
    testing::Rng rng(9);
    for (int i = 0; i < 20000; ++i) {
      s.xyz.insert(s.xyz.end(),
                   {1e7 + double(rng.Below(21)), -1e7 + double(rng.Below(21)), 1e7 + double(rng.Below(21))});
    }
    sets.push_back(s);
  }
  return sets;
}

/// r^2 >= R^2 exactly and r <= factor R (1 + 1e-14) + tiny.
::testing::AssertionResult RadiusMatches(double r, const mpq_class& r2, double factor) {
  const mpq_class rq = Q(r);
  if (rq * rq < r2)
    return ::testing::AssertionFailure() << "radius " << r << " below the exact " << std::sqrt(r2.get_d());
  const double exact = std::sqrt(r2.get_d());
  if (r > factor * exact * (1 + 1e-14) + 1e-300) {
    return ::testing::AssertionFailure() << "radius " << r << " exceeds the exact " << exact << " by "
                                         << (r - exact) / exact << " relative";
  }
  return ::testing::AssertionSuccess();
}

bool SameBits(const Sphere& a, const Sphere& b) {
  return std::memcmp(&a.center, &b.center, sizeof(Vec3)) == 0 && std::memcmp(&a.radius, &b.radius, 8) == 0;
}

class Degenerate : public ::testing::TestWithParam<int> {};

TEST_P(Degenerate, ExactSphereIsTheKnownOne) {
  static const std::vector<KnownSet> sets = KnownSets();
  const KnownSet& set = sets[GetParam()];
  std::vector<float> xyz32;
  PointsView view = testing::PackedView(set.xyz);
  if (set.float32) {
    xyz32 = testing::ToFloat32(set.xyz);
    for (size_t i = 0; i < xyz32.size(); ++i) ASSERT_EQ(double(xyz32[i]), set.xyz[i]) << "not exact in float";
    view = testing::PackedView(xyz32);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const MinimumSphere exact = ComputeMinimumSphere(view, {"scalar", 1});
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ degenerate ] %s: n = %zu, exact sphere r = %.17g in %.1f ms (scalar, 1 thread)\n", set.name.c_str(),
              set.xyz.size() / 3, exact.sphere.radius, ms);
  EXPECT_TRUE(RadiusMatches(exact.sphere.radius, set.r2, set.limit_factor)) << set.name;
  EXPECT_TRUE(AllExactlyInside(exact.sphere, set.xyz)) << set.name;
  if (!std::isnan(set.center.x)) {
    const double tol = 1e-12 * (std::sqrt(set.r2.get_d()) + std::fabs(set.center.x) + std::fabs(set.center.y) +
                                std::fabs(set.center.z));
    EXPECT_NEAR(exact.sphere.center.x, set.center.x, tol) << set.name;
    EXPECT_NEAR(exact.sphere.center.y, set.center.y, tol) << set.name;
    EXPECT_NEAR(exact.sphere.center.z, set.center.z, tol) << set.name;
  }
  ASSERT_GE(exact.support.size(), 1u);
  ASSERT_LE(exact.support.size(), 4u);
  for (const std::string& target : AvailableTargets()) {
    for (int threads : {1, 2, 0}) {
      const MinimumSphere other = ComputeMinimumSphere(view, {target, threads});
      EXPECT_TRUE(SameBits(other.sphere, exact.sphere)) << set.name << " " << target << "/" << threads;
      EXPECT_EQ(other.support, exact.support) << set.name << " " << target << "/" << threads;
    }
  }
  for (SphereMethod method : kHeuristics) {
    const Sphere s = ComputeSphere(view, method, {"scalar", 1});
    EXPECT_TRUE(AllExactlyInside(s, set.xyz)) << set.name << " " << SphereMethodName(method);
    const mpq_class rq = Q(s.radius);
    EXPECT_TRUE(rq * rq >= set.r2) << set.name << " " << SphereMethodName(method) << ": smaller than the minimum";
    for (const std::string& target : AvailableTargets()) {
      EXPECT_TRUE(SameBits(ComputeSphere(view, method, {target, 0}), s)) << set.name << " " << target;
    }
  }
}

TEST_P(Degenerate, SolverStaysWithinItsRoundBound) {
  static const std::vector<KnownSet> sets = KnownSets();
  const KnownSet& set = sets[GetParam()];
  const size_t n = set.xyz.size() / 3;
  // The solver's inputs are relative to a local origin, as the library passes them.
  std::vector<Vec3> p(n);
  for (size_t i = 0; i < n; ++i) {
    p[i] = {set.xyz[3 * i] - set.xyz[0], set.xyz[3 * i + 1] - set.xyz[1], set.xyz[3 * i + 2] - set.xyz[2]};
  }
  size_t bits = 0;
  while ((size_t{1} << bits) < n + 1) ++bits;
  const size_t bound = 64 + 4 * bits;  // the documented bound, ceil(log2(n + 1)) = bits
  const internal::SolvedSphere s = internal::SolveMinimumSphere(p.data(), n);
  EXPECT_LE(s.pivot_rounds, bound) << set.name;
  // The solver's own radius (before outward rounding) is within 1e-12 of the answer.
  const double exact = std::sqrt(set.r2.get_d());
  EXPECT_NEAR(s.radius, exact, 1e-12 * (exact + std::fabs(set.xyz[0]) + 1e-300)) << set.name;
}

std::string SetName(const ::testing::TestParamInfo<int>& info) {
  static const char* names[] = {"all_equal",        "two_repeated", "collinear",   "coplanar",      "cocircular",
                                "cospherical_100k", "lattice_50",   "one_ulp_box", "offset_1e7_f32"};
  return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(Sets, Degenerate, ::testing::Range(0, 9), SetName);

}  // namespace
}  // namespace bvkit
