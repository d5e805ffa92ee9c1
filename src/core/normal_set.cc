// NormalSet construction: the fixed integer tables, or a caller's directions.
#include <cmath>
#include <string>
#include <vector>

#include "bvkit/errors.h"
#include "bvkit/kdop.h"

namespace bvkit {

NormalSet NormalSet::Build(int k) {
  const FixedNormalSet fixed = FixedSetForK(k);
  NormalSet set;
  set.fixed_k_ = k;
  set.eval_.reserve(fixed.count), set.eval_length_.reserve(fixed.count), set.unit_.reserve(fixed.count);
  for (size_t i = 0; i < fixed.count; ++i) {
    const IntNormal& n = fixed.table[i];
    const Vec3 e(n.x, n.y, n.z);
    const double len = Length(e);  // sqrt of 1..9: correctly rounded
    set.eval_.push_back(e);
    set.eval_length_.push_back(len);
    // In long double, then rounded once: correctly rounded components (a
    // double sqrt and a double division would round twice).
    const long double l = std::sqrt(static_cast<long double>(e.x * e.x + e.y * e.y + e.z * e.z));
    set.unit_.push_back(Vec3(static_cast<double>(e.x / l), static_cast<double>(e.y / l), static_cast<double>(e.z / l)));
  }
  return set;
}

const NormalSet& NormalSet::FixedRef(int k) {
  // Built once (thread-safe static initialisation): the long double
  // arithmetic and the allocations cost more than a small input's pass.
  static const std::vector<NormalSet> sets = [] {
    std::vector<NormalSet> all;
    for (int fixed : kFixedSetKs) all.push_back(Build(fixed));
    return all;
  }();
  for (const NormalSet& set : sets) {
    if (set.fixed_k_ == k) return set;
  }
  throw InputError("k must be one of 6, 14, 18, 26, 98 (got " + std::to_string(k) + ")");
}

NormalSet NormalSet::Fixed(int k) { return FixedRef(k); }

NormalSet NormalSet::Custom(const Vec3* directions, size_t count) {
  if (count == 0) throw InputError("normals is empty: give at least one direction");
  NormalSet set;
  for (size_t i = 0; i < count; ++i) {
    const Vec3& d = directions[i];
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z)) {
      throw InputError("normals[" + std::to_string(i) + "] is not finite");
    }
    // Scale by a power of two first so that the length cannot overflow or underflow.
    const double m = std::fmax(std::fabs(d.x), std::fmax(std::fabs(d.y), std::fabs(d.z)));
    if (m == 0.0) throw InputError("normals[" + std::to_string(i) + "] is the zero vector");
    int e;
    std::frexp(m, &e);
    // Per component: 2^-e alone overflows for subnormal directions.
    const Vec3 scaled(std::ldexp(d.x, -e), std::ldexp(d.y, -e), std::ldexp(d.z, -e));
    const double len = Length(scaled);
    const Vec3 unit(scaled.x / len, scaled.y / len, scaled.z / len);
    set.unit_.push_back(unit);
    set.eval_.push_back(unit);
    set.eval_length_.push_back(1.0);
  }
  return set;
}

}  // namespace bvkit
