// Obb: an oriented bounding box, and the functions that build one.
//
// The box is stored two ways that describe the same guarantee:
//   slabs:  lo[i] <= Dot(axes[i], p) <= hi[i]            (i = 0, 1, 2)
//   frame:  p = center + sum_i t_i axes[i], |t_i| <= half_extents[i]
// with the stored double axes. Both contain every input point exactly (as
// real numbers). The axes are unit and orthogonal only up to rounding (about
// 1e-16); half_extents are padded by a proven bound for that, so the frame
// form holds exactly even though the stored axes are not exactly orthonormal
// (docs/obb.md, "Containment").
//
// Axis rule (stable across vertex orders and frames): axes sorted by
// decreasing extent (hi - lo); axes[0] and axes[1] signed so that their
// largest-magnitude component is positive (the first such component on a
// tie); axes[2] signed so that (axes[0], axes[1], axes[2]) is right-handed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "bvkit/compute.h"
#include "bvkit/vec3.h"

namespace bvkit {

struct Obb {
  Vec3 center;
  std::array<Vec3, 3> axes{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};  ///< rows, right-handed
  Vec3 half_extents{-1, -1, -1};                                          ///< negative: empty
  std::array<double, 3> lo{}, hi{};                                       ///< the slab form along the same axes

  bool Empty() const { return half_extents.x < 0.0; }
  /// 8 h0 h1 h2, in double (rounded to nearest).
  double Volume() const { return 8.0 * half_extents.x * half_extents.y * half_extents.z; }
  /// Whether p satisfies the slabs, evaluated in double (points within a few
  /// ulps of a face may be misjudged; the exact check lives in the tests).
  bool Contains(const Vec3& p) const;
  /// Corner j = center + sum_i s_i half_extents[i] axes[i] with s_i = +1 when
  /// bit i of j is set, else -1; evaluated in double (rounded to nearest).
  std::array<Vec3, 8> Corners() const;
  bool operator==(const Obb& o) const {
    return center == o.center && axes == o.axes && half_extents == o.half_extents && lo == o.lo && hi == o.hi;
  }
};

enum class ObbMethod { kDito14, kDito26, kPca, kAabb, kMinimal };

/// Parses "dito14", "dito26", "pca", "aabb", "minimal"; throws InputError.
ObbMethod ParseObbMethod(const std::string& name);
const char* ObbMethodName(ObbMethod method);

/// An oriented bounding box of the points.
///
/// kDito14 / kDito26: DiTO (Larsson and Kallberg, "Fast Computation of
/// Tight-Fitting Oriented Bounding Boxes", 2011) on the extremal points of
/// the 14- or 26-DOP: the candidate frames of the ditetrahedron they span,
/// scored by surface area on the extremal points, and a rotating-calipers
/// refinement about the best candidates' axes (the two best refined frames
/// and the axis-aligned one measured on all points in the one final pass,
/// the smallest volume kept: never larger than the AABB). kPca: the
/// eigenvectors of the points' covariance (as DirectXMath and Open3D), for
/// comparison. kAabb: the axis-aligned box (identity axes, exact slabs).
/// kMinimal: the smallest box over the convex hull's face directions (a
/// face flush, the minimum-area rectangle across), refined by a descent
/// over rotations about the frame's axes: never larger than the face-flush
/// optimum (trimesh's and Open3D's minimal boxes), near the true minimum
/// (docs/obb.md); O(n log n) for the sort and hull plus O(F^2) for F hull
/// faces, serial; hulls past 8192 vertices are searched on a grid-snapped
/// copy (near-minimal then).
///
/// Cost: DiTO O(n k) (one k-DOP pass that also records block boxes, a scan
/// of the few blocks holding extremes, which makes ties order-free, and the
/// final pass over 6 axes, skipping blocks that cannot widen it); PCA O(n)
/// (a covariance pass in double plus the final pass); AABB O(n).
/// Guarantees: exact containment (see above); the same bits for every target
/// and thread count; the same box for any order of the points (DiTO and
/// AABB; PCA's covariance sums depend on the order in the last bits).
/// Degenerate input (one point, duplicates, collinear, coplanar) gives a
/// valid box with zero half-extents (up to the ~1e-16 relative padding)
/// where the points have no extent. docs/obb.md has the details.
[[nodiscard]] Obb ComputeObb(const PointsView& points, ObbMethod method = ObbMethod::kDito26,
                             const Options& options = {});

/// Boxes of m objects (the batch rules of bvkit/batch.h): centers m x 3,
/// axes m x 9 (row-major 3 x 3 per object), half_extents m x 3. Row i equals
/// ComputeObb on object i bit for bit. Empty objects: center 0, identity
/// axes, half-extents -1.
void ComputeObbBatch(const PointsView& points, const int64_t* offsets, size_t m, ObbMethod method, double* centers,
                     double* axes, double* half_extents, const Options& options = {});

}  // namespace bvkit
