#include "collide/rigid_motion.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "bvkit/errors.h"

namespace bvkit::internal {
namespace {

std::string Format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

RigidMotion RigidMotionFromRt(const double r[9], const double t[3]) {
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(r[i]))
      throw InputError("transform: R[" + std::to_string(i / 3) + "][" + std::to_string(i % 3) + "] is not finite");
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(t[i])) throw InputError("transform: t[" + std::to_string(i) + "] is not finite");
  }
  RigidMotion m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m.r[i][j] = r[3 * i + j];
    m.t[i] = t[i];
  }
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double dot = m.r[0][i] * m.r[0][j] + m.r[1][i] * m.r[1][j] + m.r[2][i] * m.r[2][j];
      worst = std::fmax(worst, std::fabs(dot - (i == j ? 1.0 : 0.0)));
    }
  }
  if (!(worst <= kOrthonormalTolerance)) {
    throw InputError("transform: R is not a rotation: R^T R differs from the identity by " + Format(worst) +
                     " (at most " + Format(kOrthonormalTolerance) + " is accepted)");
  }
  const double det = m.r[0][0] * (m.r[1][1] * m.r[2][2] - m.r[1][2] * m.r[2][1]) -
                     m.r[0][1] * (m.r[1][0] * m.r[2][2] - m.r[1][2] * m.r[2][0]) +
                     m.r[0][2] * (m.r[1][0] * m.r[2][1] - m.r[1][1] * m.r[2][0]);
  if (!(det > 0)) {
    throw InputError("transform: det R = " + Format(det) + " is a reflection; a rigid motion needs det R = +1");
  }
  return m;
}

RigidMotion RigidMotionFromMatrix(const double m[16]) {
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0) {
    throw InputError("transform: the last row of a 4x4 rigid motion must be 0 0 0 1, got " + Format(m[12]) + " " +
                     Format(m[13]) + " " + Format(m[14]) + " " + Format(m[15]));
  }
  const double r[9] = {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]};
  const double t[3] = {m[3], m[7], m[11]};
  return RigidMotionFromRt(r, t);
}

void ApplyToPoints(const RigidMotion& m, const double* xyz, size_t n, double* out) {
  for (size_t i = 0; i < n; ++i) {
    const Vec3 v = Apply(m, Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
    out[3 * i] = v.x;
    out[3 * i + 1] = v.y;
    out[3 * i + 2] = v.z;
  }
}

}  // namespace bvkit::internal

namespace bvkit {

RigidMotion RigidMotion::FromMatrix(const double m[16]) { return internal::RigidMotionFromMatrix(m); }
RigidMotion RigidMotion::FromRt(const double r[9], const double t[3]) { return internal::RigidMotionFromRt(r, t); }

}  // namespace bvkit
