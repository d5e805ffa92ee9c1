// Batches: many objects in one call (a BVH builder's nodes, a frame's meshes).
//
// Object i is the view's points at sequence positions [offsets[i],
// offsets[i+1]) — with an index list in the view, that is
// points[indices[offsets[i]:offsets[i+1]]]. offsets has m + 1 entries,
// non-decreasing, within [0, points.size()], ending at points.size().
// Results go to caller-owned arrays (row i for object i) and equal, bit for
// bit, calling the single-object function on each object. Objects run in
// parallel on oneTBB (work stealing across objects, and inside large ones).
// An empty object gets the empty volume: Aabb/Kdop lo = +inf, hi = -inf;
// sphere center 0, radius -1.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bvkit/compute.h"

namespace bvkit {

/// lo, hi: m x 3 doubles each. Cost O(total points).
void ComputeAabbBatch(const PointsView& points, const int64_t* offsets, size_t m, double* lo, double* hi,
                      const Options& options = {});

/// lo, hi: m x normals.size() doubles each (signed distances along the unit
/// normals). Cost O(total points x k).
void ComputeKdopBatch(const PointsView& points, const int64_t* offsets, size_t m, const NormalSet& normals, double* lo,
                      double* hi, const Options& options = {});

/// centers: m x 3, radii: m. Cost O(total points) (expected, for kExact).
void ComputeSphereBatch(const PointsView& points, const int64_t* offsets, size_t m, SphereMethod method,
                        double* centers, double* radii, const Options& options = {});

}  // namespace bvkit
