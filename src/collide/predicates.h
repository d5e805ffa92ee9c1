// Exact orientation predicates: the only geometry the triangle-triangle test
// uses, so that its answer is the real-number answer for the stored doubles.
//
// Each predicate returns the sign (-1, 0, +1) of a determinant of coordinate
// differences, exactly. A double-precision filter with a proven error bound
// (predicates.cc, docs/collide.md) settles almost every call; the rest go to
// expansion arithmetic, and, where even expansions could underflow (inputs
// spanning more than about 2^640 in magnitude), to a fixed-point sum.
#pragma once

#include <cmath>
#include <cstdint>

#include "bvkit/vec3.h"

namespace bvkit::internal {

/// Orient3d's exact paths (expansion, else fixed point), counted in
/// ThreadPredicateFallbacks: what the filter calls when it cannot decide.
int Orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Orient3d(a, b, c, d) for many d against one plane abc, the plane's minors
/// computed once: the same operations, bound and answers as Orient3d (which
/// is built on it), so the filter decides exactly the same calls.
class Orient3dPlane {
 public:
  Orient3dPlane(const Vec3& a, const Vec3& b, const Vec3& c) : a_(a), b_(b), c_(c) {
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    m_[0] = uy * vz - uz * vy;
    m_[1] = uz * vx - ux * vz;
    m_[2] = ux * vy - uy * vx;
    pm_[0] = std::fabs(uy * vz) + std::fabs(uz * vy);
    pm_[1] = std::fabs(uz * vx) + std::fabs(ux * vz);
    pm_[2] = std::fabs(ux * vy) + std::fabs(uy * vx);
  }

  /// The filter's bound (predicates.cc derives it): 8u (1 + 64u) times the
  /// permanent, plus an underflow term.
  static constexpr double kFactor = 8 * 0x1p-53 * (1 + 64 * 0x1p-53);
  static constexpr double kUnderflowSlack = 0x1p-1070;

  int Sign(const Vec3& d) const {
    const double wx = d.x - a_.x, wy = d.y - a_.y, wz = d.z - a_.z;
    const double det = wx * m_[0] + wy * m_[1] + wz * m_[2];
    const double awx = std::fabs(wx), awy = std::fabs(wy), awz = std::fabs(wz);
    const double permanent = awx * pm_[0] + awy * pm_[1] + awz * pm_[2];
    const double bound = kFactor * permanent + ((awx + awy) + awz + 2.0) * kUnderflowSlack;
    if (det > bound) return 1;
    if (-det > bound) return -1;
    return Orient3dExact(a_, b_, c_, d);
  }

 private:
  Vec3 a_, b_, c_;
  double m_[3], pm_[3];
};

/// Sign of (d - a) . ((b - a) x (c - a)): +1 when d lies on the side of the
/// plane abc that its normal (b - a) x (c - a) points to, 0 when the four
/// points are coplanar (also when a, b, c are collinear). Finite inputs only.
inline int Orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return Orient3dPlane(a, b, c).Sign(d);
}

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
