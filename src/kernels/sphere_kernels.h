// SIMD passes of the sphere algorithms (Google Highway, one source for every
// target): EPOS's and Ritter's growth pass (paper Figure 3) and the
// distance pass of the exact solver's core-set loop.
//
// Both are filters in front of the scalar reference's own decisions: a
// vector test (in the input precision, with a threshold shrunk by a proven
// error bound) clears the points that are certainly inside; every other
// point goes through exactly the scalar code the reference runs. So results
// are bit-identical to the scalar path whatever the width.
#pragma once

#include <cstdint>
#include <vector>

#include "base/kdop_raw.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit::kernels {

/// The growth pass over every point in order, on `target`: the same result as
/// internal::GrowthPass.
/// `boxes` (the lane boxes an extremes pass recorded for exactly these points
/// on `target`, or null): the box blocks its filter clears are not read.
void GrowthPass(const PointsView& points, Vec3& center, double& radius, int64_t target,
                const internal::LaneBoxes* boxes = nullptr);

/// One pass of the exact solver: classifies every point against (center, r).
struct FarPoints {
  /// Up to `keep` points farther than r * (1 + tolerance): sequence positions,
  /// farthest first (ties: earlier first).
  std::vector<size_t> violators;
  std::vector<double> violator_distances;  ///< their UpperDistance, same order
  size_t violator_count = 0;
  /// The largest proven upper bound of |p - center| over points not certainly
  /// within r (0 if none): the radius that makes the sphere contain them all.
  double max_upper_distance = 0.0;
};
/// `boxes` as for GrowthPass.
FarPoints FindFarPoints(const PointsView& points, const Vec3& center, double r, double tolerance, size_t keep,
                        int64_t target, const internal::LaneBoxes* boxes = nullptr);

/// Sequence positions, in order, of the points whose squared distance to
/// `center` (computed in double as the reference does) exceeds `threshold2`:
/// the candidates of a parallel growth pass. `boxes` as for GrowthPass.
std::vector<size_t> CollectOutside(const PointsView& points, const Vec3& center, double threshold2, int64_t target,
                                   const internal::LaneBoxes* boxes = nullptr);
std::vector<size_t> CollectOutsideScalar(const PointsView& points, const Vec3& center, double threshold2);

/// Scalar version of FindFarPoints, with identical results (the oracle for the
/// kernel and the path of the "scalar" target).
FarPoints FindFarPointsScalar(const PointsView& points, const Vec3& center, double r, double tolerance, size_t keep);

}  // namespace bvkit::kernels
