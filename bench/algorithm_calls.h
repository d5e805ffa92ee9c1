// What the thread benchmarks (thread_ratios, thread_wakeup) call and how they
// read their size lists, in one place.
#pragma once

#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "bvkit/bvkit.h"

namespace bvkit::bench {

inline volatile double g_call_sink;

/// One call of `algo` ("aabb", "kdop26", "epos26", anything else: "exact")
/// on v with options o, its result kept alive.
inline std::function<void()> AlgorithmCall(const std::string& algo, const PointsView& v, const Options& o) {
  if (algo == "aabb") return [=] { g_call_sink = ComputeAabb(v, o).hi.x; };
  if (algo == "kdop26") return [=] { g_call_sink = ComputeKdop(v, NormalSet::Fixed(26), o).hi[0]; };
  if (algo == "epos26") return [=] { g_call_sink = ComputeSphere(v, SphereMethod::kEpos26, o).radius; };
  return [=] { g_call_sink = ComputeSphere(v, SphereMethod::kExact, o).radius; };
}

/// The point counts of a comma-separated argument ("1000000,10000000"), or
/// the default 1M and 10M when it is absent.
inline std::vector<size_t> SizesArgument(const char* arg) {
  if (arg == nullptr) return {1000000, 10000000};
  std::vector<size_t> sizes;
  std::stringstream list(arg);
  for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::stoul(item));
  return sizes;
}

}  // namespace bvkit::bench
