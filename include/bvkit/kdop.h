// Kdop: a discrete oriented polytope, the intersection of slabs
//   { x : lo[i] <= Dot(normals[i], x) <= hi[i] }
// along unit normals (the paper's Figure 2, lines 10-14, after scaling).
#pragma once

#include <cstddef>
#include <vector>

#include "bvkit/normal_sets.h"
#include "bvkit/vec3.h"

namespace bvkit {

/// A set of slab directions. Fixed sets (k = 6, 14, 18, 26, 98) keep their
/// integer form for cheap projections; any other set is normalised from the
/// caller's vectors. Construction validates (finite, non-zero).
class NormalSet {
 public:
  /// k in {6, 14, 18, 26, 98}; throws bvkit::InputError otherwise. A copy
  /// of a set built once per process.
  static NormalSet Fixed(int k);
  /// The same set, by reference (valid for the whole program): no copy.
  static const NormalSet& FixedRef(int k);
  /// Any directions; each is normalised. Throws bvkit::InputError on an empty
  /// set, a zero, NaN or infinite vector.
  static NormalSet Custom(const Vec3* directions, size_t count);

  size_t size() const { return unit_.size(); }
  int k() const { return static_cast<int>(2 * unit_.size()); }
  bool is_fixed() const { return fixed_k_ != 0; }
  int fixed_k() const { return fixed_k_; }
  /// Unit normals, as stored in results.
  const std::vector<Vec3>& unit() const { return unit_; }
  /// The vectors projections are computed with: the integer normal of a fixed
  /// set, the unit normal otherwise. unit()[i] ~ eval()[i] / eval_length()[i].
  const std::vector<Vec3>& eval() const { return eval_; }
  const std::vector<double>& eval_length() const { return eval_length_; }

 private:
  static NormalSet Build(int k);
  friend struct PartialAccess;  // restores a custom set from its stored unit normals

  std::vector<Vec3> unit_, eval_;
  std::vector<double> eval_length_;
  int fixed_k_ = 0;
};

struct Kdop {
  std::vector<Vec3> normals;   ///< unit normals, one per slab
  std::vector<double> lo, hi;  ///< signed distances along each normal

  int k() const { return static_cast<int>(2 * normals.size()); }
  /// Whether p satisfies every slab, evaluated in double (the exact check is in
  /// the tests; the stored bounds are rounded outward so that it holds exactly).
  bool Contains(const Vec3& p) const;
  /// Grows the slabs (rounded outward) to contain p.
  void ExpandBy(const Vec3& p);
  /// Slab-wise union with a k-DOP over the same normals (exact). Throws
  /// bvkit::InputError if the normal sets differ.
  void Merge(const Kdop& other);
  Kdop Merged(const Kdop& other) const {
    Kdop r = *this;
    r.Merge(other);
    return r;
  }
  bool operator==(const Kdop& o) const { return normals == o.normals && lo == o.lo && hi == o.hi; }
};

/// A k-DOP plus, per direction, which points realised lo and hi.
struct KdopExtremes {
  Kdop kdop;
  /// Buffer indices of the points with the smallest / largest projection per
  /// direction; ties go to the earliest point in the view's order.
  std::vector<size_t> argmin, argmax;
};

}  // namespace bvkit
