// Kdop value-type operations.
#include <algorithm>
#include <cmath>

#include "base/rounding.h"
#include "bvkit/errors.h"
#include "bvkit/kdop.h"

namespace bvkit {

bool Kdop::Contains(const Vec3& p) const {
  for (size_t d = 0; d < normals.size(); ++d) {
    const double f = Dot(normals[d], p);
    if (f < lo[d] || f > hi[d]) return false;
  }
  return true;
}

void Kdop::ExpandBy(const Vec3& p) {
  for (size_t d = 0; d < normals.size(); ++d) {
    const Vec3& n = normals[d];
    const double f = Dot(n, p);
    // Three products and two sums: error < 3u (|n.x p.x| + |n.y p.y| + |n.z p.z|).
    const double err =
        4 * internal::kUnitRoundoff * (std::fabs(n.x * p.x) + std::fabs(n.y * p.y) + std::fabs(n.z * p.z));
    lo[d] = std::min(lo[d], internal::PadDown(f - err));
    hi[d] = std::max(hi[d], internal::PadUp(f + err));
  }
}

void Kdop::Merge(const Kdop& other) {
  if (other.normals != normals) throw InputError("cannot merge k-DOPs over different normal sets");
  for (size_t d = 0; d < normals.size(); ++d) {
    lo[d] = std::min(lo[d], other.lo[d]);
    hi[d] = std::max(hi[d], other.hi[d]);
  }
}

}  // namespace bvkit
