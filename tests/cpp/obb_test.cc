// Oriented boxes (bvkit/obb.h): exact containment in both forms, the axis
// rule, order invariance, identical results on every target, thread count and
// layout, the batch, and bad input.
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/bvkit.h"
#include "testing/exact.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

const ObbMethod kMethods[] = {ObbMethod::kDito14, ObbMethod::kDito26, ObbMethod::kPca, ObbMethod::kAabb};

std::string Name(ObbMethod m) { return ObbMethodName(m); }

/// The frame form, exactly: t solves G t = A (p - c) (Cramer's rule in
/// rationals, G = A A^T from the stored axes) and |t_i| <= h_i.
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
        return ::testing::AssertionFailure() << "point " << k << " " << FormatPoint(p[0], p[1], p[2])
                                             << " outside the frame along axis " << i;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

Kdop SlabsOf(const Obb& obb) {
  Kdop k;
  k.normals.assign(obb.axes.begin(), obb.axes.end());
  k.lo.assign(obb.lo.begin(), obb.lo.end());
  k.hi.assign(obb.hi.begin(), obb.hi.end());
  return k;
}

void ExpectValidObb(const Obb& obb, const std::vector<double>& seen, const std::string& what) {
  SCOPED_TRACE(what);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(Dot(obb.axes[i], obb.axes[j]), i == j ? 1.0 : 0.0, 1e-14) << i << j;
    }
    EXPECT_GE(obb.half_extents[i], 0.0);
  }
  EXPECT_GT(Dot(Cross(obb.axes[0], obb.axes[1]), obb.axes[2]), 0.5);  // right-handed
  // The axis rule: decreasing extent, first two signed by their largest component.
  EXPECT_GE(obb.hi[0] - obb.lo[0], obb.hi[1] - obb.lo[1]);
  EXPECT_GE(obb.hi[1] - obb.lo[1], obb.hi[2] - obb.lo[2]);
  for (int i = 0; i < 2; ++i) {
    int c = 0;
    for (int j = 1; j < 3; ++j) {
      if (std::fabs(obb.axes[i][j]) > std::fabs(obb.axes[i][c])) c = j;
    }
    EXPECT_GT(obb.axes[i][c], 0.0) << "axis " << i;
  }
  EXPECT_TRUE(AllExactlyInside(SlabsOf(obb), seen));
  EXPECT_TRUE(FrameContainsExactly(obb, seen));
}

TEST(Obb, ParsesMethodNames) {
  for (ObbMethod m : kMethods) EXPECT_EQ(ParseObbMethod(ObbMethodName(m)), m);
  EXPECT_THROW(ParseObbMethod("dito98"), InputError);
}

TEST(Obb, ContainsEveryPointExactlyOnEverySet) {
  for (const PointSet& set : StandardSets()) {
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kIndexI64F32}) {
      const LaidOut laid = LayOut(set, layout);
      for (ObbMethod m : kMethods) {
        ExpectValidObb(ComputeObb(laid.view(), m), laid.seen(), laid.name() + "/" + Name(m));
      }
    }
  }
}

TEST(Obb, FarFromTheOriginAndHugeOrTinyCoordinates) {
  std::vector<PointSet> sets = {Offset1e6(500), ScaledBall(300, 1e30, "ball1e30"), ScaledBall(300, 1e-30, "ball1e-30")};
  PointSet huge{"near_double_max", {}};
  Rng rng(7);
  for (int i = 0; i < 100; ++i) {
    for (int c = 0; c < 3; ++c) huge.xyz.push_back(rng.Uniform(-1.0, 1.0) * 1.5e308);
  }
  sets.push_back(huge);
  for (const PointSet& set : sets) {
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64}) {
      if (layout == Layout::kPacked32 && set.name == "near_double_max") continue;  // not a float
      const LaidOut laid = LayOut(set, layout);
      for (ObbMethod m : kMethods) {
        const Obb obb = ComputeObb(laid.view(), m);
        SCOPED_TRACE(laid.name() + "/" + Name(m));
        EXPECT_TRUE(AllExactlyInside(SlabsOf(obb), laid.seen()));
        if (std::isfinite(obb.half_extents.x)) EXPECT_TRUE(FrameContainsExactly(obb, laid.seen()));
      }
    }
  }
}

