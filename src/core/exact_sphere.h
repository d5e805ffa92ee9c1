// The fast exact minimum sphere: a core-set loop seeded by EPOS-26.
#pragma once

#include <cstdint>

#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit::internal {

/// Exact minimum sphere by core sets (measured in docs/measured-facts: 1 to
/// 3 passes on every shared mesh): solve exactly on the 26-DOP's extremal
/// points; while points lie outside by more than 2^-40 relative, add the 16
/// farthest and solve again. The last pass also rounds the radius outward over
/// every point. After kMaxCoreSetRounds it falls back to Welzl over all points,
/// so it always terminates with the right sphere. `target` is a Highway target
/// bit, or 0 for the scalar passes.
MinimumSphere CoreSetMinimumSphere(const PointsView& points, int64_t target);

inline constexpr int kMaxCoreSetRounds = 32;

}  // namespace bvkit::internal
