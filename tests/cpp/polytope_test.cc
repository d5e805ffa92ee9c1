// Tests of KdopPolytope: exact shapes with known counts (box, cube cut by the
// corner planes), random clouds' k-DOPs checked for containment, closedness,
// Euler characteristic and volume, and degenerate k-DOPs that must not crash.
// k-DOPs are built here by hand (normal tables, projections in double), so the
// test needs nothing from the library but KdopPolytope.
#include "bvkit/polytope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "bvkit/kdop.h"
#include "bvkit/normal_sets.h"
#include "bvkit/vec3.h"

namespace bvkit {
namespace {

constexpr int kFixedKs[] = {6, 14, 18, 26, 98};

std::vector<Vec3> UnitNormals(int k) {
  const FixedNormalSet set = FixedSetForK(k);
  std::vector<Vec3> normals;
  for (size_t i = 0; i < set.count; ++i) {
    const Vec3 n(set.table[i].x, set.table[i].y, set.table[i].z);
    normals.push_back(n * (1.0 / Length(n)));
  }
  return normals;
}

Kdop KdopOf(const std::vector<Vec3>& points, const std::vector<Vec3>& normals) {
  Kdop kdop;
  kdop.normals = normals;
  for (const Vec3& n : normals) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& p : points) {
      lo = std::min(lo, Dot(n, p));
      hi = std::max(hi, Dot(n, p));
    }
    kdop.lo.push_back(lo);
    kdop.hi.push_back(hi);
  }
  return kdop;
}

// The cube [-1, 1]^3 intersected with |x +- y +- z| <= cut (a 14-DOP).
Kdop CutCube(double cut) {
  Kdop kdop;
  kdop.normals = UnitNormals(14);
  for (size_t i = 0; i < kdop.normals.size(); ++i) {
    const double bound = i < 3 ? 1.0 : cut / std::sqrt(3.0);
    kdop.lo.push_back(-bound);
    kdop.hi.push_back(bound);
  }
  return kdop;
}

double Diameter(const Polytope& poly) {
  double d = 0.0;
  for (const Vec3& a : poly.vertices) {
    for (const Vec3& b : poly.vertices) d = std::max(d, Length(a - b));
  }
  return d;
}

// Every directed edge appears once and its reverse once: closed, consistently
// oriented, edge-manifold.
::testing::AssertionResult IsClosed(const Polytope& poly) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& t : poly.triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      if (a == b) return ::testing::AssertionFailure() << "repeated index " << a;
      if (a >= poly.vertices.size()) return ::testing::AssertionFailure() << "index " << a;
      ++directed[{a, b}];
    }
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) {
      return ::testing::AssertionFailure()
             << "edge " << edge.first << "->" << edge.second << " used " << count << " times";
    }
    if (directed.count({edge.second, edge.first}) == 0) {
      return ::testing::AssertionFailure() << "edge " << edge.first << "->" << edge.second << " has no twin";
    }
  }
  return ::testing::AssertionSuccess();
}

int EulerCharacteristic(const Polytope& poly) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  std::set<uint32_t> used;
  for (const auto& t : poly.triangles) {
    for (int e = 0; e < 3; ++e) {
      edges.insert({std::min(t[e], t[(e + 1) % 3]), std::max(t[e], t[(e + 1) % 3])});
      used.insert(t[e]);
    }
  }
  return static_cast<int>(used.size()) - static_cast<int>(edges.size()) + static_cast<int>(poly.triangles.size());
}

// Divergence theorem, about the vertex centroid (less cancellation).
double Volume(const Polytope& poly) {
  Vec3 c;
  for (const Vec3& v : poly.vertices) c = c + v;
  c = c * (1.0 / static_cast<double>(poly.vertices.size()));
  double six_v = 0.0;
  for (const auto& t : poly.triangles) {
    six_v += Dot(poly.vertices[t[0]] - c, Cross(poly.vertices[t[1]] - c, poly.vertices[t[2]] - c));
  }
  return six_v / 6.0;
}

