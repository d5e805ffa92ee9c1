// EPOS-k (Larsson, "Fast and tight fitting bounding spheres", SIGRAD 2008):
// the extremal points of a k-DOP, the exact minimum sphere of those points,
// then one growth pass over all points (paper Section 3, Figure 3).
#include <algorithm>

#include "core/min_sphere_solver.h"
#include "core/sphere_growth.h"
#include "reference/reference.h"

namespace bvkit::internal {

// Shared with the fast paths: the initial sphere from the extremal points.
Sphere EposInitialSphere(const PointsView& points, const KdopRaw& raw) {
  std::vector<size_t> ids(raw.argmin);
  ids.insert(ids.end(), raw.argmax.begin(), raw.argmax.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<Vec3> pts(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) pts[i] = PointAt(points, ids[i]);
  Sphere s;
  s.center = SolveMinimumSphereGlobal(pts.data(), pts.size()).center;
  s.radius = EnclosingRadius(s.center, pts.data(), pts.size(), 0.0);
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
