// Exact orientation predicates: the only geometry the triangle-triangle test
// uses, so that its answer is the real-number answer for the stored doubles.
//
// Each predicate returns the sign (-1, 0, +1) of a determinant of coordinate
// differences, exactly. A double-precision filter with a proven error bound
// (predicates.cc, docs/collide.md) settles almost every call; the rest go to
// expansion arithmetic, and, where even expansions could underflow (inputs
// spanning more than about 2^640 in magnitude), to a fixed-point sum.
#pragma once

#include <cstdint>

#include "bvkit/vec3.h"

namespace bvkit::internal {

/// Sign of (d - a) . ((b - a) x (c - a)): +1 when d lies on the side of the
/// plane abc that its normal (b - a) x (c - a) points to, 0 when the four
/// points are coplanar (also when a, b, c are collinear). Finite inputs only.
int Orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Sign of (b - a) x (c - a) in the plane: +1 when a, b, c turn
/// counterclockwise, 0 when collinear. Finite inputs only.
int Orient2d(double ax, double ay, double bx, double by, double cx, double cy);

/// How many calls on this thread the filter could not decide, by the path that
/// decided them (for tests and benchmarks; a plain thread_local counter).
struct PredicateFallbacks {
  uint64_t expansion = 0;    ///< decided by expansion arithmetic
  uint64_t fixed_point = 0;  ///< decided by the fixed-point sum (extreme ranges)
};
PredicateFallbacks& ThreadPredicateFallbacks();

/// The exact paths alone, without the filter (for tests of the filter and of
/// each other): the expansion path answers only where it is exact and returns
/// false otherwise; the fixed-point path always answers.
bool Orient3dExpansion(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int* sign);
bool Orient2dExpansion(double ax, double ay, double bx, double by, double cx, double cy, int* sign);
int Orient3dFixedPoint(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
int Orient2dFixedPoint(double ax, double ay, double bx, double by, double cx, double cy);

}  // namespace bvkit::internal
