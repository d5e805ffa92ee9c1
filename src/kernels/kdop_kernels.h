// SIMD k-DOP passes (Google Highway, one source for every target).
//
// Same contract as the scalar references in reference/reference.h, and the
// same results bit for bit: projections are the same float expressions,
// reductions are exact (min/max), and ties resolve to the earliest point.
#pragma once

#include <cstdint>

#include "base/kdop_raw.h"
#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "kernels/aabb_kernels.h"  // ComputeAabb, declared here before it had its own header
#include "kernels/target_list.h"   // SupportedTargets, TargetName, likewise

namespace bvkit::kernels {

/// Raw k-DOP (see internal::KdopRaw) on `target`, relative to `origin` (a
/// point of the set). Sets *maybe_nonfinite when a coordinate may be NaN or
/// infinite (callers then run the exact check).
internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes, int64_t target,
                                 const Vec3& origin, bool* maybe_nonfinite);

}  // namespace bvkit::kernels
