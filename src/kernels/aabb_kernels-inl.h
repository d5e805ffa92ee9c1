// Per-target AABB pass; included once per target by aabb_kernels.cc. See
// aabb_kernels.h for the contract.
#if defined(BVKIT_AABB_KERNELS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_AABB_KERNELS_INL_H_
#undef BVKIT_AABB_KERNELS_INL_H_
#else
#define BVKIT_AABB_KERNELS_INL_H_
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "bvkit/aabb.h"
#include "bvkit/points.h"
#include "hwy/highway.h"
#include "kernels/nonfinite_probe-inl.h"
#include "kernels/stream-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// AABB: the 6-DOP pass without a local origin.
template <class D>
struct AabbSink {
  using V = hn::Vec<D>;
  V lo[3], hi[3], probe;
  HWY_INLINE void Add(D d, V x, V y, V z, size_t) {
    lo[0] = hn::Min(lo[0], x), hi[0] = hn::Max(hi[0], x);
    lo[1] = hn::Min(lo[1], y), hi[1] = hn::Max(hi[1], y);
    lo[2] = hn::Min(lo[2], z), hi[2] = hn::Max(hi[2], z);
    probe = AddNonFiniteProbe(d, probe, hn::Add(hn::Add(x, y), z));
  }
};

/// Packed xyz without deinterleaving: min/max of the raw loads. Lane l of the
/// j-th load of a triple holds coordinate (j * N + l) % 3 of some point, for
/// every triple, so the per-lane bounds sort into x, y, z at the end. Exact,
/// like every min/max.
///
/// The loop is bound by its vector operations, so the NaN/inf probe is the
/// cheapest exact one per target. With native FMA, one x * 0 + probe per load
/// (0 for finite x, NaN for NaN or +-inf, and NaN stays): the FMA pipes are
/// idle here, and the probe's three chains hide the FMA's latency (faster
/// than the sum probe: docs/tuning.md). Without (SSE4, where MulAdd is two
/// operations): s - s of the sum s = a + b + c, gathered with a bitwise Or
/// (+0 has no bits set, NaN keeps its exponent).
template <class D>
void PackedAabb(D d, const hn::TFromD<D>* p, size_t vectors, hn::TFromD<D>* lo, hn::TFromD<D>* hi, bool* bad) {
  using T = hn::TFromD<D>;
  const size_t N = hn::Lanes(d);
  auto lo0 = hn::Set(d, std::numeric_limits<T>::infinity()), lo1 = lo0, lo2 = lo0;
  auto hi0 = hn::Set(d, -std::numeric_limits<T>::infinity()), hi1 = hi0, hi2 = hi0;
  const auto zero = hn::Zero(d);
  auto probe0 = zero, probe1 = zero, probe2 = zero;
  // No software prefetch: the hardware prefetcher keeps up with this light
  // loop, and the three prefetches a step cost load slots (docs/tuning.md).
  for (size_t j = 0; j < vectors; ++j, p += 3 * N) {
    auto a = hn::LoadU(d, p), b = hn::LoadU(d, p + N), c = hn::LoadU(d, p + 2 * N);
    KeepInRegister(a), KeepInRegister(b), KeepInRegister(c);
    lo0 = hn::Min(lo0, a), hi0 = hn::Max(hi0, a);
    lo1 = hn::Min(lo1, b), hi1 = hn::Max(hi1, b);
    lo2 = hn::Min(lo2, c), hi2 = hn::Max(hi2, c);
#if HWY_NATIVE_FMA
    probe0 = AddNonFiniteProbe(d, probe0, a);
    probe1 = AddNonFiniteProbe(d, probe1, b);
    probe2 = AddNonFiniteProbe(d, probe2, c);
#else
    probe0 = hn::Or(probe0, NonFiniteProbe(d, hn::Add(hn::Add(a, b), c)));
#endif
  }
  const auto probe = hn::Or(hn::Or(probe0, probe1), probe2);
  *bad = !hn::AllTrue(d, hn::Eq(probe, hn::Zero(d)));
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(T);
  HWY_ALIGN T l[3 * kMaxLanes], h[3 * kMaxLanes];
  hn::Store(lo0, d, l), hn::Store(lo1, d, l + N), hn::Store(lo2, d, l + 2 * N);
  hn::Store(hi0, d, h), hn::Store(hi1, d, h + N), hn::Store(hi2, d, h + 2 * N);
  for (size_t i = 0; i < 3 * N; ++i) lo[i % 3] = std::min(lo[i % 3], l[i]), hi[i % 3] = std::max(hi[i % 3], h[i]);
}

template <typename T>
void AabbT(const PointsView& v, Aabb* box, bool* bad) {
  const hn::ScalableTag<T> d;
  const size_t N = hn::Lanes(d);
  if (DetectLayout<T>(v) == Layout::kPacked && v.size() >= N) {
    T lo[3], hi[3];
    for (int c = 0; c < 3; ++c) lo[c] = std::numeric_limits<T>::infinity(), hi[c] = -lo[c];
    const size_t vectors = v.size() / N;
    PackedAabb(d, static_cast<const T*>(v.base[0]), vectors, lo, hi, bad);
    // The tail, in scalar: fewer than N points.
    for (size_t k = vectors * N; k < v.size(); ++k) {
      for (int c = 0; c < 3; ++c) {
        const T x = LoadScalar<T>(v.base[c], k, v.stride);
        lo[c] = std::min(lo[c], x), hi[c] = std::max(hi[c], x);
        if (!std::isfinite(x)) *bad = true;
      }
    }
    for (int c = 0; c < 3; ++c) box->lo[c] = lo[c], box->hi[c] = hi[c];
    return;
  }
  AabbSink<decltype(d)> sink;
  for (int c = 0; c < 3; ++c) {
    sink.lo[c] = hn::Set(d, std::numeric_limits<T>::infinity());
    sink.hi[c] = hn::Set(d, -std::numeric_limits<T>::infinity());
  }
  sink.probe = hn::Zero(d);
  StreamPoints(d, v, sink);
  *bad = !hn::AllTrue(d, hn::Eq(sink.probe, hn::Zero(d)));
  for (int c = 0; c < 3; ++c) {
    box->lo[c] = hn::GetLane(hn::MinOfLanes(d, sink.lo[c]));
    box->hi[c] = hn::GetLane(hn::MaxOfLanes(d, sink.hi[c]));
  }
}

void AabbImpl(const PointsView& v, Aabb* box, bool* bad) {
  if (v.type == ScalarType::kFloat32) return AabbT<float>(v, box, bad);
  return AabbT<double>(v, box, bad);
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_AABB_KERNELS_INL_H_
