// Per-target NaN/inf probe of the AABB and k-DOP passes: a vector that
// stays 0 while every value fed to it is finite and turns NaN once one is
// not, so a pass learns whether to run the exact check without a branch per
// point.
#if defined(BVKIT_NONFINITE_PROBE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_NONFINITE_PROBE_INL_H_
#undef BVKIT_NONFINITE_PROBE_INL_H_
#else
#define BVKIT_NONFINITE_PROBE_INL_H_
#endif

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D>
HWY_INLINE hn::Vec<D> NonFiniteProbe(D /*d*/, hn::Vec<D> s) {
  return hn::Sub(s, s);  // 0 for finite s, NaN for NaN or +-inf
}

/// probe + (0 for finite s, NaN for NaN or +-inf): probe stays 0 while every
/// s is finite, and NaN once one is not. One FMA (s * 0 + probe) where FMA is
/// native, else s - s and an add.
template <class D>
HWY_INLINE hn::Vec<D> AddNonFiniteProbe(D d, hn::Vec<D> probe, hn::Vec<D> s) {
#if HWY_NATIVE_FMA
  return hn::MulAdd(s, hn::Zero(d), probe);
#else
  return hn::Add(probe, NonFiniteProbe(d, s));
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_NONFINITE_PROBE_INL_H_
