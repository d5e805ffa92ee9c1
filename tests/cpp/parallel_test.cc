// Thread counts never change a result (issue: all cores and many objects):
// threads = 1, 2, 4, 8 and automatic give bit-identical volumes on every
// target, and concurrent calls from many user threads are safe.
#include <gtest/gtest.h>

#include <thread>

#include "base/sphere_growth.h"
#include "bvkit/bvkit.h"
#include "testing/all_volumes.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

void ExpectThreadsAgree(const PointsView& view, const std::string& what) {
  for (const std::string& target : AvailableTargets()) {
    Options one;
    one.target = target;
    one.threads = 1;
    const AllVolumes expected = ComputeAll(view, one);
    for (int threads : {2, 4, 8, 0}) {
      Options o = one;
      o.threads = threads;
      const std::string diff = Difference(expected, ComputeAll(view, o));
      EXPECT_TRUE(diff.empty()) << what << " on " << target << " with threads=" << threads << ": " << diff;
    }
  }
}

TEST(Parallel, AdversarialAndRandomSets) {
  // 3000 points: explicit thread counts split any view of 512 points or more.
  std::vector<PointSet> sets = AdversarialSets(3000);
  for (PointSet& s : RandomSets(3000)) sets.push_back(std::move(s));
  for (const PointSet& set : sets) {
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kIndexI64F32}) {
      const LaidOut laid = LayOut(set, layout);
      ExpectThreadsAgree(laid.view(), laid.name());
    }
  }
}

TEST(Parallel, SharedMeshes) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : MeshNames()) ExpectThreadsAgree(PackedView(LoadMesh(name).xyz32), name);
}

TEST(Parallel, GrowthFromCollectedOutsidePointsEqualsTheSequentialPass) {
  // The claim behind parallel EPOS, checked directly: a growth pass over only
  // the points outside the initial sphere (by the 2^-40 margin), in order,
  // ends in exactly the sphere of the full sequential pass. Adversarial
  // starts: tiny initial spheres (large growth) and tangent clusters.
  for (const PointSet& set : AdversarialSets(2000)) {
    const PointsView view = PackedView(set.xyz);
    for (double shrink : {1.0, 0.5, 0.2}) {
      const Sphere seed = ComputeSphere(view, SphereMethod::kEpos6, {"scalar", 1});
      Vec3 c_full = seed.center, c_split = seed.center;
      double r_full = seed.radius * shrink, r_split = r_full;
      internal::GrowthPass(view, c_full, r_full);
      const double inside2 = internal::CertainlyInsideSquared(r_split);
      const double threshold2 = inside2 < 0 ? -1.0 : inside2 * (1.0 - 0x1p-40);
      double now2 = inside2;
      for (size_t k = 0; k < set.size(); ++k) {
        const Vec3 p = internal::PointAt(view, k);
        Vec3 d = p - seed.center;
        if (d.x * d.x + d.y * d.y + d.z * d.z <= threshold2) continue;  // not collected
        d = p - c_split;
        if (d.x * d.x + d.y * d.y + d.z * d.z <= now2) continue;
        if (internal::GrowToContain(c_split, r_split, p)) now2 = internal::CertainlyInsideSquared(r_split);
      }
      EXPECT_EQ(c_full, c_split) << set.name << " shrink " << shrink;
      EXPECT_EQ(r_full, r_split) << set.name << " shrink " << shrink;
    }
  }
}

TEST(Parallel, EightUserThreadsAtOnce) {
  const PointSet set = Gaussian(200000, 5);
  const std::vector<float> xyz = ToFloat32(set.xyz);
  const PointsView view = PackedView(xyz);
  const AllVolumes expected = ComputeAll(view, {"", 1});
  std::vector<std::string> diffs(8);
  std::vector<std::thread> pool;
  for (int t = 0; t < 8; ++t) {
    pool.emplace_back([&, t] {
      for (int rep = 0; rep < 3; ++rep) {
        Options o;
        o.threads = (t % 4 == 0) ? 0 : t % 4;  // mixes automatic, 1, 2, 3 threads
        o.target = AvailableTargets()[t % AvailableTargets().size()];
        const std::string d = Difference(expected, ComputeAll(view, o));
        if (!d.empty()) diffs[t] = d;
      }
    });
  }
  for (auto& th : pool) th.join();
  for (int t = 0; t < 8; ++t) EXPECT_TRUE(diffs[t].empty()) << "user thread " << t << ": " << diffs[t];
}

}  // namespace
}  // namespace bvkit::testing
