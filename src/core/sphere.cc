// Sphere value-type operations, rounded outward (see base/sphere_growth.h).
#include <algorithm>

#include "base/sphere_growth.h"
#include "bvkit/sphere.h"

namespace bvkit {

void Sphere::ExpandBy(const Vec3& p) { internal::GrowToContain(center, radius, p); }

void Sphere::Merge(const Sphere& other) {
  if (other.Empty()) return;
  if (Empty()) {
    *this = other;
    return;
  }
  const double d = internal::UpperDistance(center, other.center);
  if (d + other.radius <= radius) return;  // other inside this
  if (d + radius <= other.radius) {        // this inside other
    *this = other;
    return;
  }
  const double new_r = (d + radius + other.radius) * 0.5;
  const double t = (new_r - radius) / d;
  const Vec3 c = center + (other.center - center) * t;
  const double r = std::max(internal::PadUp(internal::UpperDistance(c, center) + radius),
                            internal::PadUp(internal::UpperDistance(c, other.center) + other.radius));
  center = c, radius = r;
}

}  // namespace bvkit
