// k-DOP passes from a chosen origin, and DiTO's order-free extremal points.
//
// The engine's KdopPass measures from the view's first point, so a permuted
// input rounds its projections differently. Here the origin is a function of
// the point set (0, or its box centre), which makes every projection a
// function of its point alone: the extreme values and the set of rows
// attaining each one are then the same for any order. Which of several tied
// rows the kernels name (the earliest) still depends on the order, so the
// pass runs forwards and backwards: when both name the same row the bound is
// attained once and that point is the answer; otherwise every row attaining
// it lies between the two, and a rescan of those rows (the kernels' exact
// float expression) takes the lexicographically smallest point.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/obb_internal.h"
#include "core/sphere_growth.h"
#include "core/validate.h"
#include "kernels/kdop_kernels.h"
#include "parallel/chunks.h"
#include "parallel/run_chunks.h"
#include "reference/reference.h"
#include "reference/visit.h"

namespace bvkit::internal {
namespace {

/// The view's points in reverse order (sequence position k <-> n - 1 - k).
/// `storage` keeps a reversed index list alive for indexed views.
PointsView Reversed(const PointsView& v, std::vector<int64_t>& storage) {
  const size_t n = v.size();
  if (!v.indexed()) {
    PointsView r = v;
    for (int c = 0; c < 3; ++c) r.base[c] = static_cast<const char*>(v.base[c]) + static_cast<ptrdiff_t>(n - 1) * v.stride;
    r.stride = -v.stride;
    return r;
  }
  storage.resize(n);
  for (size_t k = 0; k < n; ++k) storage[k] = static_cast<int64_t>(v.BufferIndex(n - 1 - k));
  return v.WithIndices(storage.data(), n);
}

bool LexLess(const Vec3& a, const Vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

/// The kernels' projection of q on a fixed set's integer normal e (entries in
/// {0, +-1, +-2}): zero terms skipped, x then y then z, in the input
/// precision T (the reference's ProjectInt, kdop_reference.cc).
template <typename T>
T ProjectFixed(const Vec3& e, T x, T y, T z) {
  const T q[3] = {x, y, z};
  T acc = 0;
  bool first = true;
  for (int c = 0; c < 3; ++c) {
    if (e[c] == 0) continue;
    const T term = e[c] == 1 ? q[c] : e[c] == -1 ? -q[c] : e[c] == 2 ? q[c] + q[c] : -(q[c] + q[c]);
    acc = first ? term : acc + term;
    first = false;
  }
  return acc;
}

/// A bound attained by several rows: `first` and `last` are the earliest and
/// latest (from the forward and backward passes), so every row attaining it
/// lies between them. Returns the lexicographically smallest (x, y, z) among
/// those rows: a choice that depends on the set of points only.
Vec3 SettleTie(const PointsView& points, const Vec3& e, bool axis, double value, const Vec3& origin, size_t first,
               size_t last) {
  Vec3 best = PointAt(points, first);
  reference::Visit(SubView(points, first, last + 1), [&](const auto& p) {
    using T = std::decay_t<decltype(p.Get(0, 0))>;
    const T ox = T(origin.x), oy = T(origin.y), oz = T(origin.z);
    for (size_t k = 0; k < p.size; ++k) {
      const T x = p.Get(k, 0), y = p.Get(k, 1), z = p.Get(k, 2);
      const T f = axis ? ProjectFixed<T>(e, x, y, z) : ProjectFixed<T>(e, T(x - ox), T(y - oy), T(z - oz));
      if (double(f) != value) continue;
      const Vec3 q(x, y, z);
      if (LexLess(q, best)) best = q;
    }
  });
  return best;
}

/// The wide fallback's projections are the reference's, in double on scaled
/// points: rather than mirror them, bound j is settled over all points by
/// the extreme of Dot(e, p - o) in long double (a function of the point
/// alone), the lexicographically smallest on ties. Rare: coordinates near
/// the float or double maximum.
Vec3 SettleOverAll(const PointsView& points, const Vec3& e, bool is_min, const Vec3& origin) {
  long double best_value = 0;
  Vec3 best;
  for (size_t k = 0; k < points.size(); ++k) {
    const Vec3 p = PointAt(points, k);
    long double f = 0;
    for (int c = 0; c < 3; ++c) f += static_cast<long double>(e[c]) * (static_cast<long double>(p[c]) - origin[c]);
    if (is_min) f = -f;
    if (k == 0 || f > best_value || (f == best_value && LexLess(p, best))) best_value = f, best = p;
  }
  return best;
}

}  // namespace

Vec3 CanonicalOrigin(const Aabb& box, ScalarType type) {
  double extent = 0.0, offset = 0.0;
  for (int c = 0; c < 3; ++c) {
    extent = std::max(extent, box.hi[c] - box.lo[c]);
    offset = std::max({offset, std::fabs(box.lo[c]), std::fabs(box.hi[c])});
  }
  if (!(offset > 16 * extent)) return Vec3();  // also when extent overflowed to inf
  Vec3 o;
  for (int c = 0; c < 3; ++c) {
    const double mid = 0.5 * box.lo[c] + 0.5 * box.hi[c];  // inside the box, no overflow
    o[c] = type == ScalarType::kFloat32 ? static_cast<double>(static_cast<float>(mid)) : mid;
  }
  return o;
}

ExtremalPoints FindExtremalPoints(const PointsView& points, int k, const Exec& exec) {
  const NormalSet normals = NormalSet::Fixed(k);
  const size_t m = normals.size(), n = points.size();
  ExtremalPoints out;
  KdopRaw fwd = KdopPassAt(points, normals, true, Vec3(), exec);
  out.box = fwd.in_double ? fwd.exact_box : fwd.box;
  out.origin = CanonicalOrigin(out.box, points.type);
  if (out.origin != Vec3()) fwd = KdopPassAt(points, normals, true, out.origin, exec);
  std::vector<int64_t> storage;
  const KdopRaw bwd = KdopPassAt(Reversed(points, storage), normals, true, out.origin, exec);
  out.points.resize(2 * m);
  for (size_t d = 0; d < m; ++d) {
    const Vec3& e = normals.eval()[d];
    for (int s = 0; s < 2; ++s) {
      const size_t first = s == 0 ? fwd.argmin[d] : fwd.argmax[d];
      const size_t last = n - 1 - (s == 0 ? bwd.argmin[d] : bwd.argmax[d]);
      if (first == last) {
        out.points[2 * d + s] = PointAt(points, first);  // attained once
      } else if (fwd.in_double) {
        out.points[2 * d + s] = SettleOverAll(points, e, s == 0, out.origin);
      } else {
        out.points[2 * d + s] =
            SettleTie(points, e, d < 3, s == 0 ? fwd.min[d] : fwd.max[d], out.origin, first, last);
      }
    }
  }
  return out;
}

}  // namespace bvkit::internal
