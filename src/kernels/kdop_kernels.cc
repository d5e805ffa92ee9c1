// The k-DOP pass by input precision (each precision's pass is compiled per
// target in kdop_kernels_f32.cc and kdop_kernels_f64.cc).
#include "kernels/kdop_kernels.h"
#include "kernels/kdop_variants.h"

namespace bvkit::kernels {

internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes, int64_t target,
                                 const Vec3& origin, bool* maybe_nonfinite) {
  internal::KdopRaw raw;
  if (points.type == ScalarType::kFloat32) {
    KdopRawDispatch<float>(points, normals, want_extremes, origin, target, &raw, maybe_nonfinite);
  } else {
    KdopRawDispatch<double>(points, normals, want_extremes, origin, target, &raw, maybe_nonfinite);
  }
  return raw;
}

}  // namespace bvkit::kernels
