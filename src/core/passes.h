// One pass of an algorithm over one chunk of a larger point set, for
// schedulers outside this library (bvkit.dask): each function is the engine's
// own per-chunk arithmetic, single-threaded, and the caller merges the chunk
// results the way the engine merges its own chunks. So a chunked run gives
// the in-memory result bit for bit (docs/distributed.md).
#pragma once

#include <cstddef>
#include <vector>

#include "base/kdop_raw.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"
#include "core/exact_sphere.h"
#include "core/target_select.h"
#include "kernels/sphere_kernels.h"

namespace bvkit::internal {

/// Raw k-DOP of `chunk` relative to `origin` (the whole set's first point),
/// on `target`: what KdopPass computes for one of its chunks. Sets
/// *maybe_nonfinite when a coordinate may be NaN or infinite (the scalar
/// target checks exactly). Cost O(n k).
KdopRaw ChunkKdopRaw(const PointsView& chunk, const NormalSet& normals, bool extremes, const Vec3& origin,
                     const ResolvedTarget& target, bool* maybe_nonfinite);

/// The wide redo of KdopPass (NeedsWidePass) for one chunk: in double, with
/// the scale exponent the engine uses for the input type. Cost O(n k), scalar.
KdopRaw ChunkKdopRawWide(const PointsView& chunk, const NormalSet& normals, bool extremes, const Vec3& origin);

/// Exact box of `chunk` on `target` (not canonicalised: the caller adds +0.0
/// after merging, as AabbPass does). Sets *maybe_nonfinite like ChunkKdopRaw.
Aabb ChunkAabb(const PointsView& chunk, const ResolvedTarget& target, bool* maybe_nonfinite);

/// EPOS's initial sphere from the distinct extremal points, given in
/// increasing order of their positions in the whole set (EposInitialSphere).
Sphere EposInitialFromPoints(const PointsView& extremal);
/// Ritter's initial sphere from the six axis-extreme points, ordered
/// argmin x, y, z then argmax x, y, z (RitterInitialSphere).
Sphere RitterInitialFromPoints(const PointsView& six);

/// Positions in `chunk`, in order, of the points a parallel growth pass from
/// the initial sphere (center, radius) must still visit: GrowthPassExec's
/// collection with its margin. Every point left out is inside every later
/// sphere, so the growth pass over the collected points of all chunks, in
/// order, is the whole growth pass. Cost O(n).
std::vector<size_t> ChunkGrowthCandidates(const PointsView& chunk, const Vec3& center, double radius,
                                          const ResolvedTarget& target);

/// The growth pass (GrowthPass) over `points` in order, updating the sphere.
void GrowthOver(const PointsView& points, Vec3& center, double& radius, const ResolvedTarget& target);

/// The exact sphere of one core-set round's candidates, given in increasing
/// order of their positions: CoreSetMinimumSphere's own solve
/// (SolveCandidates in core/exact_sphere.h).
CandidateSphere SolveCandidates(const PointsView& candidates);

/// FarPointsPass for one chunk (positions relative to the chunk). O(n).
kernels::FarPoints ChunkFarPoints(const PointsView& chunk, const Vec3& center, double r, double tolerance, size_t keep,
                                  const ResolvedTarget& target);

}  // namespace bvkit::internal
