#include "core/passes.h"

#include <numeric>

#include "base/min_sphere_solver.h"
#include "base/rounding.h"
#include "base/sphere_growth.h"
#include "bvkit/errors.h"
#include "core/validate.h"
#include "kernels/kdop_kernels.h"
#include "reference/reference.h"

namespace bvkit::internal {
namespace {

/// The scalar reference checks nothing on the fly: check exactly instead.
bool AnyNonFinite(const PointsView& chunk) {
  try {
    ValidateFinite(chunk);
    return false;
  } catch (const InputError&) { return true; }
}

}  // namespace

KdopRaw ChunkKdopRaw(const PointsView& chunk, const NormalSet& normals, bool extremes, const Vec3& origin,
                     const ResolvedTarget& target, bool* maybe_nonfinite) {
  *maybe_nonfinite = false;
  if (target.scalar) {  // as engine.cc's KdopChunk, with Prepare's up-front check
    *maybe_nonfinite = AnyNonFinite(chunk);
    return reference::ComputeKdopRaw(chunk, normals, extremes, origin);
  }
  return kernels::ComputeKdopRaw(chunk, normals, extremes, target.hwy_target, origin, maybe_nonfinite);
}

KdopRaw ChunkKdopRawWide(const PointsView& chunk, const NormalSet& normals, bool extremes, const Vec3& origin) {
  // engine.cc's WideIfNeeded: float64 scaled by 2^-8, float32 unscaled.
  return reference::ComputeKdopRawWide(chunk, normals, extremes, origin, chunk.type == ScalarType::kFloat64 ? 8 : 0);
}

Aabb ChunkAabb(const PointsView& chunk, const ResolvedTarget& target, bool* maybe_nonfinite) {
  *maybe_nonfinite = false;
  if (target.scalar) {
    *maybe_nonfinite = AnyNonFinite(chunk);
    return reference::ComputeAabb(chunk);
  }
  return kernels::ComputeAabb(chunk, target.hwy_target, maybe_nonfinite);
}

Sphere EposInitialFromPoints(const PointsView& extremal) {
  // EposInitialSphere sorts and deduplicates the extremes' positions; the
  // points come in that order already, so positions 0..m-1 stand for them.
  KdopRaw raw;
  raw.argmin.resize(extremal.size());
  std::iota(raw.argmin.begin(), raw.argmin.end(), size_t{0});
  return EposInitialSphere(extremal, raw);
}

Sphere RitterInitialFromPoints(const PointsView& six) {
  KdopRaw raw;
  raw.argmin = {0, 1, 2};
  raw.argmax = {3, 4, 5};
  return RitterInitialSphere(six, raw);
}

std::vector<size_t> ChunkGrowthCandidates(const PointsView& chunk, const Vec3& center, double radius,
                                          const ResolvedTarget& target) {
  const double threshold2 = GrowthCollectSquared(radius);  // GrowthPassExec's
  if (target.scalar) return kernels::CollectOutsideScalar(chunk, center, threshold2);
  return kernels::CollectOutside(chunk, center, threshold2, target.hwy_target);
}

void GrowthOver(const PointsView& points, Vec3& center, double& radius, const ResolvedTarget& target) {
  if (points.size() == 0) return;
  if (target.scalar) return GrowthPass(points, center, radius);
  kernels::GrowthPass(points, center, radius, target.hwy_target);
}

CandidateSphere SolveCandidates(const PointsView& candidates) {
  std::vector<Vec3> pts(candidates.size());
  for (size_t i = 0; i < pts.size(); ++i) pts[i] = PointAt(candidates, i);
  return SolveCandidates(pts);
}

kernels::FarPoints ChunkFarPoints(const PointsView& chunk, const Vec3& center, double r, double tolerance, size_t keep,
                                  const ResolvedTarget& target) {
  if (target.scalar) return kernels::FindFarPointsScalar(chunk, center, r, tolerance, keep);
  return kernels::FindFarPoints(chunk, center, r, tolerance, keep, target.hwy_target);
}

}  // namespace bvkit::internal
