// The AABB pass, compiled once per target, and the list of targets.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/aabb_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/kdop_kernels-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {

// AABB: the 6-DOP pass without a local origin.
template <class D>
struct AabbSink {
  using V = hn::Vec<D>;
  V lo[3], hi[3], probe;
  HWY_INLINE void Add(D d, V x, V y, V z, size_t) {
    lo[0] = hn::Min(lo[0], x), hi[0] = hn::Max(hi[0], x);
    lo[1] = hn::Min(lo[1], y), hi[1] = hn::Max(hi[1], y);
    lo[2] = hn::Min(lo[2], z), hi[2] = hn::Max(hi[2], z);
    probe = hn::Add(probe, NonFiniteProbe(d, hn::Add(hn::Add(x, y), z)));
  }
};

template <typename T>
void AabbT(const PointsView& v, Aabb* box, bool* bad) {
  const hn::ScalableTag<T> d;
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

#if HWY_ONCE
#include "kernels/dispatch.h"
#include "kernels/kdop_kernels.h"

namespace bvkit::kernels {

HWY_EXPORT(AabbImpl);

Aabb ComputeAabb(const PointsView& points, int64_t target, bool* maybe_nonfinite) {
  Aabb box;
  BVKIT_DISPATCH(AabbImpl, target)(points, &box, maybe_nonfinite);
  return box;
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
#if HWY_ONCE
namespace bvkit::kernels {

const char* TargetName(int64_t target) {
  switch (target) {
    case HWY_SSE4: return "sse4";
    case HWY_AVX2: return "avx2";
    case HWY_AVX3: return "avx512";
#if HWY_ARCH_ARM
    case HWY_NEON: return "neon";
#endif
    default: return hwy::TargetName(target);
  }
}

std::vector<int64_t> SupportedTargets() {
  // Computed once: hwy::SupportedTargets() runs CPUID, which costs ~15 us in
  // a VM, more than a whole small call.
  static const std::vector<int64_t> targets = [] {
    std::vector<int64_t> out;
    const int64_t usable = HWY_TARGETS & hwy::SupportedTargets() & ~(HWY_EMU128 | HWY_SCALAR);
    // Highway numbers better targets with lower bits: walk from the top down.
    for (int bit = 62; bit >= 0; --bit) {
      const int64_t t = int64_t{1} << bit;
      if (usable & t) out.push_back(t);
    }
    return out;
  }();
  return targets;
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
