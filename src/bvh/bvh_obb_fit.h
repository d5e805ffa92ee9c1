// The small nodes of an OBB tree: a cheap frame choice instead of the single
// OBB function's DiTO search (docs/bvh.md, "Volumes, OBBs").
//
// ComputeObb costs tens of microseconds a call whatever the set's size (the
// DiTO search over the 26-DOP's extremal points, and the final pass's
// set-up), and a tree of leaves of 4 triangles has about as many nodes as
// triangles. Nodes of fewer than kObbSearchCorners corners therefore take the
// smallest of three boxes measured on their corners: along the parent's axes
// (a child of a well-fitted node usually fits its frame), along the principal
// axes of the node's corners, and along the coordinate axes. (The frame of a
// node's largest triangle, tried as a fourth, shrank the leaves' summed
// volume by 0.3 % for 20 % more time.) The slabs are
// bounded outward by the dot product's error bound, so the box contains every
// corner exactly, as every bvkit OBB does.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "bvkit/obb.h"
#include "bvkit/points.h"

namespace bvkit::bvh_internal {

/// Nodes with at least this many corners (3 per triangle, 1 per point) get
/// ComputeObb of their distinct vertices; smaller ones FitSmallObb. Tuning: docs/bvh.md.
inline constexpr size_t kObbSearchCorners = 3 * 256;

/// Coordinates beyond this magnitude (products and sums could overflow) make
/// every node take ComputeObb.
inline constexpr double kObbSmallFitLimit = 0x1p1000;

/// The box of `count` corners (vertex indices into v) along the best of: the
/// principal axes of the corners (covariance about their mean), `parent`'s
/// axes when given, and the coordinate axes; the smallest slab volume wins
/// (the first on ties, in that order), then the axis rule and the frame
/// form of include/bvkit/obb.h. A function of the corners in the given order
/// and of `parent`, nothing else. count >= 1; coordinates finite and below
/// kObbSmallFitLimit.
Obb FitSmallObb(const PointsView& v, const uint32_t* corners, size_t count, const std::array<Vec3, 3>* parent);

}  // namespace bvkit::bvh_internal
