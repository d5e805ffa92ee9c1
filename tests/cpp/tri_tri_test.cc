// The exact predicates and triangle-triangle test against independent
// rational oracles (testing/exact_geometry.h): orientations as GMP
// determinants, intersection as the feasibility of a linear program. Random
// pairs (generic doubles, small-integer grids full of touching and coplanar
// cases, float32-valued doubles) and configurations built on purpose:
// touching at a vertex, along an edge, vertex on face, coplanar overlapping /
// touching / disjoint, edges crossing, nearly coplanar (a vertex 1 ulp off),
// degenerate triangles, power-of-two scalings up to 2^+-1000 and magnitudes
// spanning 2^2000. Also: which path decides (the filter's fallback counts),
// rigid motions and the brute-force reference collide.
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/errors.h"
#include "collide/predicates.h"
#include "collide/reference_collide.h"
#include "collide/rigid_motion.h"
#include "collide/tri_tri.h"
#include "testing/exact_geometry.h"
#include "testing/point_sets.h"

namespace bvkit {
namespace {

using internal::Orient2d;
using internal::Orient3d;
using internal::TrianglesIntersect;
using testing::RationalOrient2d;
using testing::RationalOrient3d;
using testing::RationalTrianglesIntersect;
using testing::Rng;

struct Tri {
  Vec3 v[3];
};

std::string Describe(const Tri& p, const Tri& q) {
  char buf[512];
  std::string s;
  for (const Tri* t : {&p, &q}) {
    s += t == &p ? "p:" : " q:";
    for (const Vec3& v : t->v) {
      std::snprintf(buf, sizeof buf, " (%.17g, %.17g, %.17g)", v.x, v.y, v.z);
      s += buf;
    }
  }
  return s;
}

/// The largest coordinate range over the six vertices: the smallest extent
/// the plane-based TrianglesIntersect may be given (the tightest filter bound).
double ExtentOf(const Vec3 a[3], const Vec3 b[3]) {
  double e = 0;
  for (int c = 0; c < 3; ++c) {
    double lo = a[0][c], hi = a[0][c];
    for (int i = 0; i < 3; ++i) {
      lo = std::min({lo, a[i][c], b[i][c]});
      hi = std::max({hi, a[i][c], b[i][c]});
    }
    e = std::max(e, hi - lo);
  }
  return e;
}

/// TrianglesIntersect with precomputed planes and the tightest extent.
bool PlaneTrianglesIntersect(const Vec3 a[3], const Vec3 b[3]) {
  return internal::TrianglesIntersect(a, internal::MakeTrianglePlane(a), b, internal::MakeTrianglePlane(b),
                                      ExtentOf(a, b));
}

/// TrianglesIntersect on every ordering: both argument orders, every
/// permutation of each triangle's vertices (36 x 2 calls), which must all agree;
/// the same for the plane-based entry (its filter bound is the one under test).
::testing::AssertionResult AgreesWithOracle(const Tri& p, const Tri& q, bool* answer = nullptr) {
  const bool expected = RationalTrianglesIntersect(p.v, q.v);
  if (answer) *answer = expected;
  int perm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  for (auto& pp : perm) {
    for (auto& qp : perm) {
      const Vec3 a[3] = {p.v[pp[0]], p.v[pp[1]], p.v[pp[2]]};
      const Vec3 b[3] = {q.v[qp[0]], q.v[qp[1]], q.v[qp[2]]};
      for (int swap = 0; swap < 2; ++swap) {
        const bool got = swap ? TrianglesIntersect(b, a) : TrianglesIntersect(a, b);
        if (got != expected) {
          return ::testing::AssertionFailure() << "TrianglesIntersect says " << got << ", exact " << expected << " for "
                                               << Describe(p, q) << (swap ? " (swapped)" : "");
        }
        const bool planes = swap ? PlaneTrianglesIntersect(b, a) : PlaneTrianglesIntersect(a, b);
        if (planes != expected) {
          return ::testing::AssertionFailure() << "TrianglesIntersect with planes says " << planes << ", exact "
                                               << expected << " for " << Describe(p, q) << (swap ? " (swapped)" : "");
        }
      }
    }
  }
  return ::testing::AssertionSuccess();
}

/// Whether scaling by 2^e loses nothing (no coordinate under- or overflows).
bool ScalesExactly(const Tri& t, int e) {
  for (const Vec3& v : t.v) {
    for (int k = 0; k < 3; ++k) {
      const double s = std::ldexp(v[k], e);
      if (!std::isfinite(s) || std::ldexp(s, -e) != v[k]) return false;
    }
  }
  return true;
}

Tri Scaled(const Tri& t, int e) {
  Tri s;
  for (int i = 0; i < 3; ++i) s.v[i] = {std::ldexp(t.v[i].x, e), std::ldexp(t.v[i].y, e), std::ldexp(t.v[i].z, e)};
  return s;
}

Vec3 RandomPoint(Rng& rng, double lo, double hi) {
  return {rng.Uniform(lo, hi), rng.Uniform(lo, hi), rng.Uniform(lo, hi)};
}

Vec3 GridPoint(Rng& rng, int n) { return {double(rng.Below(n)), double(rng.Below(n)), double(rng.Below(n))}; }

// --- Predicates ------------------------------------------------------------

TEST(Predicates, MatchRationalsOnRandomAndDegenerateInputs) {
  Rng rng(11);
  auto& fb = internal::ThreadPredicateFallbacks();
  for (int i = 0; i < 20000; ++i) {
    Vec3 a, b, c, d;
    switch (i % 4) {
      case 0:  // generic
        a = RandomPoint(rng, -1, 1), b = RandomPoint(rng, -1, 1), c = RandomPoint(rng, -1, 1),
        d = RandomPoint(rng, -1, 1);
        break;
      case 1:  // small grid: many exact zeros
        a = GridPoint(rng, 3), b = GridPoint(rng, 3), c = GridPoint(rng, 3), d = GridPoint(rng, 3);
        break;
      case 2: {  // d on the plane abc up to rounding: the filter's hard cases
        a = RandomPoint(rng, -1, 1), b = RandomPoint(rng, -1, 1), c = RandomPoint(rng, -1, 1);
        const double s = rng.Uniform(), t = rng.Uniform();
        d = a + (b - a) * s + (c - a) * t;
        break;
      }
      default: {  // far from the origin, nearly collinear
        const Vec3 o = RandomPoint(rng, 1e6, 2e6), e = RandomPoint(rng, -1, 1);
        a = o, b = o + e, c = o + e * 2.0 + Vec3(0x1p-30, 0, 0) * rng.Uniform(), d = RandomPoint(rng, 1e6, 2e6);
      }
    }
    const int expected = RationalOrient3d(a, b, c, d);
    ASSERT_EQ(Orient3d(a, b, c, d), expected) << i;
    int sign = 2;
    ASSERT_TRUE(internal::Orient3dExpansion(a, b, c, d, &sign));
    ASSERT_EQ(sign, expected) << i;
    ASSERT_EQ(internal::Orient3dFixedPoint(a, b, c, d), expected) << i;
    const int e2 = RationalOrient2d(a.x, a.y, b.x, b.y, d.x, d.y);
    ASSERT_EQ(Orient2d(a.x, a.y, b.x, b.y, d.x, d.y), e2) << i;
    ASSERT_TRUE(internal::Orient2dExpansion(a.x, a.y, b.x, b.y, d.x, d.y, &sign));
    ASSERT_EQ(sign, e2) << i;
    ASSERT_EQ(internal::Orient2dFixedPoint(a.x, a.y, b.x, b.y, d.x, d.y), e2) << i;
  }
  EXPECT_GT(fb.expansion, 0u);  // the rounded and grid cases reach the exact path
}

TEST(Predicates, FilterDecidesClearCasesAndFallsBackOnZeros) {
  auto& fb = internal::ThreadPredicateFallbacks();
  Rng rng(12);
  // Well-conditioned: unit-sized tetrahedra with volume far above the bound.
  const uint64_t before = fb.expansion + fb.fixed_point;
  int decided = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 a(0, 0, 0), b(1, rng.Uniform(), 0), c(rng.Uniform(), 1, 0), d = RandomPoint(rng, 0.25, 1);
    ASSERT_EQ(Orient3d(a, b, c, d), RationalOrient3d(a, b, c, d));
    ++decided;
  }
  EXPECT_EQ(fb.expansion + fb.fixed_point, before) << "the filter left clear cases undecided";
  // Exactly zero determinants: the filter can never decide them (|D~| is then
  // within its bound), so each call falls back exactly once.
  const uint64_t zero_before = fb.expansion;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a = GridPoint(rng, 1000), b = GridPoint(rng, 1000), c = GridPoint(rng, 1000);
    const Vec3 d = a + (b - a) * 2.0 + (c - a) * 3.0;  // exact: small integers
    ASSERT_EQ(Orient3d(a, b, c, d), 0);
    ASSERT_EQ(Orient2d(a.x, a.y, b.x, b.y, 2 * b.x - a.x, 2 * b.y - a.y), 0);
  }
  EXPECT_EQ(fb.expansion - zero_before, 2000u);
  // One ulp off a tilted plane at 1e6: below the filter's resolution (an
  // axis-aligned plane would not be: its permanent is as small as its
  // determinant), decided exactly.
  const uint64_t near_before = fb.expansion;
  const Vec3 a(3e6, 0, 0), b(0, 3e6, 0), c(0, 0, 3e6);
  const Vec3 up(1e6, 1e6, std::nextafter(1e6, 2e6)), down(1e6, 1e6, std::nextafter(1e6, 0.0)), on(1e6, 1e6, 1e6);
  EXPECT_EQ(Orient3d(a, b, c, up), RationalOrient3d(a, b, c, up));
  EXPECT_EQ(Orient3d(a, b, c, down), RationalOrient3d(a, b, c, down));
  EXPECT_NE(Orient3d(a, b, c, up), 0);
  EXPECT_EQ(Orient3d(a, b, c, up), -Orient3d(a, b, c, down));
  EXPECT_EQ(Orient3d(a, b, c, on), 0);
  EXPECT_EQ(fb.expansion - near_before, 6u);  // six calls above
}

