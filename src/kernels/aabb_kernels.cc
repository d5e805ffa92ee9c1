// The AABB pass (aabb_kernels-inl.h), compiled once per target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/aabb_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/aabb_kernels-inl.h"

#if HWY_ONCE
#include "kernels/aabb_kernels.h"
#include "kernels/dispatch.h"

namespace bvkit::kernels {

HWY_EXPORT(AabbImpl);

Aabb ComputeAabb(const PointsView& points, int64_t target, bool* maybe_nonfinite) {
  Aabb box;
  BVKIT_DISPATCH(AabbImpl, target)(points, &box, maybe_nonfinite);
  return box;
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
