// The one merge of raw k-DOP bounds, shared by the thread engine's chunks and
// KdopPartial: exact, associative and commutative.
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>

#include "bvkit/vec3.h"

namespace bvkit::internal {

/// One side's bounds: per direction min / max, and optionally (extremes) the
/// positions attaining them, in the whole set, and those points. The merged
/// side is BoundsRef, the side merged in ConstBoundsRef.
template <bool kConst>
struct BoundsRefOf {
  template <class T>
  using Ptr = std::conditional_t<kConst, const T*, T*>;
  Ptr<double> min;
  Ptr<double> max;
  Ptr<size_t> argmin = nullptr;  ///< null without extremes
  Ptr<size_t> argmax = nullptr;
  Ptr<Vec3> min_points = nullptr;  ///< null when the points are not kept
  Ptr<Vec3> max_points = nullptr;
};
using BoundsRef = BoundsRefOf<false>;
using ConstBoundsRef = BoundsRefOf<true>;

/// Whether `candidate` replaces `current` as a lower bound: smaller, or equal
/// and first in a total order (the lower position; without positions, -0
/// before +0), so the outcome never depends on which side is which.
inline bool TakesLower(double candidate, double current, const size_t* cand_pos, const size_t* cur_pos) {
  if (candidate != current) return candidate < current;
  if (cand_pos != nullptr) return *cand_pos < *cur_pos;
  return std::signbit(candidate) && !std::signbit(current);
}
inline bool TakesUpper(double candidate, double current, const size_t* cand_pos, const size_t* cur_pos) {
  if (candidate != current) return candidate > current;
  if (cand_pos != nullptr) return *cand_pos < *cur_pos;
  return !std::signbit(candidate) && std::signbit(current);
}

/// Folds `part` into `acc` over `directions` directions.
inline void MergeBounds(const BoundsRef& acc, const ConstBoundsRef& part, size_t directions) {
  for (size_t d = 0; d < directions; ++d) {
    const size_t* pa = acc.argmin ? acc.argmin + d : nullptr;
    const size_t* pp = part.argmin ? part.argmin + d : nullptr;
    if (TakesLower(part.min[d], acc.min[d], pp, pa)) {
      acc.min[d] = part.min[d];
      if (acc.argmin) acc.argmin[d] = part.argmin[d];
      if (acc.min_points) acc.min_points[d] = part.min_points[d];
    }
    const size_t* qa = acc.argmax ? acc.argmax + d : nullptr;
    const size_t* qp = part.argmax ? part.argmax + d : nullptr;
    if (TakesUpper(part.max[d], acc.max[d], qp, qa)) {
      acc.max[d] = part.max[d];
      if (acc.argmax) acc.argmax[d] = part.argmax[d];
      if (acc.max_points) acc.max_points[d] = part.max_points[d];
    }
  }
}

}  // namespace bvkit::internal