TEST(Predicates, ExtremeRangesGoToTheFixedPointSum) {
  auto& fb = internal::ThreadPredicateFallbacks();
  Rng rng(13);
  const uint64_t before = fb.fixed_point;
  int fixed = 0;
  for (int i = 0; i < 2000; ++i) {
    // Coordinates from 2^-1074 (subnormal) to 2^1000, points nearly coplanar
    // in the huge coordinates so that the tiny ones matter.
    auto mag = [&] { return std::ldexp(rng.Uniform(0.5, 1), int(rng.Below(2074)) - 1074); };
    const double big = std::ldexp(1.0, 900 + int(rng.Below(100)));
    const Vec3 a(0, 0, mag()), b(big, 0, mag()), c(0, big, (i % 2) ? -mag() : mag()), d(big, big, mag());
    const int expected = RationalOrient3d(a, b, c, d);
    ASSERT_EQ(Orient3d(a, b, c, d), expected) << i;
    ASSERT_EQ(internal::Orient3dFixedPoint(a, b, c, d), expected) << i;
    int sign = 2;
    if (!internal::Orient3dExpansion(a, b, c, d, &sign)) ++fixed;
    const double y0 = mag(), y1 = mag(), y2 = mag();
    ASSERT_EQ(Orient2d(0, y0, big, y1, 2 * big, y2), RationalOrient2d(0, y0, big, y1, 2 * big, y2)) << i;
  }
  EXPECT_GT(fixed, 100);
  EXPECT_GT(fb.fixed_point - before, 100u);
}

