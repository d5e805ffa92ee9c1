#include "core/exact_sphere.h"

#include <algorithm>

#include "base/kdop_raw.h"
#include "base/min_sphere_solver.h"
#include "base/sphere_growth.h"
#include "core/partial_access.h"

namespace bvkit::internal {

CandidateSphere SolveCandidates(const std::vector<Vec3>& pts) {
  const SolvedSphere solved = SolveMinimumSphereGlobal(pts.data(), pts.size());
  CandidateSphere out;
  out.sphere.center = solved.center;
  out.sphere.radius = EnclosingRadius(out.sphere.center, pts.data(), pts.size(), 0.0);
  out.support.assign(solved.support.begin(), solved.support.end());
  return out;
}

MinimumSphere CoreSetMinimumSphere(const PointsView& points, const Exec& exec) {
  const KdopRaw raw = KdopPass(points, NormalSet::FixedRef(26), true, exec);
  std::vector<size_t> ids(raw.argmin);
  ids.insert(ids.end(), raw.argmax.begin(), raw.argmax.end());
  // The loop bvkit.dask drives chunk by chunk; here one pass covers all points
  // and reuses the k-DOP pass's lane boxes.
  MinimumSphereSearch search = PartialAccess::Search(points, std::move(ids));
  for (;;) {
    const Sphere s = search.round_sphere();
    const kernels::FarPoints far =
        FarPointsPass(points, s.center, s.radius, kCoreSetTolerance, search.keep(), exec, raw.lane_boxes);
    if (search.Advance(PartialAccess::FromPass(points, 0, s, search.keep(), far))) break;
  }
  MinimumSphere result = search.Result();
  for (size_t& k : result.support) k = points.BufferIndex(k);
  return result;
}

}  // namespace bvkit::internal
