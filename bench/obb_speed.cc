// obb_speed: DiTO-26 (and DiTO-14, PCA) against bvkit's own 26-DOP on the
// shared meshes and gaussian sets, one thread, interleaved in one process
// (docs/obb.md, "Speed"). Each round times every method once on every set (a
// call repeated until it has run >= 0.5 ms, the mean taken; "warm": after
// one untimed call, so the points are in cache as far as they fit; "cold":
// the first call included, right after the other sets evicted them); the
// table gives the median over the rounds, and the median of the per-round
// ratios DiTO-26 / 26-DOP (two calls made moments apart, so machine noise
// mostly cancels).
//
//   build/cpp/bench/obb_speed [rounds=41] [target=""] [threads=1] [layout=xyz32|xyz64] [warm|cold]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "bvkit/bvkit.h"
#include "testing/meshes.h"
#include "timing.h"

namespace {

using bvkit::bench::Median;

struct Set {
  std::string name;
  std::vector<float> xyz32;
  std::vector<double> xyz64;
  size_t n() const { return xyz64.size() / 3; }
};

}  // namespace

int Run(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 41;
  bvkit::Options opt;
  opt.target = argc > 2 ? argv[2] : "";
  opt.threads = argc > 3 ? std::atoi(argv[3]) : 1;
  const bool f64 = argc > 4 && std::string(argv[4]) == "xyz64";
  const bool warm = !(argc > 5 && std::string(argv[5]) == "cold");

  std::vector<Set> sets;
  for (const std::string& name : bvkit::testing::MeshNames()) {
    const auto& m = bvkit::testing::LoadMesh(name);
    sets.push_back({name, m.xyz32, m.xyz64});
  }
  for (size_t n : {size_t{100000}, size_t{1000000}}) {
    std::mt19937_64 rng(20100101);
    std::normal_distribution<double> normal(0.0, 1.0);
    Set s{"gauss_" + std::to_string(n), std::vector<float>(3 * n), std::vector<double>(3 * n)};
    for (size_t i = 0; i < 3 * n; ++i) s.xyz64[i] = s.xyz32[i] = static_cast<float>(normal(rng));
    sets.push_back(std::move(s));
  }

  const bvkit::NormalSet k26 = bvkit::NormalSet::Fixed(26);
  const char* names[] = {"26-DOP", "DiTO-26", "DiTO-14", "PCA"};
  constexpr int kMethods = 4;
  std::vector<std::vector<std::vector<double>>> t(sets.size(), std::vector<std::vector<double>>(kMethods));
  std::vector<std::vector<double>> ratio(sets.size());
  double sink = 0.0;
  for (int r = 0; r < rounds; ++r) {
    for (size_t s = 0; s < sets.size(); ++s) {
      const bvkit::PointsView v = f64 ? bvkit::PointsView::Interleaved(sets[s].xyz64.data(), sets[s].n())
                                      : bvkit::PointsView::Interleaved(sets[s].xyz32.data(), sets[s].n());
      const std::function<void()> calls[kMethods] = {
          [&] { sink += bvkit::ComputeKdop(v, k26, opt).hi[0]; },
          [&] { sink += bvkit::ComputeObb(v, bvkit::ObbMethod::kDito26, opt).half_extents[0]; },
          [&] { sink += bvkit::ComputeObb(v, bvkit::ObbMethod::kDito14, opt).half_extents[0]; },
          [&] { sink += bvkit::ComputeObb(v, bvkit::ObbMethod::kPca, opt).half_extents[0]; }};
      for (int m = 0; m < kMethods; ++m) t[s][m].push_back(bvkit::bench::SecondsPerCallFilling(calls[m], 5e-4, warm));
      ratio[s].push_back(t[s][1].back() / t[s][0].back());
    }
  }
  std::printf("obb_speed: %d rounds, target '%s', threads %d, %s, %s; median ms\n\n", rounds, opt.target.c_str(),
              opt.threads, f64 ? "xyz64" : "xyz32", warm ? "warm" : "cold");
  std::printf("| set | n |");
  for (const char* nm : names) std::printf(" %s |", nm);
  std::printf(" DiTO-26 / 26-DOP |\n|---|---|");
  for (int m = 0; m <= kMethods; ++m) std::printf("---|");
  std::printf("\n");
  for (size_t s = 0; s < sets.size(); ++s) {
    std::printf("| %s | %zu |", sets[s].name.c_str(), sets[s].n());
    for (int m = 0; m < kMethods; ++m) std::printf(" %.3f |", 1e3 * Median(t[s][m]));
    std::printf(" %.2f |\n", Median(ratio[s]));
  }
  return sink == 12345.678 ? 1 : 0;
}

// A target this CPU lacks (obb_speed 3 avx512 on an AVX2 machine) or another
// bad argument is a message and exit status 1, not an uncaught exception.
int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "obb_speed: %s\n", error.what());
    return 1;
  }
}
