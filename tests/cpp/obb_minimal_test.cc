// The convex hull behind the minimal box (core/convex_hull.h) on hostile
// input, and the minimal box against the other methods and a rotation grid.
// Exact containment of the minimal box on every set, order invariance and
// identical results on every target are in obb_test.cc (kMethods).
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/bvkit.h"
#include "core/convex_hull.h"
#include "testing/meshes.h"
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

TEST(ConvexHull, BoundCountsVerticesNotInsertions) {
  // golfball: 98,306 points, a hull of about 1,350 vertices, but more than
  // 8,192 quickhull insertions (dimple points inserted, then buried). The
  // bound is on the hull's vertices, so the hull is complete.
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  const std::vector<Vec3> pts = ToVec3(LoadMesh("golfball").xyz64);
  const ConvexHull hull = ComputeConvexHull(pts, 1e-12, 8192);
  EXPECT_FALSE(hull.truncated);
  EXPECT_LT(hull.vertices.size(), 2000u);
  ExpectValidHull(hull, pts, "golfball");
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

/// The rotation of the unit quaternion (w, x, y, z) / |q|, rows.
void QuaternionRows(double w, double x, double y, double z, double r[3][3]) {
  const double l = std::sqrt(w * w + x * x + y * y + z * z);
  w /= l, x /= l, y /= l, z /= l;
  const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
  std::copy(&m[0][0], &m[0][0] + 9, &r[0][0]);
}

/// The volume of the points' box along the rows of r.
double GridVolume(const std::vector<Vec3>& pts, const double r[3][3]) {
  double volume = 1;
  for (int i = 0; i < 3; ++i) {
    double lo = 0, hi = 0;
    for (size_t k = 0; k < pts.size(); ++k) {
      const double t = r[i][0] * pts[k].x + r[i][1] * pts[k].y + r[i][2] * pts[k].z;
      lo = k == 0 ? t : std::min(lo, t), hi = k == 0 ? t : std::max(hi, t);
    }
    volume *= hi - lo;
  }
  return volume;
}

/// The smallest box over a deterministic grid of rotations: quaternions on
/// the four faces (one coordinate 1) of the cube [-1, 1]^4, `m` steps per
/// free coordinate (every rotation within about 2/m of one of them), then
/// around the best few a local grid of 9^3 offsets, shrinking by 4 three times.
double RotationGridBest(const std::vector<Vec3>& pts, int m) {
  struct Q {
    double v;
    double q[4];
  };
  std::vector<Q> best;  // the 8 smallest
  auto consider = [&](const double q[4]) {
    double r[3][3];
    QuaternionRows(q[0], q[1], q[2], q[3], r);
    const Q e{GridVolume(pts, r), {q[0], q[1], q[2], q[3]}};
    if (best.size() < 8 || e.v < best.back().v) {
      best.insert(std::upper_bound(best.begin(), best.end(), e, [](const Q& a, const Q& b) { return a.v < b.v; }), e);
      if (best.size() > 8) best.pop_back();
    }
  };
  for (int face = 0; face < 4; ++face) {
    for (int a = 0; a <= m; ++a) {
      for (int b = 0; b <= m; ++b) {
        for (int c = 0; c <= m; ++c) {
          const double free[3] = {-1 + 2.0 * a / m, -1 + 2.0 * b / m, -1 + 2.0 * c / m};
          double q[4];
          for (int i = 0, j = 0; i < 4; ++i) q[i] = i == face ? 1.0 : free[j++];
          consider(q);
        }
      }
    }
  }
  double h = 2.0 / m;
  for (int round = 0; round < 3; ++round, h *= 0.25) {
    const std::vector<Q> seeds = best;
    for (const Q& s : seeds) {
      for (int a = -4; a <= 4; ++a) {
        for (int b = -4; b <= 4; ++b) {
          for (int c = -4; c <= 4; ++c) {
            const double q[4] = {s.q[0], s.q[1] + a * h / 4, s.q[2] + b * h / 4, s.q[3] + c * h / 4};
            consider(q);
          }
        }
      }
    }
  }
  return best.front().v;
}

TEST(ObbMinimal, NeverLargerThanABruteForceRotationGrid) {
  // Small sets (at most 30 points) and a few shapes whose minimum box has
  // no face flush with the hull (a tetrahedron, an octahedron, cospherical
  // points), rotated: "minimal" must be no larger than the best of about
  // 37,000 grid rotations and the local grids around the best (to rounding).
  std::vector<PointSet> sets = SmallSets();
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 6; ++trial) {
    PointSet s{"random" + std::to_string(4 + 4 * trial), {}};
    for (int k = 0; k < 4 + 4 * trial; ++k)
      s.xyz.insert(s.xyz.end(), {normal(rng), 0.5 * normal(rng), 0.2 * normal(rng)});
    sets.push_back(std::move(s));
  }
  sets.push_back({"octahedron", {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1}});
  sets.push_back({"tetrahedron", {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1}});
  size_t compared = 0;
  for (const PointSet& set : sets) {
    if (set.size() < 4) continue;
    const std::vector<Vec3> pts = ToVec3(set.xyz);
    const double spread = Range(pts);
    const double rounding = 1e-12 * spread * spread * spread;  // flat sets: padding, not volume
    const double grid = RotationGridBest(pts, 16);
    const double minimal = ComputeObb(PackedView(set.xyz), ObbMethod::kMinimal).Volume();
    EXPECT_LE(minimal, grid * (1 + 1e-9) + rounding) << set.name << ": minimal / grid = " << minimal / grid;
    ++compared;
  }
  EXPECT_GT(compared, 20u);
}

TEST(ObbMinimal, NotLargerThanOpen3dsMinimalBoxOnMeshes) {
  // Open3D 0.20's get_minimal_oriented_bounding_box (after Jylanki's exact
  // algorithm) on the stored float64 vertices, 2026-12-24: the points'
  // extents along its rotation's columns over |det| (numpy, double). Its
  // rotation is orthonormal only to ~3e-8 (hand: det - 1 = -7e-8), which
  // its own volume() does not undo. None of these boxes has a face flush
  // with the hull; golfball's lies on a crease that only the descent's
  // crease turns follow (without them: 1.000107x).
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  const std::pair<const char*, double> open3d[] = {
      {"golfball", 0.03587597151066727}, {"frog", 181.2636887511802}, {"hand", 0.0006016603792981114}};
  for (const auto& [name, volume] : open3d) {
    const Mesh& mesh = LoadMesh(name);
    const double minimal = ComputeObb(PackedView(mesh.xyz64), ObbMethod::kMinimal).Volume();
    EXPECT_LE(minimal, volume * (1 + 1e-12)) << name << ": minimal / Open3D = " << minimal / volume;
  }
}

}  // namespace
}  // namespace bvkit::testing