// Every vertex inside every slab; every slab touched by some vertex on both
// sides (the k-DOP is tight, so each of its planes supports the polytope).
void ExpectVerticesOnKdop(const Kdop& kdop, const Polytope& poly, double tol) {
  for (size_t i = 0; i < kdop.normals.size(); ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& v : poly.vertices) {
      const double d = Dot(kdop.normals[i], v);
      EXPECT_GE(d, kdop.lo[i] - tol) << "slab " << i;
      EXPECT_LE(d, kdop.hi[i] + tol) << "slab " << i;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    EXPECT_NEAR(lo, kdop.lo[i], tol) << "slab " << i;
    EXPECT_NEAR(hi, kdop.hi[i], tol) << "slab " << i;
  }
}

// Every point on the inner side of every non-degenerate triangle's plane.
void ExpectPointsInside(const std::vector<Vec3>& points, const Polytope& poly, double tol) {
  const double diameter = Diameter(poly);
  for (const auto& t : poly.triangles) {
    const Vec3& a = poly.vertices[t[0]];
    const Vec3 n = Cross(poly.vertices[t[1]] - a, poly.vertices[t[2]] - a);
    const double length = Length(n);
    if (length <= 1e-9 * diameter * diameter) continue;  // sliver: normal not meaningful
    for (const Vec3& p : points) {
      ASSERT_LE(Dot(n, p - a) / length, tol) << "triangle " << t[0] << " " << t[1] << " " << t[2];
    }
  }
}

bool InKdop(const Kdop& kdop, const Vec3& p) {
  for (size_t i = 0; i < kdop.normals.size(); ++i) {
    const double d = Dot(kdop.normals[i], p);
    if (d < kdop.lo[i] || d > kdop.hi[i]) return false;
  }
  return true;
}

TEST(KdopPolytope, AabbShapedSixDopIsABox) {
  Kdop kdop;
  kdop.normals = UnitNormals(6);
  kdop.lo = {1.0, -2.0, 0.0};
  kdop.hi = {3.0, 0.5, 4.0};
  const Polytope poly = KdopPolytope(kdop);
  ASSERT_EQ(poly.vertices.size(), 8u);
  EXPECT_EQ(poly.triangles.size(), 12u);
  EXPECT_TRUE(IsClosed(poly));
  EXPECT_EQ(EulerCharacteristic(poly), 2);
  EXPECT_NEAR(Volume(poly), 2.0 * 2.5 * 4.0, 1e-12);
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 expected((corner & 1) ? 3.0 : 1.0, (corner & 2) ? 0.5 : -2.0, (corner & 4) ? 4.0 : 0.0);
    int found = 0;
    for (const Vec3& v : poly.vertices) found += Length(v - expected) < 1e-12;
    EXPECT_EQ(found, 1) << "corner " << corner;
  }
}

TEST(KdopPolytope, FarFromOriginBoxStillExact) {
  Kdop kdop;
  kdop.normals = UnitNormals(6);
  kdop.lo = {1e6, -3e6, 2e6};
  kdop.hi = {1e6 + 1.0, -3e6 + 0.25, 2e6 + 2.0};
  const Polytope poly = KdopPolytope(kdop);
  ASSERT_EQ(poly.vertices.size(), 8u);
  EXPECT_EQ(poly.triangles.size(), 12u);
  EXPECT_TRUE(IsClosed(poly));
  EXPECT_NEAR(Volume(poly), 0.5, 1e-6);
}

TEST(KdopPolytope, CornerPlanesTouchingTheCubeLeaveTheCube) {
  // |x + y + z| <= 3 touches the cube at its corners: 4 planes meet there.
  const Polytope poly = KdopPolytope(CutCube(3.0));
  EXPECT_EQ(poly.vertices.size(), 8u);
  EXPECT_EQ(poly.triangles.size(), 12u);
  EXPECT_TRUE(IsClosed(poly));
  EXPECT_NEAR(Volume(poly), 8.0, 1e-9);
}

