// thread_wakeup: what a threaded call pays when oneTBB's worker is asleep.
//
// thread_ratios alternates one-thread and two-thread calls, so each
// two-thread call starts while the worker sleeps (it slept through the
// one-thread call before it). A program that calls bvkit once per frame sees
// that too; one that calls it in a loop does not. This measures both, per
// algorithm, on gaussian sets, in rounds (one round: two one-thread calls,
// then five two-thread calls back to back), so every figure sees the same
// machine state:
//   first  = the first two-thread call of a round (the worker was idle),
//   warm   = the median of the other four (the worker still spinning).
//
//   build/cpp/bench/thread_wakeup [rounds=31] [sizes=1000000,10000000]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bvkit/bvkit.h"
#include "timing.h"

namespace {

using bvkit::bench::Clock;
using bvkit::bench::Median;
volatile double g_sink;

double Seconds(const std::function<void(int)>& call, int threads) {
  const auto a = Clock::now();
  call(threads);
  return std::chrono::duration<double>(Clock::now() - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 31;
  std::vector<size_t> sizes = {1000000, 10000000};
  if (argc > 2) {
    sizes.clear();
    std::stringstream list(argv[2]);
    for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::stoul(item));
  }
  std::printf("thread_wakeup: %d rounds, best target; median ms per call; ratios are 1-thread time / 2-thread time\n\n",
              rounds);
  std::printf("| points | algorithm | 1 thread | 2 threads, first | 2 threads, warm | first vs 1 | warm vs 1 |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|\n");
  for (size_t n : sizes) {
    std::vector<float> xyz(3 * n);
    std::mt19937 rng(7);
    std::normal_distribution<float> gauss;
    for (float& v : xyz) v = gauss(rng);
    const bvkit::PointsView view = bvkit::PointsView::Interleaved(xyz.data(), n);
    const bvkit::NormalSet normals = bvkit::NormalSet::Fixed(26);
    for (const char* algo : {"kdop26", "epos26", "exact"}) {
      const std::string a = algo;
      const std::function<void(int)> call = [&](int threads) {
        bvkit::Options o;
        o.threads = threads;
        if (a == "kdop26") g_sink = bvkit::ComputeKdop(view, normals, o).hi[0];
        if (a == "epos26") g_sink = bvkit::ComputeSphere(view, bvkit::SphereMethod::kEpos26, o).radius;
        if (a == "exact") g_sink = bvkit::ComputeSphere(view, bvkit::SphereMethod::kExact, o).radius;
      };
      call(1), call(2);  // warm up
      std::vector<double> one, first, warm;
      for (int r = 0; r < rounds; ++r) {
        for (int k = 0; k < 2; ++k) one.push_back(Seconds(call, 1));
        first.push_back(Seconds(call, 2));
        for (int k = 0; k < 4; ++k) warm.push_back(Seconds(call, 2));
      }
      const double t1 = Median(one), tf = Median(first), tw = Median(warm);
      std::printf("| %zu | %s | %.3f | %.3f | %.3f | %.2fx | %.2fx |\n", n, algo, 1e3 * t1, 1e3 * tf, 1e3 * tw,
                  t1 / tf, t1 / tw);
    }
  }
  return 0;
}
