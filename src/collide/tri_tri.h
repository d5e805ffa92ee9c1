// Exact triangle-triangle intersection of closed triangles in 3D.
#pragma once

#include "bvkit/vec3.h"

namespace bvkit::internal {

/// Whether the closed triangles p and q (as point sets: the convex hulls of
/// their three vertices) share at least one point, decided exactly for the
/// stored doubles: touching at a vertex, along an edge or at a single point
/// counts as intersecting. Degenerate triangles (collinear vertices: a
/// segment, or a point when all three coincide) are their hulls too.
///
/// Non-coplanar pairs follow Guigue and Devillers (2003): each triangle's
/// vertices against the other's plane, then two orientations on the line the
/// planes share; coplanar pairs are decided in a projection onto a coordinate
/// plane by the separating-edge test. Every decision is an exact sign of
/// Orient3d or Orient2d (predicates.h). Finite coordinates only.
bool TrianglesIntersect(const Vec3 p[3], const Vec3 q[3]);

}  // namespace bvkit::internal
