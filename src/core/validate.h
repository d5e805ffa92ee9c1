// Input validation shared by every entry point.
#pragma once

#include "bvkit/compute.h"

namespace bvkit::internal {

/// Throws InputError for: no points, a null pointer, an index out of range,
/// negative threads. Cost O(number of indices).
void ValidateStructure(const PointsView& points, const Options& options);

/// Throws InputError naming the first row with a NaN or infinite coordinate.
/// Cost: one pass. SIMD kernels detect such rows on the fly and call this only
/// when they saw one, to name it.
void ValidateFinite(const PointsView& points);
/// The same for sequence positions [begin, end), rows named as in `points`
/// plus `row_offset` (a chunk's first row in the whole set).
void ValidateFinite(const PointsView& points, size_t begin, size_t end, size_t row_offset = 0);

}  // namespace bvkit::internal
