// SIMD k-DOP and AABB passes (Google Highway, one source for every target).
//
// Same contract as the scalar references in reference/reference.h, and the
// same results bit for bit: projections are the same float expressions,
// reductions are exact (min/max), and ties resolve to the earliest point.
#pragma once

#include <cstdint>
#include <vector>

#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "core/kdop_raw.h"

namespace bvkit::kernels {

/// Highway target bits compiled into bvkit and supported by this CPU, in
/// order of preference (best last).
std::vector<int64_t> SupportedTargets();
/// "sse4", "avx2", "avx512", "neon", "sve", ... for a Highway target bit.
const char* TargetName(int64_t target);

/// Raw k-DOP (see internal::KdopRaw) on `target`, relative to `origin` (a
/// point of the set). Sets *maybe_nonfinite when a coordinate may be NaN or
/// infinite (callers then run the exact check).
internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes,
                                 int64_t target, const Vec3& origin, bool* maybe_nonfinite);

/// Exact AABB on `target`; sets *maybe_nonfinite like ComputeKdopRaw.
Aabb ComputeAabb(const PointsView& points, int64_t target, bool* maybe_nonfinite);

}  // namespace bvkit::kernels
