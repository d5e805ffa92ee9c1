// Dispatch for kdop_kernels.h: compiles kdop_kernels-inl.h once per target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/kdop_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/kdop_kernels-inl.h"

#if HWY_ONCE
#include "kernels/dispatch.h"
#include "kernels/kdop_kernels.h"

namespace bvkit::kernels {

HWY_EXPORT(KdopRawImpl);
HWY_EXPORT(AabbImpl);

internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes,
                                 int64_t target, const Vec3& origin, bool* maybe_nonfinite) {
  internal::KdopRaw raw;
  BVKIT_DISPATCH(KdopRawImpl, target)(points, normals, want_extremes, &origin, &raw, maybe_nonfinite);
  return raw;
}

Aabb ComputeAabb(const PointsView& points, int64_t target, bool* maybe_nonfinite) {
  Aabb box;
  BVKIT_DISPATCH(AabbImpl, target)(points, &box, maybe_nonfinite);
  return box;
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE

#if HWY_ONCE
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
  std::vector<int64_t> out;
  const int64_t usable = HWY_TARGETS & hwy::SupportedTargets() & ~(HWY_EMU128 | HWY_SCALAR);
  // Highway numbers better targets with lower bits: walk from the top down.
  for (int bit = 62; bit >= 0; --bit) {
    const int64_t t = int64_t{1} << bit;
    if (usable & t) out.push_back(t);
  }
  return out;
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
