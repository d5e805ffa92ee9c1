// Dispatch for sphere_kernels.h: compiles sphere_kernels-inl.h once per target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/sphere_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/sphere_kernels-inl.h"

#if HWY_ONCE
#include "kernels/dispatch.h"
#include "kernels/far_points.h"
#include "kernels/sphere_kernels.h"

namespace bvkit::kernels {

HWY_EXPORT(GrowthPassImpl);
HWY_EXPORT(FindFarPointsImpl);
HWY_EXPORT(CollectOutsideImpl);

std::vector<size_t> CollectOutside(const PointsView& points, const Vec3& center, double threshold2, int64_t target,
                                   const internal::LaneBoxes* boxes) {
  std::vector<size_t> out;
  BVKIT_DISPATCH(CollectOutsideImpl, target)(points, boxes, &center, threshold2, &out);
  return out;
}

std::vector<size_t> CollectOutsideScalar(const PointsView& points, const Vec3& center, double threshold2) {
  std::vector<size_t> out;
  for (size_t k = 0; k < points.size(); ++k) {
    if (OutsideSquared(internal::PointAt(points, k), center, threshold2)) out.push_back(k);
  }
  return out;
}

void GrowthPass(const PointsView& points, Vec3& center, double& radius, int64_t target,
                const internal::LaneBoxes* boxes) {
  BVKIT_DISPATCH(GrowthPassImpl, target)(points, boxes, &center, &radius);
}

FarPoints FindFarPoints(const PointsView& points, const Vec3& center, double r, double tolerance, size_t keep,
                        int64_t target, const internal::LaneBoxes* boxes) {
  FarPoints out;
  BVKIT_DISPATCH(FindFarPointsImpl, target)(points, boxes, &center, r, tolerance, keep, &out);
  return out;
}

FarPoints FindFarPointsScalar(const PointsView& points, const Vec3& center, double r, double tolerance, size_t keep) {
  FarPointsCollector collect(center, r, tolerance, keep);
  for (size_t k = 0; k < points.size(); ++k) collect.Visit(k, internal::PointAt(points, k));
  return collect.Finish();
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
