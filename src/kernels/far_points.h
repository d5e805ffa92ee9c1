// The scalar decision both sphere passes share: the reference's test of one
// point, used on every point a vector filter did not clear.
#pragma once

#include <algorithm>
#include <vector>

#include "base/sphere_growth.h"
#include "kernels/sphere_kernels.h"

namespace bvkit::kernels {

/// The reference's outside test for the parallel growth pass's candidates.
inline bool OutsideSquared(const Vec3& p, const Vec3& c, double threshold2) {
  const Vec3 d = p - c;
  return !(d.x * d.x + d.y * d.y + d.z * d.z <= threshold2);
}

/// Accumulates FindFarPoints' result point by point.
class FarPointsCollector {
 public:
  FarPointsCollector(const Vec3& c, double r, double tolerance, size_t keep)
      : c_(c), r_(r), inside2_(internal::CertainlyInsideSquared(r)), far_(r * (1.0 + tolerance)), keep_(keep) {}

  double inside_squared() const { return inside2_; }

  /// The full decision for sequence point k at p.
  void Visit(size_t k, const Vec3& p) {
    const Vec3 d = p - c_;
    if (d.x * d.x + d.y * d.y + d.z * d.z <= inside2_) return;
    const double up = internal::UpperDistance(p, c_);
    if (up <= r_) return;
    out_.max_upper_distance = std::max(out_.max_upper_distance, up);
    if (up > far_) {
      ++out_.violator_count;
      heap_.push_back({up, k});
      std::push_heap(heap_.begin(), heap_.end(), Nearer);
      if (heap_.size() > keep_) {
        std::pop_heap(heap_.begin(), heap_.end(), Nearer);
        heap_.pop_back();
      }
    }
  }

  FarPoints Finish() {
    std::sort(heap_.begin(), heap_.end(), Nearer);
    for (const auto& e : heap_) out_.violators.push_back(e.k), out_.violator_distances.push_back(e.dist);
    return out_;
  }

 private:
  struct Entry {
    double dist;
    size_t k;
  };
  // Heap order: the "smallest" entry (nearest, later on ties) on top, so the
  // kept set is the farthest, earliest ones, independent of visiting order.
  static bool Nearer(const Entry& a, const Entry& b) { return a.dist > b.dist || (a.dist == b.dist && a.k < b.k); }

  Vec3 c_;
  double r_, inside2_, far_;
  size_t keep_;
  std::vector<Entry> heap_;
  FarPoints out_;
};

}  // namespace bvkit::kernels
