// Dispatch for batch_kernels.h: compiles batch_kernels-inl.h once per target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/batch_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/batch_kernels-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {

void BatchKdopImpl(const PointsView& v, const int64_t* offsets, size_t i0, size_t i1, int fixed_k, size_t max_points,
                   double* mn, double* mx, size_t stride, double* origin, uint32_t* slot_object, uint8_t* status) {
  if (v.type == ScalarType::kFloat32) {
    return BatchKdopByK<float>(v, offsets, i0, i1, fixed_k, max_points, mn, mx, stride, origin, slot_object, status);
  }
  return BatchKdopByK<double>(v, offsets, i0, i1, fixed_k, max_points, mn, mx, stride, origin, slot_object, status);
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/dispatch.h"

namespace bvkit::kernels {

HWY_EXPORT(BatchKdopImpl);

bool BatchKdopSupports(int fixed_k) {
  return fixed_k == 6 || fixed_k == 14 || fixed_k == 18 || fixed_k == 26 || fixed_k == 98;
}

void BatchKdopRaw(const PointsView& points, const int64_t* offsets, size_t i0, size_t i1, int fixed_k,
                  size_t max_points, int64_t target, double* min, double* max, size_t stride, double* origin,
                  uint32_t* slot_object, uint8_t* status) {
  BVKIT_DISPATCH(BatchKdopImpl, target)
  (points, offsets, i0, i1, fixed_k, max_points, min, max, stride, origin, slot_object, status);
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