// --- Triangle-triangle: random pairs -----------------------------------------

TEST(TriTri, RandomGenericPairs) {
  Rng rng(21);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    Tri p, q;
    for (auto& v : p.v) v = RandomPoint(rng, 0, 1);
    for (auto& v : q.v) v = RandomPoint(rng, 0.3, 1.3);
    bool answer = false;
    ASSERT_TRUE(AgreesWithOracle(p, q, &answer)) << i;
    hits += answer;
  }
  EXPECT_GT(hits, 150);
  EXPECT_LT(hits, 2850);
}

TEST(TriTri, RandomGridPairsFullOfTouchingAndCoplanarCases) {
  // Vertices on a 3x3x3 or 4x4x4 grid: shared vertices, edges along edges,
  // coplanar pairs and degenerate triangles at every turn.
  Rng rng(22);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const int n = i % 2 ? 3 : 4;
    Tri p, q;
    for (auto& v : p.v) v = GridPoint(rng, n);
    for (auto& v : q.v) v = GridPoint(rng, n);
    if (i % 5 == 0) q.v[1] = q.v[0];                            // a segment (or a point)
    if (i % 7 == 0) p.v[2] = p.v[0] + (p.v[1] - p.v[0]) * 2.0;  // collinear
    bool answer = false;
    ASSERT_TRUE(AgreesWithOracle(p, q, &answer)) << i;
    hits += answer;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_LT(hits, 3900);
}