TEST(Obb, DegenerateSetsGiveZeroExtentWhereThereIsNone) {
  const Obb one = ComputeObb(PackedView(SinglePoint().xyz), ObbMethod::kDito26);
  const Obb equal = ComputeObb(PackedView(AllEqual(50).xyz), ObbMethod::kDito26);
  for (const Obb& o : {one, equal}) {
    for (int i = 0; i < 3; ++i) EXPECT_LE(o.half_extents[i], 1e-300 + 1e-15 * std::fabs(o.center[i]) + 1e-12);
  }
  // Collinear along (1, 2, 3): the first axis follows the line.
  std::vector<double> line;
  for (int i = 0; i < 40; ++i) line.insert(line.end(), {1.0 * i, 2.0 * i, 3.0 * i});
  const Obb l = ComputeObb(PackedView(line), ObbMethod::kDito26);
  EXPECT_NEAR(std::fabs(Dot(l.axes[0], Vec3(1, 2, 3))) / std::sqrt(14.0), 1.0, 1e-12);
  EXPECT_LT(l.half_extents[1], 1e-12);
  EXPECT_LT(l.half_extents[2], 1e-12);
}

TEST(Obb, RotatedBoxIsFoundTightly) {
  // The corners and a lattice of a rotated box: DiTO recovers the box.
  const double c = std::cos(0.3), s = std::sin(0.3);
  std::vector<double> xyz;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      for (int k = 0; k <= 4; ++k) {
        const double x = 4.0 * i, y = 2.0 * j, z = 1.0 * k;
        xyz.insert(xyz.end(), {c * x - s * y, s * x + c * y, z});
      }
    }
  }
  for (ObbMethod m : {ObbMethod::kDito14, ObbMethod::kDito26}) {
    const Obb obb = ComputeObb(PackedView(xyz), m);
    EXPECT_NEAR(obb.Volume(), 16.0 * 8.0 * 4.0, 1e-9) << Name(m);
  }
  EXPECT_GT(ComputeObb(PackedView(xyz), ObbMethod::kAabb).Volume(), 16.0 * 8.0 * 4.0 * 1.1);
}

TEST(Obb, SameBoxForAnyOrderOfThePoints) {
  std::vector<PointSet> sets = StandardSets();
  sets.push_back(Lattice(6));
  for (const PointSet& set : sets) {
    const size_t n = set.size();
    for (uint64_t seed : {1u, 2u}) {
      const std::vector<int64_t> perm = ShuffledSubsetI64(n, n, seed);
      std::vector<double> shuffled;
      for (int64_t k : perm) shuffled.insert(shuffled.end(), &set.xyz[3 * k], &set.xyz[3 * k + 3]);
      std::vector<double> reversed;
      for (size_t k = n; k-- > 0;) reversed.insert(reversed.end(), &set.xyz[3 * k], &set.xyz[3 * k + 3]);
      for (ObbMethod m : {ObbMethod::kDito14, ObbMethod::kDito26, ObbMethod::kAabb}) {
        const Obb base = ComputeObb(PackedView(set.xyz), m);
        EXPECT_EQ(ComputeObb(PackedView(shuffled), m), base) << set.name << "/" << Name(m) << " seed " << seed;
        EXPECT_EQ(ComputeObb(PackedView(reversed), m), base) << set.name << "/" << Name(m);
        const std::vector<float> f32 = ToFloat32(set.xyz), s32 = ToFloat32(shuffled);
        EXPECT_EQ(ComputeObb(PackedView(s32), m), ComputeObb(PackedView(f32), m)) << set.name << "/f32";
      }
    }
  }
}

