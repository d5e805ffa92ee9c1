// k-DOP, the paper's FindKDOP "Seq" (Figure 2 without SIMD), with extremal
// point indices for EPOS (Section 3). Fixed sets use the {0, +-1, +-2}
// shortcut unrolled at compile time; any other set uses three products.
//
// Every projection is evaluated as fl(fl(a*x + b*y) + c*z) (for the fixed
// sets, the same value with the zero terms skipped and products by +-1, +-2
// replaced by the exact sign changes and additions they equal). SIMD kernels
// evaluate the same expression, which is what makes them bit-identical.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "base/sphere_growth.h"
#include "base/visit.h"
#include "reference/reference.h"

namespace bvkit::reference {
namespace {

using internal::KdopRaw;

template <int A, typename T>
inline T Scaled(T q) {
  static_assert(A == 1 || A == -1 || A == 2 || A == -2);
  if constexpr (A == 1) return q;
  if constexpr (A == -1) return -q;
  if constexpr (A == 2) return q + q;
  return -(q + q);
}

/// Dot((A, B, C), (x, y, z)) with zero terms skipped, summed x then y then z.
template <int A, int B, int C, typename T>
inline T ProjectInt(T x, T y, T z) {
  static_assert(A != 0 || B != 0 || C != 0);
  if constexpr (A != 0 && B != 0 && C != 0) return (Scaled<A>(x) + Scaled<B>(y)) + Scaled<C>(z);
  if constexpr (A != 0 && B != 0 && C == 0) return Scaled<A>(x) + Scaled<B>(y);
  if constexpr (A != 0 && B == 0 && C != 0) return Scaled<A>(x) + Scaled<C>(z);
  if constexpr (A == 0 && B != 0 && C != 0) return Scaled<B>(y) + Scaled<C>(z);
  if constexpr (A != 0 && B == 0 && C == 0) return Scaled<A>(x);
  if constexpr (A == 0 && B != 0 && C == 0) return Scaled<B>(y);
  if constexpr (A == 0 && B == 0 && C != 0) return Scaled<C>(z);
}

#define BVKIT_ALWAYS_INLINE inline __attribute__((always_inline))

// Strict comparisons keep the earliest point on ties.
template <bool kExtremes, typename T>
BVKIT_ALWAYS_INLINE void Update(T f, size_t k, T& mn, T& mx, size_t& amin, size_t& amax) {
  if constexpr (kExtremes) {
    if (f < mn) mn = f, amin = k;
    if (f > mx) mx = f, amax = k;
  } else {
    mn = std::min(mn, f);
    mx = std::max(mx, f);
  }
}

template <typename T>
struct Extents {
  std::vector<T> mn, mx;
  std::vector<size_t> amin, amax;
  explicit Extents(size_t m, bool extremes)
      : mn(m, std::numeric_limits<T>::infinity()), mx(m, -std::numeric_limits<T>::infinity()) {
    if (extremes) amin.assign(m, 0), amax.assign(m, 0);
  }
  inline void Update(size_t d, T f, size_t k, bool extremes) {
    size_t unused = 0;
    if (extremes) return reference::Update<true>(f, k, mn[d], mx[d], amin[d], amax[d]);
    reference::Update<false>(f, k, mn[d], mx[d], unused, unused);
  }
};

template <typename T>
KdopRaw ToRaw(Extents<T>& e, const Aabb& box, const Vec3& origin) {
  KdopRaw raw;
  raw.min.assign(e.mn.begin(), e.mn.end());
  raw.max.assign(e.mx.begin(), e.mx.end());
  raw.argmin = std::move(e.amin);
  raw.argmax = std::move(e.amax);
  raw.box = box;
  raw.origin = origin;
  return raw;
}

template <const IntNormal* kTable, size_t kCount, bool kExtremes, typename P, size_t... D>
KdopRaw FixedKdop(const P& p, const Vec3& origin, std::index_sequence<D...>) {
  using T = std::decay_t<decltype(p.Get(0, 0))>;
  const T ox = T(origin.x), oy = T(origin.y), oz = T(origin.z);
  // Local arrays, fully unrolled below: the compiler keeps them in registers.
  T mn[kCount], mx[kCount];
  size_t amin[kCount] = {}, amax[kCount] = {};
  for (size_t d = 0; d < kCount; ++d) mn[d] = std::numeric_limits<T>::infinity(), mx[d] = -mn[d];
  for (size_t k = 0; k < p.size; ++k) {
    const T x = p.Get(k, 0), y = p.Get(k, 1), z = p.Get(k, 2);
    const T qx = x - ox, qy = y - oy, qz = z - oz;
    // Directions 0..2 are the axes (raw coordinates); the rest use q.
    (Update<kExtremes>(D < 3 ? ProjectInt<kTable[D].x, kTable[D].y, kTable[D].z>(x, y, z)
                             : ProjectInt<kTable[D].x, kTable[D].y, kTable[D].z>(qx, qy, qz),
                       k, mn[D], mx[D], amin[D], amax[D]),
     ...);
  }
  Extents<T> e(kCount, kExtremes);
  for (size_t d = 0; d < kCount; ++d) {
    e.mn[d] = mn[d], e.mx[d] = mx[d];
    if (kExtremes) e.amin[d] = amin[d], e.amax[d] = amax[d];
  }
  Aabb box;
  box.lo = {double(mn[0]), double(mn[1]), double(mn[2])};
  box.hi = {double(mx[0]), double(mx[1]), double(mx[2])};
  return ToRaw(e, box, Vec3(ox, oy, oz));
}

template <bool kExtremes, typename P>
KdopRaw FixedKdopForK(const P& p, int k, const Vec3& o) {
  switch (k) {
    case 6: return FixedKdop<kNormals98, 3, kExtremes>(p, o, std::make_index_sequence<3>());
    case 14: return FixedKdop<kNormals98, 7, kExtremes>(p, o, std::make_index_sequence<7>());
    case 18: return FixedKdop<kNormals18, 9, kExtremes>(p, o, std::make_index_sequence<9>());
    case 26: return FixedKdop<kNormals98, 13, kExtremes>(p, o, std::make_index_sequence<13>());
    default: return FixedKdop<kNormals98, 49, kExtremes>(p, o, std::make_index_sequence<49>());
  }
}

template <typename P>
KdopRaw CustomKdop(const P& p, const NormalSet& normals, bool extremes, const Vec3& origin) {
  using T = std::decay_t<decltype(p.Get(0, 0))>;
  const size_t m = normals.size();
  std::vector<T> a(m), b(m), c(m);
  std::vector<char> axis(m);
  for (size_t d = 0; d < m; ++d) {
    const Vec3& n = normals.eval()[d];
    a[d] = T(n.x), b[d] = T(n.y), c[d] = T(n.z);
    axis[d] = internal::IsAxis(n);
  }
  const T ox = T(origin.x), oy = T(origin.y), oz = T(origin.z);
  Extents<T> e(m, extremes);
  T lo[3] = {p.Get(0, 0), p.Get(0, 1), p.Get(0, 2)}, hi[3] = {lo[0], lo[1], lo[2]};
  for (size_t k = 0; k < p.size; ++k) {
    const T x = p.Get(k, 0), y = p.Get(k, 1), z = p.Get(k, 2);
    lo[0] = std::min(lo[0], x), hi[0] = std::max(hi[0], x);
    lo[1] = std::min(lo[1], y), hi[1] = std::max(hi[1], y);
    lo[2] = std::min(lo[2], z), hi[2] = std::max(hi[2], z);
    const T qx = x - ox, qy = y - oy, qz = z - oz;
    for (size_t d = 0; d < m; ++d) {
      const T f = axis[d] ? (a[d] * x + b[d] * y) + c[d] * z : (a[d] * qx + b[d] * qy) + c[d] * qz;
      e.Update(d, f, k, extremes);
    }
  }
  Aabb box;
  box.lo = {double(lo[0]), double(lo[1]), double(lo[2])};
  box.hi = {double(hi[0]), double(hi[1]), double(hi[2])};
  return ToRaw(e, box, Vec3(ox, oy, oz));
}

}  // namespace

internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes,
                                 const Vec3& origin) {
  return Visit(points, [&](const auto& p) {
    if (!normals.is_fixed()) return CustomKdop(p, normals, want_extremes, origin);
    return want_extremes ? FixedKdopForK<true>(p, normals.fixed_k(), origin)
                         : FixedKdopForK<false>(p, normals.fixed_k(), origin);
  });
}