TEST(TriTri, RandomFloat32ValuedPairsAndTheirScalings) {
  Rng rng(23);
  for (int i = 0; i < 1500; ++i) {
    Tri p, q;
    for (auto& v : p.v) v = {double(float(rng.Uniform())), double(float(rng.Uniform())), double(float(rng.Uniform()))};
    // q shares an edge of p moved by a float ulp or so, or a vertex, often
    q.v[0] = p.v[0];
    q.v[1] = {double(std::nextafter(float(p.v[1].x), 2.0f)), p.v[1].y, p.v[1].z};
    q.v[2] = {double(float(rng.Uniform())), double(float(rng.Uniform())), double(float(rng.Uniform()))};
    if (i % 3 == 0) q.v[0] = {double(float(rng.Uniform())), double(float(rng.Uniform())), double(float(rng.Uniform()))};
    bool answer = false;
    ASSERT_TRUE(AgreesWithOracle(p, q, &answer)) << i;
    for (int e : {-1000, -20, -7, 7, 20, 1000}) {
      ASSERT_EQ(TrianglesIntersect(Scaled(p, e).v, Scaled(q, e).v), answer) << i << " scaled by 2^" << e;
    }
  }
}

// --- Triangle-triangle: configurations built on purpose -----------------------

struct Case {
  const char* name;
  Tri p, q;
  bool intersect;
};

