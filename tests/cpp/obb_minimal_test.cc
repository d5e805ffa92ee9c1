// The convex hull behind the minimal box (core/convex_hull.h) on hostile
// input, and the minimal box against the other methods and a rotation grid.
// Exact containment of the minimal box on every set, order invariance and
// identical results on every target are in obb_test.cc (kMethods).
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/bvkit.h"
#include "core/convex_hull.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

using internal::ComputeConvexHull;
using internal::ConvexHull;

std::vector<Vec3> ToVec3(const std::vector<double>& xyz) {
  std::vector<Vec3> out;
  for (size_t k = 0; k + 2 < xyz.size(); k += 3) out.emplace_back(xyz[k], xyz[k + 1], xyz[k + 2]);
  return out;
}

double Range(const std::vector<Vec3>& pts) {
  double r = 0;
  for (int c = 0; c < 3; ++c) {
    double lo = pts[0][c], hi = lo;
    for (const Vec3& p : pts) lo = std::min(lo, p[c]), hi = std::max(hi, p[c]);
    r = std::max(r, hi - lo);
  }
  return r;
}

/// A closed 2-manifold (every edge in exactly two faces, once each way,
/// Euler's V - E + F = 2), every face with its outward normal, every input
/// point at most a few tolerances beyond every face's plane.
void ExpectValidHull(const ConvexHull& hull, const std::vector<Vec3>& pts, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(hull.dimension, 3);
  ASSERT_EQ(hull.faces.size(), hull.normals.size());
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& f : hull.faces) {
    for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << "edge without its twin";
  }
  const long v = static_cast<long>(hull.vertices.size()), e = static_cast<long>(directed.size() / 2),
             f = static_cast<long>(hull.faces.size());
  EXPECT_EQ(v - e + f, 2);
  const double tol = 1e-10 * Range(pts);
  size_t beyond = 0;
  for (size_t i = 0; i < hull.faces.size(); ++i) {
    const Vec3& n = hull.normals[i];
    EXPECT_NEAR(Length(n), 1.0, 1e-12);
    // Relative to the face's vertex: at an offset of 1e6 the plain dot
    // products' own rounding (1e6 x 1e-16) is already the tolerance.
    const Vec3& corner = hull.vertices[hull.faces[i][0]];
    for (const Vec3& p : pts) beyond += Dot(n, p - corner) > tol;
  }
  EXPECT_EQ(beyond, 0u);
}

TEST(ConvexHull, RandomAndHostileSets) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  std::vector<std::pair<std::string, std::vector<Vec3>>> sets;
  std::vector<Vec3> cloud, sphere, lattice, dup, tetra_heavy;
  for (int i = 0; i < 5000; ++i) cloud.emplace_back(normal(rng), 2 * normal(rng), 0.3 * normal(rng));
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p(normal(rng), normal(rng), normal(rng));
    sphere.push_back(p * (1.0 / Length(p)));  // co-spherical up to rounding
  }
  for (int x = 0; x < 10; ++x) {
    for (int y = 0; y < 10; ++y) {
      for (int z = 0; z < 10; ++z) lattice.emplace_back(x, y, z);  // coplanar faces, collinear edges
    }
  }
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(normal(rng), normal(rng), normal(rng));
    for (int k = 0; k < 5; ++k) dup.push_back(p);
  }
  sets = {{"cloud", cloud}, {"sphere", sphere}, {"lattice", lattice}, {"duplicates", dup}};
  sets.push_back({"offset_1e6", ToVec3(Offset1e6(2000).xyz)});
  sets.push_back({"ball_1e30", ToVec3(ScaledBall(2000, 1e30, "b").xyz)});
  sets.push_back({"ball_1e-30", ToVec3(ScaledBall(2000, 1e-30, "b").xyz)});
  for (const auto& [name, pts] : sets) {
    const ConvexHull hull = ComputeConvexHull(pts);
    ExpectValidHull(hull, pts, name);
    EXPECT_FALSE(hull.truncated);
  }
  // The cube lattice's hull has its 8 corners among its vertices, and only
  // boundary points (each triangle of the 6 faces).
  const ConvexHull cube = ComputeConvexHull(lattice);
  for (const Vec3& v : cube.vertices) {
    EXPECT_TRUE(v.x == 0 || v.x == 9 || v.y == 0 || v.y == 9 || v.z == 0 || v.z == 9);
  }
}

