// Every SIMD target against the scalar reference, bit for bit: volumes,
// extremal indices, and therefore EPOS and Ritter spheres (issue: SIMD
// kernels). Sizes straddle every multiple of the vector widths; layouts cover
// strides, SoA, unaligned and reversed buffers, index lists, float64.
#include <gtest/gtest.h>

#include "bvkit/bvkit.h"
#include "testing/all_volumes.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

std::vector<std::string> SimdTargets() {
  std::vector<std::string> t = AvailableTargets();
  t.erase(t.begin());  // "scalar"
  return t;
}

void ExpectTargetsAgree(const PointsView& view, const std::string& what) {
  Options scalar;
  scalar.target = "scalar";
  scalar.threads = 1;
  const AllVolumes expected = ComputeAll(view, scalar);
  for (const std::string& target : SimdTargets()) {
    Options o;
    o.target = target;
    o.threads = 1;
    const std::string diff = Difference(expected, ComputeAll(view, o));
    EXPECT_TRUE(diff.empty()) << what << " on " << target << ": " << diff;
  }
}

TEST(Targets, ListsScalarAndTheSimdTargetsOfThisCpu) {
  const std::vector<std::string> t = AvailableTargets();
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t.front(), "scalar");
  EXPECT_EQ(BestTarget(), t.back());
#if defined(__x86_64__)
  // This project's machines have AVX-512; every x86-64 CPU has SSE4 here.
  EXPECT_NE(std::find(t.begin(), t.end(), "sse4"), t.end());
#endif
}

TEST(Targets, EverySizeAroundEveryVectorWidth) {
  // n from 1 to 70 covers the tails of 4-, 8- and 16-lane vectors and of the
  // 8-vector blocks the extremes tracking uses at small widths.
  const PointSet pool = Gaussian(400, 11);
  for (size_t n = 1; n <= 70; ++n) {
    std::vector<double> xyz(pool.xyz.begin(), pool.xyz.begin() + 3 * n);
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kSoa32, Layout::kStride32F32}) {
      const LaidOut laid = LayOut(xyz, "gauss" + std::to_string(n), layout);
      ExpectTargetsAgree(laid.view(), laid.name());
    }
  }
  // Around the block of 8 vectors x 16 lanes and its multiples.
  for (size_t n : {127, 128, 129, 255, 256, 257, 383, 384, 385}) {
    const PointSet set = UniformCube(n, n);
    const LaidOut laid = LayOut(set, Layout::kPacked32);
    ExpectTargetsAgree(laid.view(), laid.name());
  }
}

TEST(Targets, AdversarialSetsInEveryLayout) {
  for (const PointSet& set : AdversarialSets(300)) {
    for (Layout layout : AllLayouts()) {
      const LaidOut laid = LayOut(set, layout);
      ExpectTargetsAgree(laid.view(), laid.name());
    }
  }
}

TEST(Targets, TiesResolveToTheEarliestPointOnEveryTarget) {
  // A lattice has many points on every extreme plane: the earliest must win.
  const PointSet lattice = Lattice(9);
  for (Layout layout : {Layout::kPacked32, Layout::kIndexU32F32, Layout::kReversed64}) {
    const LaidOut laid = LayOut(lattice, layout);
    ExpectTargetsAgree(laid.view(), laid.name());
  }
}

TEST(Targets, SharedMeshes) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : MeshNames()) {
    const Mesh& mesh = LoadMesh(name);
    ExpectTargetsAgree(PackedView(mesh.xyz32), name + "/packed32");
    ExpectTargetsAgree(PackedView(mesh.xyz64), name + "/packed64");
  }
}

}  // namespace
}  // namespace bvkit::testing