TEST(KdopPolytope, CubeCutByCornerPlanesIsATruncatedCube) {
  // Corner tetrahedra with legs 0.5: 24 vertices, 6 octagons and 8 triangles.
  const Polytope poly = KdopPolytope(CutCube(2.5));
  EXPECT_EQ(poly.vertices.size(), 24u);
  EXPECT_EQ(poly.triangles.size(), 6u * 6u + 8u);
  EXPECT_TRUE(IsClosed(poly));
  EXPECT_EQ(EulerCharacteristic(poly), 2);
  EXPECT_NEAR(Volume(poly), 8.0 - 8.0 * (0.125 / 6.0), 1e-9);
}

TEST(KdopPolytope, CutThroughEdgeMidpointsIsACuboctahedron) {
  // Legs 1: adjacent corner cuts meet at edge midpoints (4 planes each).
  const Polytope poly = KdopPolytope(CutCube(2.0));
  EXPECT_EQ(poly.vertices.size(), 12u);
  EXPECT_EQ(poly.triangles.size(), 8u + 6u * 2u);
  EXPECT_TRUE(IsClosed(poly));
  EXPECT_EQ(EulerCharacteristic(poly), 2);
  EXPECT_NEAR(Volume(poly), 8.0 - 8.0 / 6.0, 1e-9);
}

TEST(KdopPolytope, LooseAxesAndCornerPlanesGiveAnOctahedron) {
  Kdop kdop = CutCube(1.0);
  for (int i = 0; i < 3; ++i) kdop.lo[i] = -10.0, kdop.hi[i] = 10.0;
  const Polytope poly = KdopPolytope(kdop);
  EXPECT_EQ(poly.vertices.size(), 6u);
  EXPECT_EQ(poly.triangles.size(), 8u);
  EXPECT_TRUE(IsClosed(poly));
  EXPECT_NEAR(Volume(poly), 4.0 / 3.0, 1e-9);
}

TEST(KdopPolytope, CubeCornersGiveTheCubeForEveryFixedSet) {
  std::vector<Vec3> corners;
  for (int c = 0; c < 8; ++c) { corners.push_back({c & 1 ? 1.0 : -1.0, c & 2 ? 1.0 : -1.0, c & 4 ? 1.0 : -1.0}); }
  for (int k : kFixedKs) {
    SCOPED_TRACE(k);
    const Polytope poly = KdopPolytope(KdopOf(corners, UnitNormals(k)));
    EXPECT_EQ(poly.vertices.size(), 8u);
    EXPECT_EQ(poly.triangles.size(), 12u);
    EXPECT_TRUE(IsClosed(poly));
    EXPECT_NEAR(Volume(poly), 8.0, 1e-9);
  }
}

enum class Shape { kBox, kBall, kGaussian, kFarAnisotropic, kGrid };

std::vector<Vec3> Cloud(Shape shape, size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_int_distribution<int> grid(0, 2);
  std::vector<Vec3> points;
  while (points.size() < n) {
    Vec3 p;
    switch (shape) {
      case Shape::kBox: p = {uniform(rng), uniform(rng), uniform(rng)}; break;
      case Shape::kBall:
        p = {uniform(rng), uniform(rng), uniform(rng)};
        if (LengthSquared(p) > 1.0) continue;
        break;
      case Shape::kGaussian: p = {gauss(rng), gauss(rng), gauss(rng)}; break;
      case Shape::kFarAnisotropic:
        p = {1000.0 + 5.0 * uniform(rng), -2000.0 + 0.1 * uniform(rng), 3000.0 + uniform(rng)};
        break;
      case Shape::kGrid:  // exact ties: many planes through the same points
        p = {double(grid(rng)), double(grid(rng)), double(grid(rng))};
        break;
    }
    points.push_back(p);
  }
  return points;
}

