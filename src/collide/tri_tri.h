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

/// A triangle's plane, computed once for many tests: the normal
/// (t1 - t0) x (t2 - t0) as Orient3dPlane computes it, and the sum of the
/// magnitudes of its six products (what the filter's permanent is made of).
struct TrianglePlane {
  double m[3];
  double pm_sum;
};
TrianglePlane MakeTrianglePlane(const Vec3 t[3]);

/// TrianglesIntersect(p, q), the same answer, with both planes precomputed
/// and one filter bound per direction instead of one per vertex: `extent`
/// must be at least every |coordinate difference| between two of the six
/// vertices (the largest side of their common box; docs/collide.md derives
/// the bound). Where that bound cannot decide a sign, Orient3d does.
bool TrianglesIntersect(const Vec3 p[3], const TrianglePlane& pp, const Vec3 q[3], const TrianglePlane& pq,
                        double extent);

}  // namespace bvkit::internal
