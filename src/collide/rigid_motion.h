// Rigid motions (rotation R, translation t: x -> R x + t) given by the user
// as a 4x4 matrix or as (R, t), validated once and applied in double.
#pragma once

#include <cstddef>

#include "bvkit/collide.h"
#include "bvkit/vec3.h"

namespace bvkit::internal {

/// R is accepted as a rotation when every entry of R^T R - I is at most this
/// in magnitude (a float32-rounded rotation is off by about 1e-7) and
/// det R > 0 (so det R is within 2e-6 of +1: no reflection).
inline constexpr double kOrthonormalTolerance = 1e-6;

/// The public type (bvkit/collide.h): row-major rotation r, translation t.
using RigidMotion = bvkit::RigidMotion;

/// From row-major R (9 values) and t (3). Throws InputError when an entry is
/// not finite, R is not orthonormal within kOrthonormalTolerance, or det R <= 0.
RigidMotion RigidMotionFromRt(const double r[9], const double t[3]);

/// From a row-major 4x4 homogeneous matrix [R t; 0 0 0 1]; the last row must
/// be exactly 0 0 0 1. Throws InputError as RigidMotionFromRt.
RigidMotion RigidMotionFromMatrix(const double m[16]);

/// R v + t, each coordinate evaluated as ((r0 x + r1 y) + r2 z) + t in
/// double (no FMA contraction: the same bits on every target).
inline Vec3 Apply(const RigidMotion& m, const Vec3& v) {
  return {((m.r[0][0] * v.x + m.r[0][1] * v.y) + m.r[0][2] * v.z) + m.t[0],
          ((m.r[1][0] * v.x + m.r[1][1] * v.y) + m.r[1][2] * v.z) + m.t[1],
          ((m.r[2][0] * v.x + m.r[2][1] * v.y) + m.r[2][2] * v.z) + m.t[2]};
}

/// Apply to n packed xyz points: out[3i..3i+3) = Apply(m, xyz[3i..3i+3)).
void ApplyToPoints(const RigidMotion& m, const double* xyz, size_t n, double* out);

}  // namespace bvkit::internal
