// Resolving Options::target to an implementation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bvkit::internal {

/// "scalar" first, then the SIMD targets this CPU runs, narrowest first.
std::vector<std::string> AvailableTargetNames();

/// Which implementation a call uses: the scalar reference, or a SIMD target.
struct ResolvedTarget {
  bool scalar = true;
  int64_t hwy_target = 0;  ///< a HWY_* target bit when !scalar
};

/// "" resolves to the best target; an unknown or unsupported name throws
/// InputError listing the valid ones.
ResolvedTarget ResolveTarget(const std::string& name);

}  // namespace bvkit::internal