TEST(Obb, IdenticalOnEveryTargetThreadCountAndLayout) {
  std::vector<PointSet> sets = AdversarialSets(200);
  sets.push_back(UniformBall(200000, 5));  // large enough to be split across threads
  for (const PointSet& set : sets) {
    for (ObbMethod m : kMethods) {
      for (bool f32 : {true, false}) {
        const LaidOut ref = LayOut(set, f32 ? Layout::kPacked32 : Layout::kPacked64);
        const Obb want = ComputeObb(ref.view(), m, {"scalar", 1});
        for (const std::string& target : AvailableTargets()) {
          for (int threads : {1, 2, 3, 0}) {
            EXPECT_EQ(ComputeObb(ref.view(), m, {target, threads}), want)
                << set.name << "/" << Name(m) << "/" << target << "/" << threads;
          }
        }
        for (Layout layout : AllLayouts()) {
          const LaidOut laid = LayOut(set, layout);
          if (laid.float32() != f32) continue;
          // Index layouts list the points in a shuffled order, and PCA's sums depend on the order.
          if (m == ObbMethod::kPca && laid.view().indexed()) continue;
          EXPECT_EQ(ComputeObb(laid.view(), m), want) << laid.name() << "/" << Name(m);
        }
      }
    }
  }
}

TEST(Obb, BatchEqualsSingleCalls) {
  const PointSet set = UniformCube(3000, 9);
  const std::vector<int64_t> offsets = {0, 1, 1, 40, 1000, 3000};
  const PointsView view = PackedView(set.xyz);
  for (ObbMethod m : kMethods) {
    const size_t objects = offsets.size() - 1;
    std::vector<double> centers(3 * objects), axes(9 * objects), half(3 * objects);
    ComputeObbBatch(view, offsets.data(), objects, m, centers.data(), axes.data(), half.data(), {"", 2});
    for (size_t i = 0; i < objects; ++i) {
      const std::vector<double> part(set.xyz.begin() + 3 * offsets[i], set.xyz.begin() + 3 * offsets[i + 1]);
      if (part.empty()) {
        EXPECT_EQ(half[3 * i], -1.0);
        continue;
      }
      const Obb one = ComputeObb(PackedView(part), m);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(centers[3 * i + c], one.center[c]) << Name(m) << " object " << i;
        EXPECT_EQ(half[3 * i + c], one.half_extents[c]) << Name(m) << " object " << i;
        for (int r = 0; r < 3; ++r) EXPECT_EQ(axes[9 * i + 3 * r + c], one.axes[r][c]);
      }
    }
  }
  std::vector<double> c(3), a(9), h(3);
  const int64_t bad[] = {0, 5};
  EXPECT_THROW(ComputeObbBatch(view, bad, 1, ObbMethod::kDito26, c.data(), a.data(), h.data()), InputError);
}

TEST(Obb, BadInputThrows) {
  std::vector<double> empty;
  EXPECT_THROW(ComputeObb(PackedView(empty)), InputError);
  std::vector<double> nan = {0, 0, 0, 1, std::nan(""), 2};
  for (ObbMethod m : kMethods) {
    for (const std::string& target : AvailableTargets()) {
      EXPECT_THROW(ComputeObb(PackedView(nan), m, {target, 1}), InputError) << Name(m) << target;
    }
  }
  std::vector<double> one = {1, 2, 3};
  EXPECT_THROW(ComputeObb(PackedView(one), ObbMethod::kDito26, {"nosuchtarget", 0}), InputError);
  EXPECT_THROW(ComputeObb(PackedView(one), ObbMethod::kDito26, {"", -1}), InputError);
}

TEST(Obb, MeshesContainedExactlyAndOrderFree) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : MeshNames()) {
    const Mesh& mesh = LoadMesh(name);
    const size_t n = mesh.size();
    const std::vector<int64_t> perm = ShuffledSubsetI64(n, n, 3);
    for (ObbMethod m : kMethods) {
      const Obb obb32 = ComputeObb(PackedView(mesh.xyz32), m);
      std::vector<double> seen32(mesh.xyz32.begin(), mesh.xyz32.end());
      ExpectValidObb(obb32, seen32, name + "/f32/" + Name(m));
      const Obb obb64 = ComputeObb(PackedView(mesh.xyz64), m);
      ExpectValidObb(obb64, mesh.xyz64, name + "/f64/" + Name(m));
      if (m != ObbMethod::kPca) {
        const PointsView shuffled = PackedView(mesh.xyz32).WithIndices(perm.data(), n);
        EXPECT_EQ(ComputeObb(shuffled, m), obb32) << name << "/" << Name(m);
      }
    }
  }
}

}  // namespace
}  // namespace bvkit::testing
