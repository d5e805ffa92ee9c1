// Sphere: center and radius, closed ball.
#pragma once

#include <cstddef>
#include <vector>

#include "bvkit/vec3.h"

namespace bvkit {

struct Sphere {
  Vec3 center;
  double radius = -1.0;  ///< negative: empty

  bool Empty() const { return radius < 0.0; }
  /// Whether p lies in the ball, evaluated in double. It may misjudge points
  /// within a few ulps of the surface; the exact check lives in the tests.
  bool Contains(const Vec3& p) const { return LengthSquared(p - center) <= radius * radius; }
  /// Grows the ball, keeping it a superset of the old ball, to contain p.
  void ExpandBy(const Vec3& p);
  /// Smallest ball (up to outward rounding) containing this ball and `other`.
  void Merge(const Sphere& other);
  Sphere Merged(const Sphere& other) const {
    Sphere r = *this;
    r.Merge(other);
    return r;
  }
  bool operator==(const Sphere& o) const { return center == o.center && radius == o.radius; }
};

/// The exact minimum enclosing sphere, with the points that determine it.
struct MinimumSphere {
  Sphere sphere;
  /// Buffer indices (as KdopExtremes' argmin: with an index list, the listed
  /// point indices) of 1 to 4 support points that lie on the sphere and whose
  /// convex hull contains the center.
  std::vector<size_t> support;
};

}  // namespace bvkit