std::vector<Case> BuiltCases() {
  const Vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const double up = std::nextafter(0.0, 1.0);  // smallest subnormal
  const double ulp_above_1 = std::nextafter(1.0, 2.0);
  std::vector<Case> c = {
      {"shared vertex, planes apart", {{o, x, y}}, {{o, Vec3(-1, 0, 1), Vec3(0, -1, 1)}}, true},
      {"vertex on vertex only", {{o, x, y}}, {{o, Vec3(-1, -1, 1), Vec3(-1, -2, 1)}}, true},
      {"shared edge, folded", {{o, x, y}}, {{o, x, z}}, true},
      {"edge touches edge interior", {{o, x, y}}, {{Vec3(0.5, 0, 0), Vec3(0.5, -1, 1), Vec3(0.5, -1, -1)}}, true},
      {"vertex on face interior", {{o, x, y}}, {{Vec3(0.25, 0.25, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)}}, true},
      {"vertex 1 ulp above face", {{o, x, y}}, {{Vec3(0.25, 0.25, up), Vec3(0, 0, 1), Vec3(1, 1, 1)}}, false},
      {"vertex 1 ulp below face (pierces)", {{o, x, y}}, {{Vec3(0.25, 0.25, -up), Vec3(0, 0, 1), Vec3(1, 1, 1)}}, true},
      {"piercing", {{o, x, y}}, {{Vec3(0.2, 0.2, -1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}}, true},
      {"edge through edge (crossing)",
       {{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)}},
       {{Vec3(0, -1, 0), Vec3(0, 1, 0), Vec3(0, 0, -1)}},
       true},
      {"edges skew, 1 ulp apart",
       {{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)}},
       {{Vec3(0, -1, -up), Vec3(0, 1, -up), Vec3(0, 0, -1)}},
       false},
      {"parallel planes", {{o, x, y}}, {{z, x + z, y + z}}, false},
      {"coplanar overlapping",
       {{o, Vec3(2, 0, 0), Vec3(0, 2, 0)}},
       {{Vec3(1, 1, 0) * 0.5, Vec3(3, 0.5, 0), Vec3(0.5, 3, 0)}},
       true},
      {"coplanar one inside the other",
       {{o, Vec3(4, 0, 0), Vec3(0, 4, 0)}},
       {{Vec3(1, 1, 0), Vec3(2, 1, 0), Vec3(1, 2, 0)}},
       true},
      {"coplanar sharing an edge", {{o, x, y}}, {{x, y, Vec3(1, 1, 0)}}, true},
      {"coplanar vertex on edge",
       {{o, Vec3(2, 0, 0), Vec3(0, 2, 0)}},
       {{Vec3(1, 0, 0), Vec3(1, -1, 0), Vec3(2, -1, 0)}},
       true},
      {"coplanar vertex to vertex", {{o, x, y}}, {{x, Vec3(2, 0, 0), Vec3(2, -1, 0)}}, true},
      {"coplanar disjoint by 1 ulp", {{o, x, y}}, {{Vec3(ulp_above_1, 0, 0), Vec3(2, 0, 0), Vec3(2, -1, 0)}}, false},
      {"coplanar disjoint, boxes overlap",
       {{o, Vec3(2, 0, 0), Vec3(0, 2, 0)}},
       {{Vec3(2, 2, 0), Vec3(1.1, 1, 0), Vec3(1, 1.1, 0)}},
       false},
      {"tilted coplanar overlapping",
       {{Vec3(0, 0, 0), Vec3(3, 0, 3), Vec3(0, 3, 3)}},
       {{Vec3(1, 1, 2), Vec3(-1, 0, -1), Vec3(2, 2, 4)}},
       true},
      {"identical", {{o, x, y}}, {{o, x, y}}, true},
      {"segment piercing a face", {{o, x, y}}, {{Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 1)}}, true},
      {"segment ending on a face", {{o, x, y}}, {{Vec3(0.2, 0.2, 0), Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 0.5)}}, true},
      {"segment stopping 1 ulp short",
       {{o, x, y}},
       {{Vec3(0.2, 0.2, up), Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 0.5)}},
       false},
      {"segment in the plane, crossing", {{o, x, y}}, {{Vec3(-1, 0.3, 0), Vec3(2, 0.3, 0), Vec3(0.5, 0.3, 0)}}, true},
      {"segment in the plane, outside",
       {{o, x, y}},
       {{Vec3(-1, -0.3, 0), Vec3(2, -0.3, 0), Vec3(0.5, -0.3, 0)}},
       false},
      {"segment on the line of an edge, beyond it",
       {{o, x, y}},
       {{Vec3(2, 0, 0), Vec3(3, 0, 0), Vec3(2.5, 0, 0)}},
       false},
      {"segment overlapping an edge", {{o, x, y}}, {{Vec3(0.5, 0, 0), Vec3(3, 0, 0), Vec3(2.5, 0, 0)}}, true},
      {"segment passing beside", {{o, x, y}}, {{Vec3(0.6, 0.6, -1), Vec3(0.6, 0.6, 1), Vec3(0.6, 0.6, 1)}}, false},
      {"point on face", {{o, x, y}}, {{Vec3(0.25, 0.5, 0), Vec3(0.25, 0.5, 0), Vec3(0.25, 0.5, 0)}}, true},
      {"point on an edge", {{o, x, y}}, {{Vec3(0.5, 0.5, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0.5, 0)}}, true},
      {"point off the face", {{o, x, y}}, {{Vec3(0.25, 0.5, up), Vec3(0.25, 0.5, up), Vec3(0.25, 0.5, up)}}, false},
      {"point at a vertex", {{o, x, y}}, {{x, x, x}}, true},
      {"segments crossing",
       {{Vec3(-1, 0, 0), Vec3(1, 0, 0), o}},
       {{Vec3(0, -1, 0), Vec3(0, 1, 0), Vec3(0, 1, 0)}},
       true},
      {"segments skew",
       {{Vec3(-1, 0, 0), Vec3(1, 0, 0), o}},
       {{Vec3(0, -1, up), Vec3(0, 1, up), Vec3(0, 1, up)}},
       false},
      {"segments collinear overlapping",
       {{o, Vec3(2, 2, 2), x + y + z}},
       {{Vec3(1.5, 1.5, 1.5), Vec3(3, 3, 3), Vec3(3, 3, 3)}},
       true},
      {"segments collinear touching",
       {{o, Vec3(2, 2, 2), x + y + z}},
       {{Vec3(2, 2, 2), Vec3(3, 3, 3), Vec3(3, 3, 3)}},
       true},
      {"segments collinear apart",
       {{o, Vec3(2, 2, 2), x + y + z}},
       {{Vec3(2.5, 2.5, 2.5), Vec3(3, 3, 3), Vec3(3, 3, 3)}},
       false},
      {"segments parallel", {{o, x, x}}, {{y, x + y, y}}, false},
      {"point on segment", {{o, Vec3(2, 2, 2), o}}, {{x + y + z, x + y + z, x + y + z}}, true},
      {"point beside segment",
       {{o, Vec3(2, 2, 2), o}},
       {{Vec3(1, 1, ulp_above_1), Vec3(1, 1, ulp_above_1), Vec3(1, 1, ulp_above_1)}},
       false},
      {"points equal", {{x, x, x}}, {{x, x, x}}, true},
      {"points differ", {{x, x, x}}, {{y, y, y}}, false},
  };
  return c;
}

