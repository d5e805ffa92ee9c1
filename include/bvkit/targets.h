// Compute targets: "scalar" (the reference) and the SIMD instruction sets
// compiled in and supported by this CPU.
#pragma once

#include <string>
#include <vector>

namespace bvkit {

/// Names usable as Options::target on this machine, best last, "scalar" first.
std::vector<std::string> AvailableTargets();
/// The target Options::target == "" resolves to.
std::string BestTarget();

}  // namespace bvkit
