// ComputeAabb against a brute-force min/max, and the Aabb value type.
//
// An AABB needs no arithmetic, so the expected result is exact: the box of
// the values the view holds, whatever the layout, target or thread count.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/aabb.h"
#include "bvkit/compute.h"
#include "bvkit/targets.h"
#include "testing/exact.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit {
namespace {

using testing::AllExactlyInside;
using testing::LaidOut;
using testing::Layout;
using testing::PointSet;

Aabb BruteAabb(const std::vector<double>& xyz) {
  Aabb box;
  for (size_t i = 0; 3 * i < xyz.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      box.lo[c] = std::min(box.lo[c], xyz[3 * i + c]);
      box.hi[c] = std::max(box.hi[c], xyz[3 * i + c]);
    }
  }
  return box;
}

std::string Describe(const Aabb& b) {
  return "lo " + testing::FormatPoint(b.lo.x, b.lo.y, b.lo.z) + " hi " + testing::FormatPoint(b.hi.x, b.hi.y, b.hi.z);
}

/// Every target and a few thread counts agree with the brute force exactly.
void CheckAllTargets(const LaidOut& pts) {
  const Aabb want = BruteAabb(pts.seen());
  for (const std::string& target : AvailableTargets()) {
    for (int threads : {0, 1, 2}) {
      Options options;
      options.target = target;
      options.threads = threads;
      const Aabb got = ComputeAabb(pts.view(), options);
      EXPECT_EQ(got, want) << pts.name() << " target " << target << " threads " << threads << ": got " << Describe(got)
                           << ", want " << Describe(want);
      EXPECT_TRUE(AllExactlyInside(got, pts.seen())) << pts.name() << " target " << target;
    }
  }
}

TEST(ComputeAabb, EqualsBruteForceOnEverySetAndLayout) {
  for (const PointSet& set : testing::StandardSets()) {
    for (Layout layout : testing::AllLayouts()) CheckAllTargets(testing::LayOut(set, layout));
  }
}

TEST(ComputeAabb, EqualsBruteForceOnMeshes) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : testing::MeshNames()) {
    const testing::Mesh& mesh = testing::LoadMesh(name);
    ASSERT_GT(mesh.size(), 0u) << name;
    for (Layout layout : testing::AllLayouts()) CheckAllTargets(testing::LayOut(mesh.xyz64, name, layout));
  }
}

// The reader and the box together against the counts and boxes that
// PROVENANCE.md lists for each file (printed there to 6 significant digits).
TEST(ComputeAabb, MeshBoxesMatchProvenance) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  struct Row {
    const char* name;
    size_t count;
    bool float32;
    Vec3 lo, hi;
  };
  const Row rows[] = {
      {"frog", 3560, true, {-1.87962, -1.37873, -4.23433}, {1.8805, 3.9602, 4.97904}},
      {"chair", 5966, false, {-20.75, -23.6008, -7.61796}, {22.9977, 22.9809, 13.1179}},
      {"tiger", 29665, true, {-2.3089, -5.2341, -8.71013}, {2.30746, 16.7608, 2.75222}},
      {"bunny", 35947, true, {-0.0946899, 0.0329874, -0.0618736}, {0.0610091, 0.187321, 0.0587997}},
      {"horse", 48485, true, {-0.042003, -0.0916705, -0.076418}, {0.042003, 0.0916705, 0.076418}},
      {"golfball", 98306, true, {-0.25613, -0.15618, -0.11931}, {0.30582, 0.149166, 0.124088}},
      {"hand", 134345, true, {-0.034556, -0.049669, -0.049538}, {0.034556, 0.049669, 0.049538}},
  };
  for (const Row& row : rows) {
    const testing::Mesh& mesh = testing::LoadMesh(row.name);
    EXPECT_EQ(mesh.size(), row.count) << row.name;
    EXPECT_EQ(mesh.stored_float32, row.float32) << row.name;
    const Aabb box = ComputeAabb(testing::PackedView(mesh.xyz64));
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(box.lo[c], row.lo[c], 6e-6 * std::fabs(row.lo[c])) << row.name << " axis " << c;
      EXPECT_NEAR(box.hi[c], row.hi[c], 6e-6 * std::fabs(row.hi[c])) << row.name << " axis " << c;
    }
  }
}

// Sizes around every plausible lane count and block size, where remainder
// handling goes wrong: the extreme point is put last, where a tail loop must see it.
TEST(ComputeAabb, ExtremeInTheTail) {
  for (size_t n = 1; n <= 70; ++n) {
    PointSet set = testing::UniformCube(n, 500 + n);
    set.xyz[3 * (n - 1) + 0] = -5.0;
    set.xyz[3 * (n - 1) + 1] = 7.0;
    set.xyz[3 * (n - 1) + 2] = -9.0;
    set.name = "tail" + std::to_string(n);
    for (Layout layout :
         {Layout::kPacked32, Layout::kPacked64, Layout::kStride16F32, Layout::kSoa32, Layout::kIndexU32F64}) {
      CheckAllTargets(testing::LayOut(set, layout));
    }
  }
}

