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
#include <string>
#include <vector>

#include "algorithm_calls.h"
#include "bvkit/bvkit.h"
#include "testing/point_sets.h"
#include "timing.h"

namespace {

using bvkit::bench::Clock;
using bvkit::bench::Median;

double Seconds(const std::function<void()>& call) {
  const auto a = Clock::now();
  call();
  return std::chrono::duration<double>(Clock::now() - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 31;
  const std::vector<size_t> sizes = bvkit::bench::SizesArgument(argc > 2 ? argv[2] : nullptr);
  std::printf("thread_wakeup: %d rounds, best target; median ms per call; ratios are 1-thread time / 2-thread time\n\n",
              rounds);
  std::printf("| points | algorithm | 1 thread | 2 threads, first | 2 threads, warm | first vs 1 | warm vs 1 |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|\n");
  for (size_t n : sizes) {
    const std::vector<float> xyz = bvkit::testing::ToFloat32(bvkit::testing::Gaussian(n).xyz);
    const bvkit::PointsView view = bvkit::PointsView::Interleaved(xyz.data(), n);
    for (const char* algo : {"kdop26", "epos26", "exact"}) {
      const bvkit::Options one{"", 1}, two{"", 2};
      const std::function<void()> single = bvkit::bench::AlgorithmCall(algo, view, one);
      const std::function<void()> pair = bvkit::bench::AlgorithmCall(algo, view, two);
      single(), pair();  // warm up
      std::vector<double> t1, first, warm;
      for (int r = 0; r < rounds; ++r) {
        for (int k = 0; k < 2; ++k) t1.push_back(Seconds(single));
        first.push_back(Seconds(pair));
        for (int k = 0; k < 4; ++k) warm.push_back(Seconds(pair));
      }
      const double m1 = Median(t1), mf = Median(first), mw = Median(warm);
      std::printf("| %zu | %s | %.3f | %.3f | %.3f | %.2fx | %.2fx |\n", n, algo, 1e3 * m1, 1e3 * mf, 1e3 * mw, m1 / mf,
                  m1 / mw);
    }
  }
  return 0;
}
