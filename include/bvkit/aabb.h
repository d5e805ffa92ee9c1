// Aabb: axis-aligned bounding box.
//
// The empty box is lo = +inf, hi = -inf, so merging needs no special case
// (Embree's convention). Contains() is exact: it compares stored values only.
#pragma once

#include <algorithm>
#include <limits>

#include "bvkit/vec3.h"

namespace bvkit {

struct Aabb {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};

  /// True when no point has been added.
  bool Empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  /// True when p lies in the closed box.
  bool Contains(const Vec3& p) const {
    return lo.x <= p.x && p.x <= hi.x && lo.y <= p.y && p.y <= hi.y && lo.z <= p.z && p.z <= hi.z;
  }
  /// Grows the box to contain p.
  void ExpandBy(const Vec3& p) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  /// Grows the box to contain `other` (exact: min/max do not round).
  void Merge(const Aabb& other) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], other.lo[c]);
      hi[c] = std::max(hi[c], other.hi[c]);
    }
  }
  Aabb Merged(const Aabb& other) const {
    Aabb r = *this;
    r.Merge(other);
    return r;
  }
  Vec3 Extent() const { return hi - lo; }
  Vec3 Center() const { return (lo + hi) * 0.5; }
  bool operator==(const Aabb& o) const { return lo == o.lo && hi == o.hi; }
};

}  // namespace bvkit