TEST(TriTri, BuiltConfigurations) {
  for (const Case& c : BuiltCases()) {
    SCOPED_TRACE(c.name);
    bool oracle = false;
    EXPECT_TRUE(AgreesWithOracle(c.p, c.q, &oracle));
    EXPECT_EQ(oracle, c.intersect) << "the case's own expectation disagrees with the oracle";
    // The same answers under power-of-two scalings (where the scaling is
    // exact: the subnormal offsets do not survive scaling down).
    int scalings = 0;
    for (int e : {-1000, -600, -20, -19, -7, -2, -1, 1, 2, 7, 19, 20, 600, 1000}) {
      if (!ScalesExactly(c.p, e) || !ScalesExactly(c.q, e)) continue;
      ++scalings;
      EXPECT_EQ(TrianglesIntersect(Scaled(c.p, e).v, Scaled(c.q, e).v), c.intersect) << "scaled by 2^" << e;
    }
    EXPECT_GE(scalings, 7);
  }
}

TEST(TriTri, NearlyCoplanarPairsUlpsApart) {
  // q in p's plane up to rounding, then nudged by k ulps along z: every answer
  // is decided exactly, compared with the oracle.
  Rng rng(24);
  int changes = 0;
  for (int i = 0; i < 300; ++i) {
    Tri p;
    for (auto& v : p.v) v = RandomPoint(rng, -1, 1);
    const Vec3 n = Cross(p.v[1] - p.v[0], p.v[2] - p.v[0]);
    if (std::fabs(n.z) < 0.1) continue;
    Tri q;
    for (auto& v : q.v) {
      // a point on p's plane (solved for z) near p's centroid
      const double px = rng.Uniform(-1, 1), py = rng.Uniform(-1, 1);
      const double pz = p.v[0].z - (n.x * (px - p.v[0].x) + n.y * (py - p.v[0].y)) / n.z;
      v = {px, py, pz};
    }
    bool prev = false;
    for (int k = -3; k <= 3; ++k) {
      Tri qk = q;
      for (auto& v : qk.v) {
        for (int s = 0; s < std::abs(k); ++s) v.z = std::nextafter(v.z, k > 0 ? 2.0 : -2.0);
      }
      bool answer = false;
      ASSERT_TRUE(AgreesWithOracle(p, qk, &answer)) << i << " k " << k;
      if (k > -3 && answer != prev) ++changes;
      prev = answer;
    }
  }
  EXPECT_GT(changes, 0);  // some nudges do flip the answer
}

TEST(TriTri, PlaneFilterDecidesClearPairsAndFallsBackOnTouchingOnes) {
  // Clear pairs are decided by the per-pair bound alone; exactly touching or
  // coplanar ones (a zero determinant) always reach the exact path.
  const Tri p{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}};
  const Tri crossing{{Vec3(0.2, 0.2, -1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}};
  const Tri above{{Vec3(0.2, 0.2, 0.5), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}};
  const Tri touching{{Vec3(0.2, 0.2, 0), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}};
  const Tri coplanar{{Vec3(0.5, 0.5, 0), Vec3(2, 0.5, 0), Vec3(0.5, 2, 0)}};
  for (const Tri* q : {&crossing, &above}) {
    const uint64_t before = internal::ThreadPredicateFallbacks().expansion;
    EXPECT_EQ(PlaneTrianglesIntersect(p.v, q->v), q == &crossing);
    EXPECT_EQ(internal::ThreadPredicateFallbacks().expansion, before);
  }
  for (const Tri* q : {&touching, &coplanar}) {
    const uint64_t before = internal::ThreadPredicateFallbacks().expansion;
    EXPECT_TRUE(PlaneTrianglesIntersect(p.v, q->v));
    EXPECT_GT(internal::ThreadPredicateFallbacks().expansion, before);
  }
  // Near-touching: the lone vertex 1..4 ulps off the plane, at coordinates
  // up to 2^20 (the bound scales with the extent): decided exactly.
  Rng rng(31);
  for (int i = 0; i < 200; ++i) {
    const double scale = std::ldexp(1.0, int(rng.Uniform(-20, 20)));
    Tri a, b;
    // a tilted, b's first vertex on a's plane up to rounding (inside a, or
    // beyond one of its edges), then nudged by 0..4 ulps along z.
    for (int k = 0; k < 3; ++k) a.v[k] = RandomPoint(rng, -1, 1) * scale;
    const double s1 = rng.Uniform(-0.2, 0.7), t1 = rng.Uniform(-0.2, 0.7);
    b.v[0] = a.v[0] + (a.v[1] - a.v[0]) * s1 + (a.v[2] - a.v[0]) * t1;
    b.v[1] = b.v[0] + RandomPoint(rng, -1, 1) * scale;
    b.v[2] = b.v[0] + RandomPoint(rng, -1, 1) * scale;
    for (int u = 0; u < int(i % 5); ++u) b.v[0].z = std::nextafter(b.v[0].z, i % 2 ? 4 * scale : -4 * scale);
    ASSERT_TRUE(AgreesWithOracle(a, b)) << i;
  }
}

