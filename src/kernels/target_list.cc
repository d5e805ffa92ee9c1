// The SIMD targets compiled into bvkit's kernels. Built with the kernels'
// flags (CMakeLists.txt), so HWY_TARGETS here is the list every kernel
// family compiles.
#include "kernels/target_list.h"

#include "hwy/highway.h"
#include "hwy/targets.h"

namespace bvkit::kernels {

const char* TargetName(int64_t target) {
  switch (target) {
    case HWY_SSE4: return "sse4";
    case HWY_AVX2: return "avx2";
    case HWY_AVX3: return "avx512";
#if HWY_ARCH_ARM
    case HWY_NEON: return "neon";
#endif
    default: return hwy::TargetName(target);
  }
}

std::vector<int64_t> SupportedTargets() {
  // Computed once: hwy::SupportedTargets() runs CPUID, which in a VM costs
  // more than a whole small call.
  static const std::vector<int64_t> targets = [] {
    std::vector<int64_t> out;
    const int64_t usable = HWY_TARGETS & hwy::SupportedTargets() & ~(HWY_EMU128 | HWY_SCALAR);
    // Highway numbers better targets with lower bits: walk from the top down.
    for (int bit = 62; bit >= 0; --bit) {
      const int64_t t = int64_t{1} << bit;
      if (usable & t) out.push_back(t);
    }
    return out;
  }();
  return targets;
}

}  // namespace bvkit::kernels
