#include "core/exact_sphere.h"

#include <algorithm>

#include "core/kdop_raw.h"
#include "core/min_sphere_solver.h"
#include "core/sphere_growth.h"
#include "reference/reference.h"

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
  std::vector<size_t> candidates(raw.argmin);
  candidates.insert(candidates.end(), raw.argmax.begin(), raw.argmax.end());
  for (int round = 0; round < kMaxCoreSetRounds; ++round) {
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::vector<Vec3> pts(candidates.size());
    for (size_t i = 0; i < candidates.size(); ++i) pts[i] = PointAt(points, candidates[i]);
    const CandidateSphere solved = SolveCandidates(pts);
    const Vec3 center = solved.sphere.center;
    const double r = solved.sphere.radius;
    const kernels::FarPoints far = FarPointsPass(points, center, r, kCoreSetTolerance, kCoreSetAddPerRound, exec,
                                                   raw.lane_boxes);
    if (far.violator_count == 0) {
      MinimumSphere result;
      result.sphere.center = center;
      result.sphere.radius = std::max(r, far.max_upper_distance);
      for (size_t s : solved.support) result.support.push_back(points.BufferIndex(candidates[s]));
      return result;
    }
    candidates.insert(candidates.end(), far.violators.begin(), far.violators.end());
  }
  return reference::ComputeMinimumSphere(points);
}

}  // namespace bvkit::internal
