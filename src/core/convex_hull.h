// A 3-D convex hull for the minimal box (obb_minimal.cc): quickhull in
// double with a relative tolerance, no perturbation (convex_hull.cc).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bvkit/vec3.h"

namespace bvkit::internal {

struct ConvexHull {
  /// 3: a polytope with triangular faces; 2: the points are coplanar (to the
  /// tolerance), 1: collinear, 0: one point (or none); then `faces` is empty.
  int dimension = 0;
  std::vector<Vec3> vertices;                  ///< the hull's vertices (a subset of the input)
  std::vector<std::array<uint32_t, 3>> faces;  ///< counter-clockwise seen from outside
  std::vector<Vec3> normals;                   ///< unit outward normal per face
  /// Points the tolerance could not place without breaking the hull's
  /// topology (skipped; each lies within a few tolerances of the hull).
  size_t skipped = 0;
  /// Whether the run stopped at the `max_vertices` bound (the faces then
  /// bound a polytope inside the hull, not the hull).
  bool truncated = false;
};

/// The hull of `points` (any order; duplicates allowed). Deterministic for a
/// given order; callers sort the points first for a result that does not
/// depend on it. Faces are triangles; a point within `tolerance` relative
/// (to the points' coordinate range) of a face counts as inside. Runs in
/// O(n log n) expected; stops (truncated) when the hull reaches max_vertices
/// vertices or after 64 max_vertices insertions, and never takes more than n.
ConvexHull ComputeConvexHull(const std::vector<Vec3>& points, double tolerance = 1e-12, size_t max_vertices = SIZE_MAX);

}  // namespace bvkit::internal
