// The exact minimum enclosing sphere of an array of double points.
//
// Welzl's move-to-front recursion with Gaertner's pivoting ("Fast and robust
// smallest enclosing balls", ESA 1999), as in Miniball, hardened: the support
// set is kept affinely independent by a relative tolerance, duplicates and
// degenerate (collinear, coplanar, co-spherical) inputs cannot loop, and the
// pivot loop has a hard iteration bound after which the best sphere found is
// completed by a final enclosing pass.
#pragma once

#include <cstddef>
#include <vector>

#include "bvkit/vec3.h"

namespace bvkit::internal {

struct SolvedSphere {
  Vec3 center;
  double radius = -1.0;         ///< the solver's radius (not yet rounded outward)
  std::vector<size_t> support;  ///< indices into the input array, 1..4 of them
  size_t pivot_rounds = 0;      ///< how many pivot iterations ran (for tests and benches)
};

/// Minimum sphere of points[0..n). n >= 1. Callers translate the points to a
/// local origin first (coordinates relative to a point of the set), which keeps
/// the arithmetic's error relative to the set's size. Expected O(n) time.
SolvedSphere SolveMinimumSphere(const Vec3* points, size_t n);

/// Minimum sphere of points in their own coordinates, of any magnitude up to
/// the double maximum: translated to points[0] in a frame scaled by a power of
/// two so that no difference overflows, solved, and the center mapped back.
/// The center is clamped to the finite range: where the true center lies on
/// the +-DBL_MAX boundary, one ulp of rounding would otherwise make it +-inf.
/// Any finite center is valid, because callers take the radius as a proven
/// enclosing radius about the center returned; `radius` here is the solver's.
SolvedSphere SolveMinimumSphereGlobal(const Vec3* points, size_t n);

}  // namespace bvkit::internal
