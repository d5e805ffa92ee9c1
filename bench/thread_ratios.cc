// thread_ratios: one thread against two, and against automatic (threads = 0),
// measured interleaved (docs/parallel.md, "Ratios, interleaved").
//
// Google Benchmark runs each configuration's repetitions back to back, so on
// a VM whose speed drifts within minutes a ratio of two of its rows mixes the
// drift in. Here the two configurations alternate sample by sample (ABBA
// order), each sample long enough (>= 2 ms, many calls for small meshes) to
// be above the clock's noise, and the figure reported is the median of the
// per-pair ratios, beside each configuration's median time.
//
//   build/cpp/bench/thread_ratios [pairs=41] [target=""] [sizes=1000000,10000000]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "algorithm_calls.h"
#include "bvkit/bvkit.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"
#include "timing.h"

namespace {

using bvkit::bench::AlgorithmCall;
using bvkit::bench::Interleaved;
using bvkit::bench::Pair;

void Rows(const std::string& name, const bvkit::PointsView& v, const std::string& target, int pairs) {
  for (const char* algo : {"aabb", "kdop26", "epos26", "exact"}) {
    const bvkit::Options one{target, 1}, two{target, 2}, automatic{target, 0};
    const Pair p2 = Interleaved(AlgorithmCall(algo, v, one), AlgorithmCall(algo, v, two), pairs);
    const Pair pa = Interleaved(AlgorithmCall(algo, v, one), AlgorithmCall(algo, v, automatic), pairs);
    std::printf("| %s | %zu | %s | %.4f | %.4f | %.4f | %.2fx | %.3fx |\n", name.c_str(), v.size(), algo, p2.a * 1e3,
                p2.b * 1e3, pa.b * 1e3, p2.ratio, pa.ratio);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int pairs = argc > 1 ? std::atoi(argv[1]) : 41;
  const std::string target = argc > 2 ? argv[2] : "";
  const std::vector<size_t> sizes = bvkit::bench::SizesArgument(argc > 3 ? argv[3] : nullptr);
  std::printf("target %s; median of %d interleaved pairs; ratios are 1-thread time / other time\n\n",
              target.empty() ? "(best)" : target.c_str(), pairs);
  std::printf("| data | points | algorithm | 1 thread ms | 2 threads ms | auto ms | 2 vs 1 | auto vs 1 |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|\n");
  if (bvkit::testing::MeshesDirExists()) {
    for (const std::string& name : bvkit::testing::MeshNames()) {
      const bvkit::testing::Mesh& mesh = bvkit::testing::LoadMesh(name);
      Rows(name, bvkit::PointsView::Interleaved(mesh.xyz32.data(), mesh.size()), target, pairs);
    }
  } else {
    std::fprintf(stderr, "meshes not found in %s (set BVKIT_MESHES): synthetic sets only\n",
                 bvkit::testing::MeshesDir().c_str());
  }
  for (size_t n : sizes) {
    const std::vector<float> xyz = bvkit::testing::ToFloat32(bvkit::testing::Gaussian(n).xyz);
    Rows("gauss", bvkit::PointsView::Interleaved(xyz.data(), n), target, std::max(11, pairs / 4));
  }
  return 0;
}
