// One precision's k-DOP entry, compiled once per target by a file that
// defines BVKIT_KDOP_T (the point type: float or double) and BVKIT_KDOP_IMPL
// (the per-target entry's name, one per file): kdop_kernels_f32.cc and
// kdop_kernels_f64.cc. Its dispatcher is KdopRawDispatch<BVKIT_KDOP_T>
// (kdop_variants.h).
#if !defined(BVKIT_KDOP_T) || !defined(BVKIT_KDOP_IMPL)
#error "define BVKIT_KDOP_T and BVKIT_KDOP_IMPL before including kernels/kdop_entry-inl.h"
#endif
#if defined(BVKIT_KDOP_ENTRY_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_KDOP_ENTRY_INL_H_
#undef BVKIT_KDOP_ENTRY_INL_H_
#else
#define BVKIT_KDOP_ENTRY_INL_H_
#endif

#include "base/kdop_raw.h"
#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "hwy/highway.h"
#include "kernels/kdop_kernels-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {

void BVKIT_KDOP_IMPL(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3* origin,
                     internal::KdopRaw* raw, bool* bad) {
  raw->origin = *origin;
  KdopRawT<BVKIT_KDOP_T>(v, normals, extremes, raw, bad);
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/dispatch.h"
#include "kernels/kdop_variants.h"

namespace bvkit::kernels {

HWY_EXPORT(BVKIT_KDOP_IMPL);

template <>
void KdopRawDispatch<BVKIT_KDOP_T>(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3& origin,
                                   int64_t target, internal::KdopRaw* raw, bool* bad) {
  BVKIT_DISPATCH(BVKIT_KDOP_IMPL, target)(v, normals, extremes, &origin, raw, bad);
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE

#endif  // BVKIT_KDOP_ENTRY_INL_H_
