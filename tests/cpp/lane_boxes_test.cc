// Lane boxes (KdopRaw::lane_boxes): the growth, collect and far-point passes
// that skip the box blocks their filter clears must return exactly what the
// same passes return reading every point, on every SIMD target and layout,
// for spheres that clear nothing, everything and the blocks in between, and
// for spheres that grow during the pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <numeric>

#include "base/sphere_growth.h"
#include "bvkit/bvkit.h"
#include "kernels/kdop_kernels.h"
#include "kernels/sphere_kernels.h"
#include "reference/reference.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

/// The points sorted along x: spatially coherent blocks, as in a mesh whose
/// vertex order follows its surface (most blocks lie well inside).
PointSet SortedAlongX(PointSet set) {
  const size_t n = set.xyz.size() / 3;
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return set.xyz[3 * a] < set.xyz[3 * b]; });
  std::vector<double> xyz(set.xyz.size());
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) xyz[3 * i + c] = set.xyz[3 * order[i] + c];
  }
  set.xyz = std::move(xyz);
  set.name += "_sorted";
  return set;
}

/// Spheres about the box centre whose radii clear nothing, everything and
/// the blocks in between (fractions of the half diagonal), and the EPOS-26
/// initial sphere, which the growth pass starts from.
std::vector<Sphere> TrialSpheres(const PointsView& view, const internal::KdopRaw& raw) {
  const Aabb& box = raw.box;
  const Vec3 c = (box.lo + box.hi) * 0.5;
  const double half = Length(box.hi - box.lo) * 0.5;
  std::vector<Sphere> out;
  for (double f : {0.0, 0.3, 0.6, 0.8, 0.9, 0.95, 1.0, 1.5}) {
    Sphere s;
    s.center = c, s.radius = f * half;
    out.push_back(s);
  }
  out.push_back(internal::EposInitialSphere(view, raw));
  return out;
}

/// The three filtered passes with and without the boxes, bit for bit.
void ExpectSkippingChangesNothing(const PointsView& view, int64_t target, const std::string& what) {
  bool bad = false;
  const Vec3 origin = view.size() > 0 ? internal::PointAt(view, 0) : Vec3();
  const internal::KdopRaw raw = kernels::ComputeKdopRaw(view, NormalSet::Fixed(26), true, target, origin, &bad);
  ASSERT_EQ(raw.lane_boxes.size(), 1u) << what;
  const internal::LaneBoxes* boxes = &raw.lane_boxes[0];
  for (const Sphere& s : TrialSpheres(view, raw)) {
    const std::string where = what + " r=" + std::to_string(s.radius);
    Vec3 c_skip = s.center, c_all = s.center, c_ref = s.center;
    double r_skip = s.radius, r_all = s.radius, r_ref = s.radius;
    kernels::GrowthPass(view, c_skip, r_skip, target, boxes);
    kernels::GrowthPass(view, c_all, r_all, target, nullptr);
    internal::GrowthPass(view, c_ref, r_ref);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(c_skip[k], c_all[k]) << where << ": growth center";
      EXPECT_EQ(c_all[k], c_ref[k]) << where << ": growth center against the reference";
    }
    EXPECT_EQ(r_skip, r_all) << where << ": growth radius";
    EXPECT_EQ(r_all, r_ref) << where << ": growth radius against the reference";

    const double threshold2 = internal::GrowthCollectSquared(s.radius);
    EXPECT_EQ(kernels::CollectOutside(view, s.center, threshold2, target, boxes),
              kernels::CollectOutside(view, s.center, threshold2, target, nullptr))
        << where << ": collected points";

    const kernels::FarPoints far_skip = kernels::FindFarPoints(view, s.center, s.radius, 1e-9, 16, target, boxes);
    const kernels::FarPoints far_all = kernels::FindFarPoints(view, s.center, s.radius, 1e-9, 16, target, nullptr);
    EXPECT_EQ(far_skip.violators, far_all.violators) << where << ": far points";
    EXPECT_EQ(far_skip.violator_distances, far_all.violator_distances) << where << ": far distances";
    EXPECT_EQ(far_skip.violator_count, far_all.violator_count) << where << ": far count";
    EXPECT_EQ(far_skip.max_upper_distance, far_all.max_upper_distance) << where << ": far bound";
  }
}

const std::vector<Layout>& TestLayouts() {
  static const std::vector<Layout> layouts = {Layout::kPacked32,    Layout::kPacked64,   Layout::kStride24F32,
                                              Layout::kStride48F64, Layout::kSoa32,      Layout::kUnaligned32,
                                              Layout::kReversed64,  Layout::kIndexU32F32};
  return layouts;
}

TEST(LaneBoxes, SkippingChangesNothingOnAdversarialAndRandomSets) {
  std::vector<PointSet> sets = AdversarialSets(700);
  for (PointSet& s : RandomSets(3000)) sets.push_back(std::move(s));
  sets.push_back(SortedAlongX(Gaussian(20000)));
  sets.push_back(SortedAlongX(UniformBall(5003)));
  for (const PointSet& set : sets) {
    for (Layout layout : TestLayouts()) {
      const LaidOut laid = LayOut(set, layout);
      for (int64_t target : kernels::SupportedTargets()) {
        ExpectSkippingChangesNothing(laid.view(), target, laid.name() + " on " + kernels::TargetName(target));
      }
    }
  }
}

TEST(LaneBoxes, SkippingChangesNothingOnMeshes) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : MeshNames()) {
    const Mesh& mesh = LoadMesh(name);
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64}) {
      const LaidOut laid = LayOut(mesh.xyz64, name, layout);
      for (int64_t target : kernels::SupportedTargets()) {
        ExpectSkippingChangesNothing(laid.view(), target, laid.name() + " on " + kernels::TargetName(target));
      }
    }
  }
}

// The passes do read the boxes: boxes shrunk to the centre (wrong ones) make
// the growth pass skip every block, so a sphere that must grow stays put.
TEST(LaneBoxes, PassesReadTheBoxes) {
  const std::vector<float> xyz = ToFloat32(SortedAlongX(Gaussian(4096)).xyz);
  const PointsView view = PointsView::Interleaved(xyz.data(), xyz.size() / 3);
  for (int64_t target : kernels::SupportedTargets()) {
    bool bad = false;
    const internal::KdopRaw raw = kernels::ComputeKdopRaw(view, NormalSet::Fixed(26), true, target, Vec3(), &bad);
    ASSERT_EQ(raw.lane_boxes.size(), 1u);
    internal::LaneBoxes wrong = raw.lane_boxes[0];
    ASSERT_NE(wrong.f, nullptr);
    std::shared_ptr<float[]> zeros(new float[wrong.values]);
    std::fill(zeros.get(), zeros.get() + wrong.values, 0.0f);
    wrong.f = zeros;
    Vec3 c_wrong, c_right;
    double r_wrong = 0.5, r_right = 0.5;
    kernels::GrowthPass(view, c_wrong, r_wrong, target, &wrong);
    kernels::GrowthPass(view, c_right, r_right, target, &raw.lane_boxes[0]);
    EXPECT_EQ(r_wrong, 0.5) << kernels::TargetName(target) << ": every block skipped";
    EXPECT_GT(r_right, 2.0) << kernels::TargetName(target) << ": the gaussian's far points grow it";
  }
}

}  // namespace
}  // namespace bvkit::testing
