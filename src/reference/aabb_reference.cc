// AABB, the paper's FindAABB "Seq": one branchless min/max pass.
#include <algorithm>

#include "base/visit.h"
#include "reference/reference.h"

namespace bvkit::reference {

Aabb ComputeAabb(const PointsView& points) {
  return Visit(points, [](const auto& p) {
    using T = std::decay_t<decltype(p.Get(0, 0))>;
    T lo[3], hi[3];
    for (int c = 0; c < 3; ++c) lo[c] = hi[c] = p.Get(0, c);
    for (size_t k = 1; k < p.size; ++k) {
      for (int c = 0; c < 3; ++c) {
        const T x = p.Get(k, c);
        lo[c] = std::min(lo[c], x);
        hi[c] = std::max(hi[c], x);
      }
    }
    Aabb box;
    box.lo = {double(lo[0]), double(lo[1]), double(lo[2])};
    box.hi = {double(hi[0]), double(hi[1]), double(hi[2])};
    return box;
  });
}

}  // namespace bvkit::reference
