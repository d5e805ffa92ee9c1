// Wall-clock timing helpers shared by the hand-written benchmarks
// (guarantee_cost, obb_speed, thread_ratios): medians, per-call times, and
// ABBA-interleaved pairs, so that two configurations compared in one ratio
// see the same machine state (the VM is shared and its speed drifts).
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace bvkit::bench {

using Clock = std::chrono::steady_clock;

/// The median (upper median for an even count); 0 for no samples.
inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Seconds per call of `f`, averaged over `calls` back-to-back calls.
inline double SecondsPerCall(const std::function<void()>& f, int calls) {
  const auto a = Clock::now();
  for (int i = 0; i < calls; ++i) f();
  return std::chrono::duration<double>(Clock::now() - a).count() / calls;
}

/// Median over `reps` single calls of `f`, in seconds.
template <typename F>
double MedianSeconds(int reps, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - a).count());
  }
  return Median(std::move(t));
}

/// Mean seconds per call of `f` over as many calls as fill `min_seconds`
/// (after one untimed call when `warm`).
inline double SecondsPerCallFilling(const std::function<void()>& f, double min_seconds, bool warm) {
  if (warm) f();
  int calls = 0;
  const auto a = Clock::now();
  double elapsed = 0.0;
  do {
    f();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - a).count();
  } while (elapsed < min_seconds);
  return elapsed / calls;
}

struct Pair {
  double a, b, ratio;  ///< median seconds per call of A and of B; median of A_i / B_i
};

/// A against B in `pairs` rounds of ~2 ms each, alternating which goes
/// first (ABBA), after one warm-up call of each.
inline Pair Interleaved(const std::function<void()>& a, const std::function<void()>& b, int pairs) {
  a(), b();  // warm up (and first-touch any lazily built tables)
  const double one = std::max(SecondsPerCall(a, 1), 1e-7);
  const int calls = std::max(1, static_cast<int>(2e-3 / one));
  std::vector<double> ta, tb, r;
  for (int i = 0; i < pairs; ++i) {
    double x, y;
    if (i % 2 == 0) {
      x = SecondsPerCall(a, calls), y = SecondsPerCall(b, calls);
    } else {
      y = SecondsPerCall(b, calls), x = SecondsPerCall(a, calls);
    }
    ta.push_back(x), tb.push_back(y), r.push_back(x / y);
  }
  return {Median(ta), Median(tb), Median(r)};
}

}  // namespace bvkit::bench
