// SIMD AABB pass (Google Highway, one source for every target).
//
// Same result as reference::ComputeAabb bit for bit: min and max are exact.
#pragma once

#include <cstdint>

#include "bvkit/aabb.h"
#include "bvkit/points.h"

namespace bvkit::kernels {

/// Exact AABB on `target`. Sets *maybe_nonfinite when a coordinate may be NaN
/// or infinite (callers then run the exact check).
Aabb ComputeAabb(const PointsView& points, int64_t target, bool* maybe_nonfinite);

}  // namespace bvkit::kernels
