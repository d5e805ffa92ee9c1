// Ritter's bounding sphere, the Graphics Gems (1990) variant: the initial
// diameter is the widest of the three pairs of axis-extreme points (x first
// on ties, as in Gems), then one growth pass over all points.
#include "base/sphere_growth.h"
#include "reference/reference.h"

namespace bvkit::internal {

Sphere RitterInitialSphere(const PointsView& points, const KdopRaw& raw) {
  Vec3 best_a, best_b;
  double best_span = -1.0;
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 a = PointAt(points, raw.argmin[axis]);
    const Vec3 b = PointAt(points, raw.argmax[axis]);
    const double span = LengthSquared(b - a);
    if (span > best_span) best_span = span, best_a = a, best_b = b;
  }
  Sphere s;
  s.center = best_a * 0.5 + best_b * 0.5;  // no overflow near the double maximum
  const Vec3 ends[2] = {best_a, best_b};
  s.radius = EnclosingRadius(s.center, ends, 2, 0.0);
  return s;
}

}  // namespace bvkit::internal

namespace bvkit::reference {

Sphere ComputeRitter(const PointsView& points) {
  Sphere s =
      internal::RitterInitialSphere(points, ComputeKdopRaw(points, NormalSet::FixedRef(6), /*want_extremes=*/true));
  internal::GrowthPass(points, s.center, s.radius);
  return s;
}

}  // namespace bvkit::reference
