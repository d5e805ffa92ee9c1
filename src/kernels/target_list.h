// The SIMD targets compiled into bvkit's kernels, in one place.
#pragma once

#include <cstdint>
#include <vector>

namespace bvkit::kernels {

/// Highway target bits compiled into bvkit and supported by this CPU, in
/// order of preference (best last).
std::vector<int64_t> SupportedTargets();
/// "sse4", "avx2", "avx512", "neon", "sve", ... for a Highway target bit.
const char* TargetName(int64_t target);

}  // namespace bvkit::kernels
