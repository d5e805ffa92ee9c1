// The k-DOP pass for float input, compiled once per target. float and double
// live in separate files so that they compile in parallel.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/kdop_kernels_f32.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/kdop_kernels-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {

void KdopRaw_f32(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3* origin,
                internal::KdopRaw* raw, bool* bad) {
  raw->origin = *origin;
  KdopRawT<float>(v, normals, extremes, raw, bad);
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/dispatch.h"
#include "kernels/kdop_variants.h"

namespace bvkit::kernels {

HWY_EXPORT(KdopRaw_f32);

void KdopRawDispatch_f32(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3& origin,
                        int64_t target, internal::KdopRaw* raw, bool* bad) {
  BVKIT_DISPATCH(KdopRaw_f32, target)(v, normals, extremes, &origin, raw, bad);
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