// Exact for the small-integer grid clouds, and random clouds are never flat.
bool IsCoplanar(const std::vector<Vec3>& points) {
  for (size_t i = 1; i < points.size(); ++i) {
    for (size_t j = i + 1; j < points.size(); ++j) {
      for (size_t l = j + 1; l < points.size(); ++l) {
        const Vec3 a = points[i] - points[0], b = points[j] - points[0];
        if (Dot(a, Cross(b, points[l] - points[0])) != 0.0) return false;
      }
    }
    if (i > 40) break;  // large clouds: enough triples tried
  }
  return true;
}

// pad: widen each bound by this relative amount, as the library's outward
// rounding does (planes then miss the shared extreme points by a few ulps).
void CheckCloud(const std::vector<Vec3>& points, int k, double pad) {
  Kdop kdop = KdopOf(points, UnitNormals(k));
  for (size_t i = 0; i < kdop.normals.size(); ++i) {
    kdop.lo[i] -= std::fabs(kdop.lo[i]) * pad;
    kdop.hi[i] += std::fabs(kdop.hi[i]) * pad;
  }
  const Polytope poly = KdopPolytope(kdop);
  ASSERT_GE(poly.vertices.size(), 4u);
  double aabb_volume = 1.0, size = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    aabb_volume *= kdop.hi[axis] - kdop.lo[axis];
    size = std::max(size, kdop.hi[axis] - kdop.lo[axis]);
  }
  double magnitude = 0.0;
  for (const Vec3& p : points) { magnitude = std::max({magnitude, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}); }
  const double tol = 1e-9 * size + 1e-12 * magnitude;
  ExpectVerticesOnKdop(kdop, poly, tol);
  ExpectPointsInside(points, poly, 1e-7 * size + 1e-11 * magnitude);
  EXPECT_TRUE(IsClosed(poly));
  EXPECT_EQ(EulerCharacteristic(poly), 2);
  const double volume = Volume(poly);
  EXPECT_GT(volume, 0.0);
  EXPECT_LE(volume, aabb_volume * (1.0 + 1e-9));
}

TEST(KdopPolytope, RandomCloudsGiveClosedContainingPolytopes) {
  const Shape shapes[] = {Shape::kBox, Shape::kBall, Shape::kGaussian, Shape::kFarAnisotropic, Shape::kGrid};
  const size_t sizes[] = {4, 5, 8, 20, 200, 2000};
  uint64_t seed = 1;
  for (Shape shape : shapes) {
    for (size_t n : sizes) {
      for (int k : kFixedKs) {
        for (int rep = 0; rep < 3; ++rep, ++seed) {
          const std::vector<Vec3> points = Cloud(shape, n, seed);
          if (IsCoplanar(points)) continue;  // a grid draw may be flat; tested elsewhere
          SCOPED_TRACE(::testing::Message()
                       << "shape " << static_cast<int>(shape) << " n " << n << " k " << k << " seed " << seed);
          CheckCloud(points, k, rep == 2 ? 0x1p-50 : 0.0);
          if (::testing::Test::HasFatalFailure()) return;
        }
      }
    }
  }
}

TEST(KdopPolytope, VolumeMatchesMonteCarloEstimate) {
  std::mt19937_64 rng(7);
  for (int k : kFixedKs) {
    SCOPED_TRACE(k);
    const Kdop kdop = KdopOf(Cloud(Shape::kBall, 300, 100 + k), UnitNormals(k));
    const double volume = Volume(KdopPolytope(kdop));
    std::uniform_real_distribution<double> ux(kdop.lo[0], kdop.hi[0]), uy(kdop.lo[1], kdop.hi[1]),
        uz(kdop.lo[2], kdop.hi[2]);
    const int samples = 400000;
    int inside = 0;
    for (int s = 0; s < samples; ++s) inside += InKdop(kdop, {ux(rng), uy(rng), uz(rng)});
    const double box = (kdop.hi[0] - kdop.lo[0]) * (kdop.hi[1] - kdop.lo[1]) * (kdop.hi[2] - kdop.lo[2]);
    EXPECT_NEAR(volume, box * inside / samples, 0.01 * box);
  }
}