TEST(TriTri, MagnitudesSpanningTheWholeDoubleRange) {
  // A huge triangle with a subnormal-thin offset: only the fixed-point sum is exact here.
  const double tiny = std::nextafter(0.0, 1.0), big = 0x1p1000;
  const Tri p{{Vec3(0, 0, 0), Vec3(big, 0, 0), Vec3(0, big, 0)}};
  const Tri above{{Vec3(1, 1, tiny), Vec3(2, 1, big), Vec3(1, 2, big)}};
  const Tri below{{Vec3(1, 1, -tiny), Vec3(2, 1, big), Vec3(1, 2, big)}};
  const Tri tilted{{Vec3(big, tiny, -tiny), Vec3(big, tiny, tiny), Vec3(2 * big, 0, 0)}};
  for (const Tri* q : {&above, &below, &tilted}) EXPECT_TRUE(AgreesWithOracle(p, *q));
  EXPECT_FALSE(TrianglesIntersect(p.v, above.v));
  EXPECT_TRUE(TrianglesIntersect(p.v, below.v));
}

// --- Rigid motions ----------------------------------------------------------

TEST(RigidMotion, AcceptsRotationsAndAppliesThem) {
  const double c = std::cos(0.3), s = std::sin(0.3);
  const double r[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  const double t[3] = {1, 2, 3};
  const internal::RigidMotion m = internal::RigidMotionFromRt(r, t);
  const Vec3 v = internal::Apply(m, Vec3(1, 0, 0));
  EXPECT_EQ(v.x, c + 1);
  EXPECT_EQ(v.y, s + 2);
  EXPECT_EQ(v.z, 3);
  const double m4[16] = {c, -s, 0, 1, s, c, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1};
  const internal::RigidMotion n = internal::RigidMotionFromMatrix(m4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(n.t[i], t[i]);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(n.r[i][j], r[3 * i + j]);
  }
  // float32-rounded rotation: within the tolerance
  float rf[9];
  for (int i = 0; i < 9; ++i) rf[i] = float(r[i]);
  const double r32[9] = {rf[0], rf[1], rf[2], rf[3], rf[4], rf[5], rf[6], rf[7], rf[8]};
  EXPECT_NO_THROW(internal::RigidMotionFromRt(r32, t));
}

TEST(RigidMotion, RejectsWhatIsNotARotation) {
  const double t[3] = {0, 0, 0};
  const double scaled[9] = {2, 0, 0, 0, 2, 0, 0, 0, 2};
  const double reflection[9] = {-1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double sheared[9] = {1, 1e-3, 0, 0, 1, 0, 0, 0, 1};
  const double nan_r[9] = {NAN, 0, 0, 0, 1, 0, 0, 0, 1};
  const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double inf_t[3] = {0, INFINITY, 0};
  EXPECT_THROW(internal::RigidMotionFromRt(scaled, t), InputError);
  EXPECT_THROW(internal::RigidMotionFromRt(reflection, t), InputError);
  EXPECT_THROW(internal::RigidMotionFromRt(sheared, t), InputError);
  EXPECT_THROW(internal::RigidMotionFromRt(nan_r, t), InputError);
  EXPECT_THROW(internal::RigidMotionFromRt(identity, inf_t), InputError);
  const double projective[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0.5, 1};
  EXPECT_THROW(internal::RigidMotionFromMatrix(projective), InputError);
  try {
    internal::RigidMotionFromRt(reflection, t);
  } catch (const InputError& e) { EXPECT_NE(std::string(e.what()).find("reflection"), std::string::npos) << e.what(); }
}

// --- The brute-force reference collide -----------------------------------------

struct Mesh {
  std::vector<double> xyz;
  std::vector<uint32_t> tri;
  internal::TriangleMeshView View() const { return {xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3}; }
};

/// An n x n grid of squares (2 triangles each) on z = 0 over [0, n]^2, its
/// vertices lifted by bumps(x, y).
template <typename F>
Mesh Grid(int n, F height) {
  Mesh m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) { m.xyz.insert(m.xyz.end(), {double(i), double(j), height(i, j)}); }
  }
  auto id = [n](int i, int j) { return uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.tri.insert(m.tri.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

Tri TriangleOf(const Mesh& m, size_t t, const internal::RigidMotion* motion) {
  Tri out;
  for (int k = 0; k < 3; ++k) {
    const uint32_t v = m.tri[3 * t + k];
    out.v[k] = {m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]};
    if (motion) out.v[k] = internal::Apply(*motion, out.v[k]);
  }
  return out;
}

/// Every pair, no prefilter, decided by the rational oracle.
std::vector<internal::TrianglePair> OraclePairs(const Mesh& a, const Mesh& b, const internal::RigidMotion* motion) {
  std::vector<internal::TrianglePair> pairs;
  for (size_t i = 0; i < a.tri.size() / 3; ++i) {
    const Tri ta = TriangleOf(a, i, nullptr);
    for (size_t j = 0; j < b.tri.size() / 3; ++j) {
      const Tri tb = TriangleOf(b, j, motion);
      if (RationalTrianglesIntersect(ta.v, tb.v)) pairs.push_back({uint32_t(i), uint32_t(j)});
    }
  }
  return pairs;
}

TEST(ReferenceCollide, MatchesTheOracleOnGridsWithTouchingAndCoplanarParts) {
  // a: a flat 5x5 grid; b: a bumpy grid that dips to z = 0 (touching, coplanar
  // patches) and below it, shifted by half a cell.
  const Mesh a = Grid(5, [](int, int) { return 0.0; });
  Mesh b = Grid(5, [](int i, int j) { return double((i + j) % 3) - 1.0; });
  for (size_t v = 0; v < b.xyz.size(); v += 3) b.xyz[v] += 0.5;
  const auto expected = OraclePairs(a, b, nullptr);
  const auto got = internal::ReferenceCollide(a.View(), b.View());
  EXPECT_EQ(got, expected);
  EXPECT_GT(expected.size(), 20u);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  // A mesh against itself: every triangle meets itself and its neighbours.
  const auto self = internal::ReferenceCollide(a.View(), a.View());
  EXPECT_EQ(self, OraclePairs(a, a, nullptr));
  // Under a rotation about z by 90 degrees about the grid's centre (exact in
  // doubles: R has entries 0 and +-1) and a generic rotation.
  const double r90[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  const double t90[3] = {5, 0, 0};
  const internal::RigidMotion m90 = internal::RigidMotionFromRt(r90, t90);
  EXPECT_EQ(internal::ReferenceCollide(a.View(), b.View(), &m90), OraclePairs(a, b, &m90));
  const double c = std::cos(0.4), s = std::sin(0.4);
  const double rg[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
  const double tg[3] = {0.25, 0.5, 0.1};
  const internal::RigidMotion mg = internal::RigidMotionFromRt(rg, tg);
  const auto rotated = internal::ReferenceCollide(a.View(), b.View(), &mg);
  EXPECT_EQ(rotated, OraclePairs(a, b, &mg));
  EXPECT_GT(rotated.size(), 5u);
}

TEST(ReferenceCollide, RejectsBadMeshes) {
  Mesh a = Grid(2, [](int, int) { return 0.0; });
  Mesh bad_index = a;
  bad_index.tri[4] = 99;
  EXPECT_THROW(internal::ReferenceCollide(a.View(), bad_index.View()), InputError);
  Mesh nan = a;
  nan.xyz[7] = NAN;
  EXPECT_THROW(internal::ReferenceCollide(nan.View(), a.View()), InputError);
  // Finite vertices that overflow under the motion.
  Mesh huge = a;
  huge.xyz[0] = 1.7e308;
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, t[3] = {1.7e308, 0, 0};
  const internal::RigidMotion m = internal::RigidMotionFromRt(r, t);
  EXPECT_THROW(internal::ReferenceCollide(a.View(), huge.View(), &m), InputError);
}

}  // namespace
}  // namespace bvkit
