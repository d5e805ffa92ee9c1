// EPOS-k (Larsson, "Fast and tight fitting bounding spheres", SIGRAD 2008):
// the extremal points of a k-DOP, the exact minimum sphere of those points,
// then one growth pass over all points (paper Section 3, Figure 3).
#include <algorithm>

#include "base/min_sphere_solver.h"
#include "base/small_buffer.h"
#include "base/sphere_growth.h"
#include "reference/reference.h"

namespace bvkit::internal {

// Shared with the fast paths: the initial sphere from the extremal points.
Sphere EposInitialSphere(const PointsView& points, const KdopRaw& raw) {
  // On the stack up to the 98-DOP's 98 extremes: this runs once per call.
  SmallBuffer<size_t, 98> ids(raw.argmin.size() + raw.argmax.size());
  std::copy(raw.argmin.begin(), raw.argmin.end(), ids.begin());
  std::copy(raw.argmax.begin(), raw.argmax.end(), ids.begin() + raw.argmin.size());
  std::sort(ids.begin(), ids.end());
  const size_t m = static_cast<size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
  SmallBuffer<Vec3, 98> pts(m);
  for (size_t i = 0; i < m; ++i) pts[i] = PointAt(points, ids[i]);
  Sphere s;
  s.center = SolveMinimumSphereGlobal(pts.data(), m).center;
  s.radius = EnclosingRadius(s.center, pts.data(), m, 0.0);
  return s;
}

}  // namespace bvkit::internal

namespace bvkit::reference {

Sphere ComputeEpos(const PointsView& points, int k) {
  const internal::KdopRaw raw = ComputeKdopRaw(points, NormalSet::FixedRef(k), /*want_extremes=*/true);
  Sphere s = internal::EposInitialSphere(points, raw);
  internal::GrowthPass(points, s.center, s.radius);
  return s;
}

}  // namespace bvkit::reference