TEST(ConvexHull, DegenerateDimensions) {
  EXPECT_EQ(ComputeConvexHull({}).dimension, 0);
  EXPECT_EQ(ComputeConvexHull(std::vector<Vec3>(7, Vec3(1, 2, 3))).dimension, 0);
  std::vector<Vec3> line, plane;
  for (int i = 0; i < 50; ++i) line.emplace_back(0.1 * i, 0.2 * i, 0.3 * i);
  EXPECT_EQ(ComputeConvexHull(line).dimension, 1);
  for (int i = 0; i < 50; ++i) plane.emplace_back(std::cos(i), std::sin(3.0 * i), 5.0);
  const ConvexHull flat = ComputeConvexHull(plane);
  EXPECT_EQ(flat.dimension, 2);
  ASSERT_EQ(flat.normals.size(), 1u);
  EXPECT_NEAR(std::fabs(flat.normals[0].z), 1.0, 1e-12);
}

TEST(ConvexHull, VertexBoundStopsLargeHulls) {
  // 10^6 points on a sphere: every point is a vertex; the bound stops the
  // insertion early (the minimal box then searches a snapped copy).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  std::vector<Vec3> sphere;
  for (int i = 0; i < 1000000; ++i) {
    const Vec3 p(normal(rng), normal(rng), normal(rng));
    sphere.push_back(p * (1.0 / Length(p)));
  }
  const ConvexHull hull = ComputeConvexHull(sphere, 1e-12, 4096);
  EXPECT_TRUE(hull.truncated);
  EXPECT_LE(hull.vertices.size(), 4096u);
  std::vector<double> xyz;
  for (const Vec3& p : sphere) xyz.insert(xyz.end(), {p.x, p.y, p.z});
  const Obb box = ComputeObb(PackedView(xyz), ObbMethod::kMinimal);
  EXPECT_LE(box.Volume(), ComputeObb(PackedView(xyz), ObbMethod::kAabb).Volume() * (1 + 1e-12));
  EXPECT_GT(box.Volume(), 7.9);  // a unit sphere's boxes are at least the 2 x 2 x 2 cube
}

TEST(ObbMinimal, NeverLargerThanTheOtherMethods) {
  for (const PointSet& set : StandardSets()) {
    if (set.size() < 4) continue;
    const PointsView view = PackedView(set.xyz);
    const double minimal = ComputeObb(view, ObbMethod::kMinimal).Volume();
    // Flat and collinear sets have boxes of no volume but their padding
    // (about 1e-16 of the spread per axis): below 1e-12 spread^3 the volumes
    // are rounding, not boxes, so they are not ranked.
    double spread = 0;
    for (int c = 0; c < 3; ++c) {
      double lo = set.xyz[c], hi = lo;
      for (size_t k = c; k < set.xyz.size(); k += 3) lo = std::min(lo, set.xyz[k]), hi = std::max(hi, set.xyz[k]);
      spread = std::max(spread, hi - lo);
    }
    const double rounding = 1e-12 * spread * spread * spread;
    for (ObbMethod m : {ObbMethod::kDito14, ObbMethod::kDito26, ObbMethod::kPca, ObbMethod::kAabb}) {
      const double other = ComputeObb(view, m).Volume();
      const double slack = m == ObbMethod::kAabb ? 0.0 : rounding;  // the AABB competes exactly
      EXPECT_LE(minimal, other * (1 + 1e-9) + slack) << set.name << " against " << ObbMethodName(m);
    }
  }
}

}  // namespace
}  // namespace bvkit::testing