TEST(KdopPolytope, NinetyEightDopIsFast) {
  const Kdop kdop = KdopOf(Cloud(Shape::kGaussian, 5000, 3), UnitNormals(98));
  const auto start = std::chrono::steady_clock::now();
  const Polytope poly = KdopPolytope(kdop);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(IsClosed(poly));
  EXPECT_LT(seconds, 2.0);  // a few milliseconds expected; generous for debug builds
}

TEST(KdopPolytope, FlatKdopGivesItsPolygonOnBothSides) {
  std::vector<Vec3> points = Cloud(Shape::kBox, 50, 11);
  for (Vec3& p : points) p.z = 0.5;
  for (int k : kFixedKs) {
    SCOPED_TRACE(k);
    const Kdop kdop = KdopOf(points, UnitNormals(k));
    const Polytope poly = KdopPolytope(kdop);
    ASSERT_GE(poly.vertices.size(), 3u);
    for (const Vec3& v : poly.vertices) EXPECT_NEAR(v.z, 0.5, 1e-12);
    ExpectVerticesOnKdop(kdop, poly, 1e-9);
    EXPECT_EQ(poly.triangles.size(), 2 * (poly.vertices.size() - 2));
    EXPECT_TRUE(IsClosed(poly));
    EXPECT_NEAR(Volume(poly), 0.0, 1e-12);
  }
}

TEST(KdopPolytope, TiltedFlatKdop) {
  // Flat along (1, 1, 1): the corner direction's slab has lo == hi (up to rounding).
  std::vector<Vec3> points = Cloud(Shape::kBox, 40, 12);
  for (Vec3& p : points) p.z = 1.0 - p.x - p.y;
  for (int k : {14, 26, 98}) {
    SCOPED_TRACE(k);
    const Kdop kdop = KdopOf(points, UnitNormals(k));
    const Polytope poly = KdopPolytope(kdop);
    ASSERT_GE(poly.vertices.size(), 3u);
    for (const Vec3& v : poly.vertices) EXPECT_NEAR(v.x + v.y + v.z, 1.0, 1e-9);
    EXPECT_NEAR(Volume(poly), 0.0, 1e-9);
  }
}

TEST(KdopPolytope, ThinSlabBehavesLikeFlat) {
  Kdop kdop;
  kdop.normals = UnitNormals(26);
  const Kdop cube = KdopOf(Cloud(Shape::kBox, 100, 13), kdop.normals);
  kdop = cube;
  kdop.lo[2] = 0.25;
  kdop.hi[2] = 0.25 + 1e-14;
  const Polytope poly = KdopPolytope(kdop);
  EXPECT_GE(poly.vertices.size(), 3u);
  for (const Vec3& v : poly.vertices) EXPECT_NEAR(v.z, 0.25, 1e-9);
}

TEST(KdopPolytope, SinglePointGivesOneVertex) {
  const std::vector<Vec3> points(3, Vec3(0.3, -1.7, 2.9));
  for (int k : kFixedKs) {
    SCOPED_TRACE(k);
    const Polytope poly = KdopPolytope(KdopOf(points, UnitNormals(k)));
    ASSERT_EQ(poly.vertices.size(), 1u);
    EXPECT_LT(Length(poly.vertices[0] - points[0]), 1e-12);
    EXPECT_TRUE(poly.triangles.empty());
  }
  const Polytope origin = KdopPolytope(KdopOf({Vec3()}, UnitNormals(98)));
  ASSERT_EQ(origin.vertices.size(), 1u);
  EXPECT_EQ(Length(origin.vertices[0]), 0.0);
}

