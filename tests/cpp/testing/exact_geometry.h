// Exact geometric oracles in GMP rationals for the collision tests,
// independent of bvkit's predicates: orientation determinants evaluated as
// rationals, and triangle-triangle intersection decided as the feasibility
// of a linear program (a common point as convex combinations of both
// triangles' vertices), not by orientations.
#pragma once

#include "bvkit/vec3.h"

namespace bvkit::testing {

/// Sign of (d - a) . ((b - a) x (c - a)) in rationals.
int RationalOrient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// Sign of (b - a) x (c - a) in rationals.
int RationalOrient2d(double ax, double ay, double bx, double by, double cx, double cy);

/// Whether some l, m >= 0 with sum l = sum m = 1 give sum l_i p_i = sum m_j q_j:
/// the closed triangles (degenerate ones included) share a point. Decided by
/// the basic solutions of that 5 x 6 system (a feasible system has one whose
/// columns form a basis of the column space), solved exactly. About a
/// millisecond a pair.
bool RationalTrianglesIntersect(const Vec3 p[3], const Vec3 q[3]);

}  // namespace bvkit::testing
