// The exact minimum enclosing sphere of all points: the solver on
// coordinates relative to the first point, then the radius rounded outward
// over every point, so that the guarantee holds for the stored center.
#include "base/min_sphere_solver.h"
#include "base/sphere_growth.h"
#include "reference/reference.h"

namespace bvkit::reference {

MinimumSphere ComputeMinimumSphere(const PointsView& points) {
  const size_t n = points.size();
  std::vector<Vec3> pts(n);
  for (size_t k = 0; k < n; ++k) pts[k] = internal::PointAt(points, k);
  const internal::SolvedSphere solved = internal::SolveMinimumSphereGlobal(pts.data(), n);
  MinimumSphere result;
  result.sphere.center = solved.center;
  double r = 0.0;
  for (size_t k = 0; k < n; ++k)
    r = std::max(r, internal::UpperDistance(internal::PointAt(points, k), result.sphere.center));
  result.sphere.radius = r;
  for (size_t s : solved.support) result.support.push_back(points.BufferIndex(s));
  return result;
}

}  // namespace bvkit::reference