namespace {

/// A view's points read as stored and widened to double.
template <typename P>
struct Widened {
  P p;
  size_t size;
  int scale_exp;
  double Get(size_t k, int c) const { return std::ldexp(static_cast<double>(p.Get(k, c)), -scale_exp); }
  size_t BufferIndex(size_t k) const { return p.BufferIndex(k); }
};

}  // namespace

internal::KdopRaw ComputeKdopRawWide(const PointsView& points, const NormalSet& normals, bool want_extremes,
                                     const Vec3& origin, int scale_exp) {
  const Vec3 o(std::ldexp(origin.x, -scale_exp), std::ldexp(origin.y, -scale_exp), std::ldexp(origin.z, -scale_exp));
  internal::KdopRaw raw = Visit(points, [&](const auto& typed) {
    const Widened<std::decay_t<decltype(typed)>> p{typed, typed.size, scale_exp};
    if (!normals.is_fixed()) return CustomKdop(p, normals, want_extremes, o);
    return want_extremes ? FixedKdopForK<true>(p, normals.fixed_k(), o) : FixedKdopForK<false>(p, normals.fixed_k(), o);
  });
  raw.in_double = true;
  raw.scale_exp = scale_exp;
  return raw;
}

internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes) {
  return ComputeKdopRaw(points, normals, want_extremes, internal::PointAt(points, 0));
}

}  // namespace bvkit::reference