TEST(KdopPolytope, SegmentGivesTwoVertices) {
  const std::vector<Vec3> axis_segment = {{-1.0, 2.0, 3.0}, {4.0, 2.0, 3.0}, {0.0, 2.0, 3.0}};
  for (int k : kFixedKs) {
    SCOPED_TRACE(k);
    const Polytope poly = KdopPolytope(KdopOf(axis_segment, UnitNormals(k)));
    ASSERT_EQ(poly.vertices.size(), 2u);
    EXPECT_TRUE(poly.triangles.empty());
    const double d0 = Length(poly.vertices[0] - axis_segment[0]);
    const double d1 = Length(poly.vertices[0] - axis_segment[1]);
    EXPECT_LT(std::min(d0, d1), 1e-12);
  }
  // Diagonal in z = 0: pinned by the 18-DOP's (1, -1, 0) slab.
  const std::vector<Vec3> diagonal = {{0.0, 0.0, 0.0}, {1.0, 1.0, 0.0}};
  for (int k : {18, 26, 98}) {
    SCOPED_TRACE(k);
    const Polytope poly = KdopPolytope(KdopOf(diagonal, UnitNormals(k)));
    EXPECT_EQ(poly.vertices.size(), 2u);
    EXPECT_TRUE(poly.triangles.empty());
  }
}

TEST(KdopPolytope, InvalidOrUnboundedKdopsGiveNothing) {
  EXPECT_TRUE(KdopPolytope(Kdop{}).vertices.empty());

  Kdop inverted = CutCube(2.5);
  inverted.lo[1] = 2.0;  // lo > hi: empty
  EXPECT_TRUE(KdopPolytope(inverted).vertices.empty());

  Kdop nan = CutCube(2.5);
  nan.hi[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(KdopPolytope(nan).vertices.empty());

  Kdop inf = CutCube(2.5);
  inf.lo[0] = -std::numeric_limits<double>::infinity();
  EXPECT_TRUE(KdopPolytope(inf).vertices.empty());

  Kdop default_empty;  // what an empty point set would give: lo = +inf, hi = -inf
  default_empty.normals = UnitNormals(6);
  default_empty.lo.assign(3, std::numeric_limits<double>::infinity());
  default_empty.hi.assign(3, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(KdopPolytope(default_empty).vertices.empty());

  Kdop mismatched = CutCube(2.5);
  mismatched.hi.pop_back();
  EXPECT_TRUE(KdopPolytope(mismatched).vertices.empty());

  Kdop two_directions;  // a slab prism, unbounded
  two_directions.normals = {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  two_directions.lo = {0, 0, 0};
  two_directions.hi = {1, 1, 1};
  EXPECT_TRUE(KdopPolytope(two_directions).vertices.empty());

  Kdop huge = CutCube(2.5);
  for (size_t i = 0; i < huge.lo.size(); ++i) huge.lo[i] = -1e308, huge.hi[i] = 1e308;
  const Polytope h = KdopPolytope(huge);  // must not crash or hang
  (void)h;
}

TEST(KdopPolytope, UnnormalisedNormalsAreScaled) {
  // Slabs of 2x, 3y, z: the box [0, 1]^3 written with lengths 2, 3, 1.
  Kdop kdop;
  kdop.normals = {{2, 0, 0}, {0, 3, 0}, {0, 0, 1}};
  kdop.lo = {0, 0, 0};
  kdop.hi = {2, 3, 1};
  const Polytope poly = KdopPolytope(kdop);
  ASSERT_EQ(poly.vertices.size(), 8u);
  EXPECT_NEAR(Volume(poly), 1.0, 1e-12);
}

TEST(KdopPolytope, RandomCustomNormalSets) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int rep = 0; rep < 20; ++rep) {
    std::vector<Vec3> normals = UnitNormals(6);
    for (int i = 0; i < 10 + rep; ++i) {
      const Vec3 n(gauss(rng), gauss(rng), gauss(rng));
      normals.push_back(n * (1.0 / Length(n)));
    }
    const std::vector<Vec3> points = Cloud(Shape::kGaussian, 500, 1000 + rep);
    const Kdop kdop = KdopOf(points, normals);
    const Polytope poly = KdopPolytope(kdop);
    SCOPED_TRACE(rep);
    ExpectVerticesOnKdop(kdop, poly, 1e-9);
    ExpectPointsInside(points, poly, 1e-7);
    EXPECT_TRUE(IsClosed(poly));
    EXPECT_EQ(EulerCharacteristic(poly), 2);
  }
}

}  // namespace
}  // namespace bvkit
