// The streaming-read floor: sum a buffer with eight vector accumulators.
// One loaded vector costs one add, so this is as fast as data arrives.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench/stream_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "kernels/stream-inl.h"  // PrefetchAhead: the kernels' own prefetch

HWY_BEFORE_NAMESPACE();
namespace bvkit_bench {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <typename T>
HWY_NOINLINE T SumImpl(const T* HWY_RESTRICT p, size_t n) {
  const hn::ScalableTag<T> d;
  const size_t N = hn::Lanes(d);
  // Eight accumulators: two loads per cycle times an add latency of four.
  auto a0 = hn::Zero(d), a1 = hn::Zero(d), a2 = hn::Zero(d), a3 = hn::Zero(d);
  auto a4 = hn::Zero(d), a5 = hn::Zero(d), a6 = hn::Zero(d), a7 = hn::Zero(d);
  size_t i = 0;
  for (; i + 8 * N <= n; i += 8 * N) {
    // The kernels' software prefetch, so that the floor is the faster read,
    // not the plainer one.
    bvkit::kernels::HWY_NAMESPACE::PrefetchAhead(p + i, 8 * N * sizeof(T));
    a0 = hn::Add(a0, hn::LoadU(d, p + i));
    a1 = hn::Add(a1, hn::LoadU(d, p + i + N));
    a2 = hn::Add(a2, hn::LoadU(d, p + i + 2 * N));
    a3 = hn::Add(a3, hn::LoadU(d, p + i + 3 * N));
    a4 = hn::Add(a4, hn::LoadU(d, p + i + 4 * N));
    a5 = hn::Add(a5, hn::LoadU(d, p + i + 5 * N));
    a6 = hn::Add(a6, hn::LoadU(d, p + i + 6 * N));
    a7 = hn::Add(a7, hn::LoadU(d, p + i + 7 * N));
  }
  for (; i + N <= n; i += N) a0 = hn::Add(a0, hn::LoadU(d, p + i));
  const auto sum = hn::Add(hn::Add(hn::Add(a0, a1), hn::Add(a2, a3)), hn::Add(hn::Add(a4, a5), hn::Add(a6, a7)));
  T s = hn::GetLane(hn::SumOfLanes(d, sum));
  for (; i < n; ++i) s += p[i];
  return s;
}

float SumF(const float* p, size_t n) { return SumImpl(p, n); }
double SumD(const double* p, size_t n) { return SumImpl(p, n); }

}  // namespace HWY_NAMESPACE
}  // namespace bvkit_bench
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "bench/stream_kernels.h"
#include "kernels/dispatch.h"  // BVKIT_DISPATCH: call any compiled target, not only the best

namespace bvkit_bench {

HWY_EXPORT(SumF);
HWY_EXPORT(SumD);

namespace {

const char* Name(int64_t target) {
  switch (target) {
    case HWY_SSE4: return "sse4";
    case HWY_AVX2: return "avx2";
    case HWY_AVX3: return "avx512";
    default: return hwy::TargetName(target);
  }
}

int64_t Usable() { return HWY_TARGETS & hwy::SupportedTargets() & ~(HWY_EMU128 | HWY_SCALAR); }

int64_t Find(const std::string& name) {
  for (int b = 0; b < 63; ++b) {
    const int64_t t = int64_t{1} << b;
    if ((Usable() & t) && name == Name(t)) return t;
  }
  return 0;
}

}  // namespace

std::vector<std::string> StreamTargets() {
  std::vector<std::string> out;
  for (int b = 62; b >= 0; --b) {
    const int64_t t = int64_t{1} << b;
    if (Usable() & t) out.push_back(Name(t));
  }
  return out;
}

SumF32 StreamSumF32(const std::string& target) {
  const int64_t t = Find(target);
  return t == 0 ? nullptr : &BVKIT_DISPATCH(SumF, t);
}

SumF64 StreamSumF64(const std::string& target) {
  const int64_t t = Find(target);
  return t == 0 ? nullptr : &BVKIT_DISPATCH(SumD, t);
}

}  // namespace bvkit_bench
#endif  // HWY_ONCE
