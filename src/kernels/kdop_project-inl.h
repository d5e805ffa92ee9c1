// Per-target and scalar projections of the k-DOP passes: the reference's
// expressions, so that every pass and the resolve of its extremes compute the
// reference's values bit for bit.
#if defined(BVKIT_KDOP_PROJECT_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_KDOP_PROJECT_INL_H_
#undef BVKIT_KDOP_PROJECT_INL_H_
#else
#define BVKIT_KDOP_PROJECT_INL_H_
#endif

#include "bvkit/points.h"
#include "bvkit/vec3.h"
#include "hwy/highway.h"
#include "kernels/stream-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// acc + A * q for A in {+-1, +-2}, as an addition or subtraction: IEEE
/// defines a - b as a + (-b), so this equals the reference's sum exactly.
template <int A, class V>
HWY_INLINE V AddTerm(V acc, V q) {
  static_assert(A == 1 || A == -1 || A == 2 || A == -2);
  if constexpr (A == 1) return hn::Add(acc, q);
  if constexpr (A == -1) return hn::Sub(acc, q);
  if constexpr (A == 2) return hn::Add(acc, hn::Add(q, q));
  if constexpr (A == -2) return hn::Sub(acc, hn::Add(q, q));
}

template <int A, class V>
HWY_INLINE V FirstTerm(V q) {
  static_assert(A == 1 || A == 2, "the tables' first non-zero component is positive");
  if constexpr (A == 1) return q;
  if constexpr (A == 2) return hn::Add(q, q);
}

/// The reference's ProjectInt: zero terms skipped, summed x, y, z.
template <int A, int B, int C, class V>
HWY_INLINE V ProjectInt(V x, V y, V z) {
  if constexpr (A != 0) {
    const V s = FirstTerm<A>(x);
    const V t = [&] {
      if constexpr (B != 0) return AddTerm<B>(s, y);
      else return s;
    }();
    if constexpr (C != 0) return AddTerm<C>(t, z);
    else return t;
  } else if constexpr (B != 0) {
    const V t = FirstTerm<B>(y);
    if constexpr (C != 0) return AddTerm<C>(t, z);
    else return t;
  } else {
    return FirstTerm<C>(z);
  }
}

/// The scalar projection of sequence point k: ((e.x qx + e.y qy) + e.z qz),
/// the custom sets' expression and, since products by 0, +-1 and +-2 are
/// exact, the fixed sets' value too. `e` holds the coefficients in T
/// (Coefficients: converted once per bound, not per point).
template <typename T>
HWY_INLINE T ProjectScalar(const PointsView& v, size_t k, const T (&e)[3], bool axis, T ox, T oy, T oz) {
  const size_t i = v.BufferIndex(k);
  T x = LoadScalar<T>(v.base[0], i, v.stride), y = LoadScalar<T>(v.base[1], i, v.stride),
    z = LoadScalar<T>(v.base[2], i, v.stride);
  if (!axis) x = x - ox, y = y - oy, z = z - oz;
  return (e[0] * x + e[1] * y) + e[2] * z;
}
template <typename T>
struct Coefficients {
  T e[3];
  explicit Coefficients(const Vec3& v) : e{static_cast<T>(v.x), static_cast<T>(v.y), static_cast<T>(v.z)} {}
};

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_KDOP_PROJECT_INL_H_
