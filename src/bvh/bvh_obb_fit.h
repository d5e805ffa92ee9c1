// The small nodes of an OBB tree: a cheap frame choice instead of the single
// OBB function's DiTO search (docs/bvh.md, "Volumes, OBBs").
//
// ComputeObb costs tens of microseconds a call whatever the set's size (the
// DiTO search over the 26-DOP's extremal points, and the final pass's
// set-up), and a tree of leaves of 4 triangles has about as many nodes as
// triangles. Nodes of fewer than kObbSearchCorners corners therefore take the
// smallest of three boxes measured on their corners: along the parent's axes
// (a child of a well-fitted node usually fits its frame), along the principal
// axes of the node's corners, and along the coordinate axes. The principal
// axes come from moments (count, sums, sums of outer products about the
// tree's origin) added up bottom-up, so a node's covariance costs O(1) once
// its children's moments are known. The slabs are bounded outward by the dot
// product's error bound, so the box contains every corner exactly, as every
// bvkit OBB does.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "bvkit/obb.h"
#include "bvkit/points.h"

namespace bvkit::bvh_internal {

/// Nodes with at least this many corners (3 per triangle, 1 per point) get
/// ComputeObb of their distinct vertices; smaller ones FitSmallObb. Tuning: docs/tuning.md.
inline constexpr size_t kObbSearchCorners = 3 * 4096;

/// Coordinates beyond this magnitude (products and sums could overflow) make
/// every node take ComputeObb.
inline constexpr double kObbSmallFitLimit = 0x1p1000;

/// Sums over a set of points of q = (p - origin) * scale (scale a power of
/// two): the count, the sums of q and of q_i q_j (i <= j: xx xy xz yy yz zz).
struct ObbMoments {
  double n = 0.0;
  double s[3] = {0.0, 0.0, 0.0};
  double ss[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  /// A parent's moments: left.Add(right) in that order.
  void Add(const ObbMoments& o) {
    n += o.n;
    for (int i = 0; i < 3; ++i) s[i] += o.s[i];
    for (int i = 0; i < 6; ++i) ss[i] += o.ss[i];
  }
};

/// The power of two that the moments scale by: 2^-e with 2^e >= the largest
/// |p - origin| of the tree's box (so squares and sums cannot overflow).
double ObbMomentScale(const Aabb& box, const Vec3& origin);

/// The moments of count points (SoA coordinates), summed in order.
ObbMoments PointMoments(const double* x, const double* y, const double* z, size_t count, const Vec3& origin,
                        double scale);

/// The principal axes of the moments' covariance (largest eigenvalue first,
/// right-handed, orthonormal to rounding); the identity without spread.
std::array<Vec3, 3> MomentFrame(const ObbMoments& m);

/// The box of `count` points (SoA coordinates: a node's corners in tree
/// order) along the best of: `own` (the node's principal axes), `parent`'s
/// axes when given, and the coordinate axes; the smallest slab volume wins
/// (the first on ties, in that order), then the axis rule and the frame form
/// of include/bvkit/obb.h. count >= 1; coordinates finite and below
/// kObbSmallFitLimit.
Obb FitSmallObb(const double* x, const double* y, const double* z, size_t count, const std::array<Vec3, 3>& own,
                const std::array<Vec3, 3>* parent);

}  // namespace bvkit::bvh_internal