TEST(AabbValue, EmptyBox) {
  const Aabb empty;
  EXPECT_TRUE(empty.Empty());
  EXPECT_FALSE(empty.Contains(Vec3(0, 0, 0)));
  EXPECT_FALSE(empty.Contains(Vec3(1e300, -1e300, 0)));
  Aabb merged = empty;
  merged.Merge(Aabb());
  EXPECT_TRUE(merged.Empty());
}

TEST(AabbValue, ExpandByOnePoint) {
  Aabb box;
  const Vec3 p(0.1, -0.2, 0.3);
  box.ExpandBy(p);
  EXPECT_FALSE(box.Empty());
  EXPECT_EQ(box.lo, p);
  EXPECT_EQ(box.hi, p);
  EXPECT_TRUE(box.Contains(p));
  EXPECT_EQ(box.Extent(), Vec3(0, 0, 0));
  EXPECT_EQ(box.Center(), p);
  EXPECT_FALSE(box.Contains(Vec3(std::nextafter(p.x, 1.0), p.y, p.z)));
}

TEST(AabbValue, ExpandByEqualsBruteForce) {
  for (const PointSet& set : testing::StandardSets()) {
    Aabb box;
    for (size_t i = 0; i < set.size(); ++i) {
      box.ExpandBy(Vec3(set.xyz[3 * i], set.xyz[3 * i + 1], set.xyz[3 * i + 2]));
    }
    EXPECT_EQ(box, BruteAabb(set.xyz)) << set.name;
    EXPECT_TRUE(AllExactlyInside(box, set.xyz)) << set.name;
  }
}

TEST(AabbValue, MergeOfPartsEqualsWhole) {
  for (const PointSet& set : testing::StandardSets()) {
    const size_t n = set.size();
    if (n < 2) continue;
    const size_t half = n / 2;
    const std::vector<double> a(set.xyz.begin(), set.xyz.begin() + 3 * half);
    const std::vector<double> b(set.xyz.begin() + 3 * half, set.xyz.end());
    const Aabb whole = ComputeAabb(testing::PackedView(set.xyz));
    const Aabb box_a = ComputeAabb(testing::PackedView(a));
    const Aabb box_b = ComputeAabb(testing::PackedView(b));
    EXPECT_EQ(box_a.Merged(box_b), whole) << set.name;
    EXPECT_EQ(box_b.Merged(box_a), whole) << set.name << " (commuted)";
    EXPECT_EQ(whole.Merged(whole), whole) << set.name << " (idempotent)";
    EXPECT_EQ(whole.Merged(Aabb()), whole) << set.name << " (empty is the identity)";
    EXPECT_EQ(Aabb().Merged(whole), whole) << set.name << " (empty is the identity)";
  }
}

TEST(AabbValue, ContainsIsClosedAndExact) {
  Aabb box;
  box.ExpandBy(Vec3(-1, -2, -3));
  box.ExpandBy(Vec3(1, 2, 3));
  EXPECT_EQ(box.Extent(), Vec3(2, 4, 6));
  EXPECT_EQ(box.Center(), Vec3(0, 0, 0));
  // Every corner is inside (closed box); one ulp past any face is not.
  for (int mask = 0; mask < 8; ++mask) {
    const Vec3 corner((mask & 1) ? box.hi.x : box.lo.x, (mask & 2) ? box.hi.y : box.lo.y,
                      (mask & 4) ? box.hi.z : box.lo.z);
    EXPECT_TRUE(box.Contains(corner)) << mask;
    for (int c = 0; c < 3; ++c) {
      Vec3 out = corner;
      out[c] = std::nextafter(out[c], out[c] > 0 ? 1e300 : -1e300);
      EXPECT_FALSE(box.Contains(out)) << mask << " axis " << c;
      EXPECT_FALSE(testing::ExactlyInAabb(box, out.x, out.y, out.z));
    }
  }
  // Contains agrees with the exact predicate on random points near the box.
  testing::Rng rng(77);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(rng.Uniform(-1.5, 1.5), rng.Uniform(-2.5, 2.5), rng.Uniform(-3.5, 3.5));
    EXPECT_EQ(box.Contains(p), testing::ExactlyInAabb(box, p.x, p.y, p.z));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(box.Contains(Vec3(nan, 0, 0)));
}

}  // namespace
}  // namespace bvkit
