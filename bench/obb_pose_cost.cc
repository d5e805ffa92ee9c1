// A lower bound on the time of a pose-covariant DiTO-26 (docs/obb.md,
// "Pose"): one whose extremal points lie along directions tied to the shape
// (the fixed 14- or 26-DOP normals turned into a frame of the points, here
// bvkit's PCA frame) instead of fixed world directions.
//
// Such a DiTO replaces pass 1 (the fixed k-DOP with its blocks, and the
// attainment scan) by a pass that only records the blocks' boxes (at least
// an AABB pass), a pass for the frame (at least an AABB pass), and the
// extremes along the shape-tied directions (at least the block-skipping
// final-pass kernel over them, seeded as the final pass is). The rest (the
// candidate search and the final pass) it keeps. So its time is at least
//   DiTO-26 - pass 1 + 2 AABB + the shape-tied extremes.
// Every quantity is measured once per round, the rounds interleaved; the
// table gives medians over the rounds, one thread, float32 input.
//
//   build/cpp/bench/obb_pose_cost [rounds=41]
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bvkit/bvkit.h"
#include "core/algorithms.h"
#include "core/obb_internal.h"
#include "testing/meshes.h"
#include "timing.h"

namespace {

using bvkit::bench::Median;

/// One call of f, in milliseconds.
template <class F>
double Ms(F&& f) {
  return 1e3 * bvkit::bench::MedianSeconds(1, f);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bvkit;
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 41;
  std::printf("obb_pose_cost: %d rounds, one thread, float32; median ms\n\n", rounds);
  std::printf(
      "| mesh | n | DiTO-26 | pass 1 | AABB | 7 tied dirs | 13 tied dirs | bound, 7 dirs / DiTO-26 | bound, 13 dirs / "
      "DiTO-26 |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : bvkit::testing::MeshNames()) {
    const bvkit::testing::Mesh& mesh = bvkit::testing::LoadMesh(name);
    const PointsView view = PointsView::Interleaved(mesh.xyz32.data(), mesh.size());
    Options options;
    options.threads = 1;
    const internal::Exec exec = internal::Prepare(view, options);
    const Aabb box = internal::AabbPass(view, exec);
    const internal::Frame frame = internal::PcaFrame(view, Vec3(), box);
    // The 26-DOP's 13 normals turned into the frame: the axes first, then the
    // six face diagonals, then the four body diagonals (the 14-DOP's seven:
    // the axes and the body diagonals).
    const NormalSet& fixed = NormalSet::FixedRef(26);
    std::vector<Vec3> tied;
    for (size_t i = 0; i < fixed.size(); ++i) {
      const Vec3 n = fixed.eval()[i];
      tied.push_back(frame[0] * n.x + frame[1] * n.y + frame[2] * n.z);
    }
    std::vector<Vec3> tied7(tied.begin(), tied.begin() + 3);
    tied7.insert(tied7.end(), tied.end() - 4, tied.end());
    const NormalSet first9 = NormalSet::Custom(tied.data(), 9), last4 = NormalSet::Custom(tied.data() + 9, 4);
    const NormalSet seven = NormalSet::Custom(tied7.data(), tied7.size());
    const internal::ExtremalPoints ext = internal::FindExtremalPoints(view, 26, exec);
    double lo[9], hi[9];
    std::vector<double> dito, pass1, aabb, dirs7, dirs13;
    for (int r = 0; r < rounds; ++r) {
      dito.push_back(Ms([&] { (void)ComputeObb(view, ObbMethod::kDito26, options); }));
      pass1.push_back(Ms([&] { internal::FindExtremalPoints(view, 26, exec); }));
      aabb.push_back(Ms([&] { internal::AabbPass(view, exec); }));
      dirs7.push_back(Ms([&] { internal::FinalSlabs(view, seven, ext.origin, &ext, exec, lo, hi); }));
      dirs13.push_back(Ms([&] {
        internal::FinalSlabs(view, first9, ext.origin, &ext, exec, lo, hi);
        internal::FinalSlabs(view, last4, ext.origin, &ext, exec, lo, hi);
      }));
    }
    const double t = Median(dito), p = Median(pass1), a = Median(aabb), d7 = Median(dirs7), d13 = Median(dirs13);
    std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f | %.2f |\n", name.c_str(), mesh.size(), t, p, a,
                d7, d13, (t - p + 2 * a + d7) / t, (t - p + 2 * a + d13) / t);
  }
  return 0;
}
