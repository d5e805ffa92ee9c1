// The passes every algorithm is made of, on a chosen target and thread count.
//
// Each pass gives the same result, bit for bit, for every target (scalar
// reference or SIMD) and every thread count: chunk results merge exactly.
#pragma once

#include <vector>

#include "base/kdop_raw.h"
#include "bvkit/aabb.h"
#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "core/target_select.h"
#include "kernels/sphere_kernels.h"

namespace bvkit::internal {

struct Exec {
  ResolvedTarget target;
  int threads = 0;  ///< Options::threads
};

/// Raw k-DOP relative to the view's first point. Non-finite input throws.
KdopRaw KdopPass(const PointsView& points, const NormalSet& normals, bool extremes, const Exec& exec);
/// The same relative to `origin`, which must be representable in the input
/// precision (0, or a value rounded to it). The oriented boxes pass an origin
/// that does not depend on the order of the points: then every projection is
/// a function of its point alone, and so are the raw extremes.
KdopRaw KdopPassAt(const PointsView& points, const NormalSet& normals, bool extremes, const Vec3& origin,
                   const Exec& exec);

/// KdopPassAt without the wide redo: the partials (bvkit/partial.h) decide
/// on the merged box whether every chunk must be made again wide.
KdopRaw KdopPassNarrow(const PointsView& points, const NormalSet& normals, bool extremes, const Vec3& origin,
                       const Exec& exec);

/// Exact AABB. Non-finite input throws.
Aabb AabbPass(const PointsView& points, const Exec& exec);

/// Ritter's / EPOS's growth pass over all points in order. With several
/// threads: the points outside the initial sphere (by a margin) are collected
/// in parallel, in order, and the same sequential updates run over them; every
/// point left out is inside every later sphere, so the result is identical.
/// `boxes`: the lane boxes of the extremes pass over the same points
/// (KdopRaw::lane_boxes, possibly empty), so that the blocks the filter
/// clears are not read, on one thread or several.
void GrowthPassExec(const PointsView& points, Vec3& center, double& radius, const Exec& exec,
                    const std::vector<LaneBoxes>& boxes = {});

/// One distance pass of the exact solver (kernels::FindFarPoints), merged
/// over chunks in a fixed order.
kernels::FarPoints FarPointsPass(const PointsView& points, const Vec3& center, double r, double tolerance, size_t keep,
                                 const Exec& exec, const std::vector<LaneBoxes>& boxes = {});

}  // namespace bvkit::internal
