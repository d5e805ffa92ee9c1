// Per-target point streaming: feeds a sink vectors of N points (x, y, z)
// whatever the caller's layout. Packed xyz is deinterleaved in registers,
// SoA is loaded directly, anything else (strides, index lists, the tail) is
// swizzled into a small SoA buffer first (the paper's Figure 1, one chunk at
// a time). The tail vector is padded with copies of the first point, which
// changes no minimum, maximum or earliest index.
#if defined(BVKIT_STREAM_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_STREAM_INL_H_
#undef BVKIT_STREAM_INL_H_
#else
#define BVKIT_STREAM_INL_H_
#endif

#include <algorithm>
#include <cstring>

#include "bvkit/points.h"
#include "hwy/cache_control.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

enum class Layout { kPacked, kSoa, kGather };

template <typename T>
Layout DetectLayout(const PointsView& v) {
  if (v.indexed()) return Layout::kGather;
  const char* b0 = static_cast<const char*>(v.base[0]);
  if (v.stride == static_cast<ptrdiff_t>(3 * sizeof(T)) && v.base[1] == b0 + sizeof(T) &&
      v.base[2] == b0 + 2 * sizeof(T)) {
    return Layout::kPacked;
  }
  if (v.stride == static_cast<ptrdiff_t>(sizeof(T))) return Layout::kSoa;
  return Layout::kGather;
}

template <typename T>
HWY_INLINE T LoadScalar(const void* base, size_t i, ptrdiff_t stride) {
  T t;  // memcpy: the caller's buffer may be unaligned for T
  std::memcpy(&t, static_cast<const char*>(base) + static_cast<ptrdiff_t>(i) * stride, sizeof(T));
  return t;
}

/// Copies points [first, first + count) of the view's sequence into SoA
/// arrays, padded to `padded` entries with the view's first point.
template <typename T, typename Index>
HWY_INLINE void SwizzleIndexed(const PointsView& v, const Index* list, size_t first, size_t count, T* x, T* y, T* z) {
  for (size_t k = 0; k < count; ++k) {
    const size_t i = static_cast<size_t>(list[first + k]);
    x[k] = LoadScalar<T>(v.base[0], i, v.stride);
    y[k] = LoadScalar<T>(v.base[1], i, v.stride);
    z[k] = LoadScalar<T>(v.base[2], i, v.stride);
  }
}

template <typename T>
HWY_INLINE void Swizzle(const PointsView& v, size_t first, size_t count, size_t padded, T* x, T* y, T* z) {
  // One loop per indexing kind: no per-point switch.
  switch (v.index_type) {
    case IndexType::kUint32: SwizzleIndexed(v, static_cast<const uint32_t*>(v.indices), first, count, x, y, z); break;
    case IndexType::kInt64: SwizzleIndexed(v, static_cast<const int64_t*>(v.indices), first, count, x, y, z); break;
    case IndexType::kNone: {
      const char* px = static_cast<const char*>(v.base[0]) + static_cast<ptrdiff_t>(first) * v.stride;
      const char* py = static_cast<const char*>(v.base[1]) + static_cast<ptrdiff_t>(first) * v.stride;
      const char* pz = static_cast<const char*>(v.base[2]) + static_cast<ptrdiff_t>(first) * v.stride;
      for (size_t k = 0; k < count; ++k, px += v.stride, py += v.stride, pz += v.stride) {
        std::memcpy(x + k, px, sizeof(T));
        std::memcpy(y + k, py, sizeof(T));
        std::memcpy(z + k, pz, sizeof(T));
      }
      break;
    }
  }
  const size_t i0 = v.BufferIndex(0);
  const T x0 = LoadScalar<T>(v.base[0], i0, v.stride), y0 = LoadScalar<T>(v.base[1], i0, v.stride),
          z0 = LoadScalar<T>(v.base[2], i0, v.stride);
  for (size_t k = count; k < padded; ++k) x[k] = x0, y[k] = y0, z[k] = z0;
}

#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
namespace detail {
// Lane i of coordinate c of packed xyz is element 3i + c of the three loaded
// registers A, B, C. Stage one gathers the lanes that lie in A or B, stage two
// fills the rest from C.
template <typename I, size_t N>
struct XyzPermutes {
  alignas(64) I from_ab[3][N];
  alignas(64) I from_c[3][N];
  constexpr XyzPermutes() : from_ab(), from_c() {
    for (size_t c = 0; c < 3; ++c) {
      for (size_t i = 0; i < N; ++i) {
        const size_t s = 3 * i + c;
        from_ab[c][i] = static_cast<I>(s < 2 * N ? s : 0);
        from_c[c][i] = static_cast<I>(s < 2 * N ? i : N + (s - 2 * N));
      }
    }
  }
};
inline constexpr XyzPermutes<int32_t, 16> kXyzPermutes32{};
inline constexpr XyzPermutes<int64_t, 8> kXyzPermutes64{};
}  // namespace detail
#endif

/// Pins a loaded vector to a register. GCC otherwise folds each use of a
/// load into its own memory operand, or loads it again for each destructive
/// permute, which multiplied the loads of PackedAabb and LoadXyz on AVX-512
/// (docs/tuning.md).
template <class V>
HWY_INLINE void KeepInRegister(V& v) {
#if HWY_ARCH_X86 && HWY_TARGET != HWY_EMU128 && HWY_TARGET != HWY_SCALAR && defined(__GNUC__)
  asm("" : "+v"(v.raw));
#else
  (void)v;
#endif
}

/// Deinterleaves N packed xyz points. On AVX-512 two two-register permutes per
/// coordinate (six per vector) replace Highway 1.0.3's generic byte-shuffle
/// LoadInterleaved3 (about twenty operations, all on the shuffle port).
template <class D>
HWY_INLINE void LoadXyz(D d, const hn::TFromD<D>* HWY_RESTRICT p, hn::Vec<D>& x, hn::Vec<D>& y, hn::Vec<D>& z) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  using T = hn::TFromD<D>;
  if constexpr (sizeof(hn::Vec<D>) == 64) {
    hn::Vec<D> a = hn::LoadU(d, p), b = hn::LoadU(d, p + hn::Lanes(d)), c = hn::LoadU(d, p + 2 * hn::Lanes(d));
    KeepInRegister(a), KeepInRegister(b), KeepInRegister(c);
    hn::Vec<D>* out[3] = {&x, &y, &z};
    for (int k = 0; k < 3; ++k) {
      if constexpr (sizeof(T) == 4) {
        const auto& t = detail::kXyzPermutes32;
        const __m512 ab = _mm512_permutex2var_ps(a.raw, _mm512_load_si512(t.from_ab[k]), b.raw);
        out[k]->raw = _mm512_permutex2var_ps(ab, _mm512_load_si512(t.from_c[k]), c.raw);
      } else {
        const auto& t = detail::kXyzPermutes64;
        const __m512d ab = _mm512_permutex2var_pd(a.raw, _mm512_load_si512(t.from_ab[k]), b.raw);
        out[k]->raw = _mm512_permutex2var_pd(ab, _mm512_load_si512(t.from_c[k]), c.raw);
      }
    }
    return;
  }
#endif
  hn::LoadInterleaved3(d, p, x, y, z);
}

inline constexpr size_t kSwizzleVectors = 32;

/// How far ahead the streaming loops prefetch. Past the L2 the kernels are
/// latency-bound without it: a 26-DOP step is ~45 operations, so the core
/// has too few loads in flight for the hardware prefetcher alone to keep up
/// (docs/tuning.md).
inline constexpr size_t kPrefetchBytes = 4096;

/// Prefetches the `bytes` (a step's loads, from p) kPrefetchBytes ahead, one
/// request per cache line. A prefetch past the end of a buffer does not fault.
template <typename T>
HWY_INLINE void PrefetchAhead(const T* p, size_t bytes) {
  const char* ahead = reinterpret_cast<const char*>(p) + kPrefetchBytes;
  for (size_t b = 0; b < bytes; b += 64) hwy::Prefetch(ahead + b);
}

/// Calls sink.Add(d, x, y, z, vector_index) for every vector of points, in
/// order, then returns the number of vectors. With kPairs, every even-indexed
/// vector and the one after it come together instead, as sink.AddPair(d, x0,
/// y0, z0, x1, y1, z1, vector_index of the first); Add takes what is left (an
/// odd vector of a chunk, the tail).
template <bool kPairs = false, class D, class Sink>
HWY_INLINE size_t StreamPoints(D d, const PointsView& v, Sink& sink) {
  using T = hn::TFromD<D>;
  const size_t N = hn::Lanes(d);
  const size_t n = v.size();
  const size_t full = n / N;
  size_t vi = 0;
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(T);
  HWY_ALIGN T bx[kSwizzleVectors * kMaxLanes];
  HWY_ALIGN T by[kSwizzleVectors * kMaxLanes];
  HWY_ALIGN T bz[kSwizzleVectors * kMaxLanes];
  switch (DetectLayout<T>(v)) {
    case Layout::kPacked: {
      const T* p = static_cast<const T*>(v.base[0]);
      if constexpr (kPairs) {
        for (; vi + 2 <= full; vi += 2) {
          hn::Vec<D> x0, y0, z0, x1, y1, z1;
          PrefetchAhead(p + 3 * N * vi, 6 * N * sizeof(T));
          LoadXyz(d, p + 3 * N * vi, x0, y0, z0);
          LoadXyz(d, p + 3 * N * (vi + 1), x1, y1, z1);
          sink.AddPair(d, x0, y0, z0, x1, y1, z1, vi);
        }
      }
      for (; vi < full; ++vi) {
        hn::Vec<D> x, y, z;
        PrefetchAhead(p + 3 * N * vi, 3 * N * sizeof(T));
        LoadXyz(d, p + 3 * N * vi, x, y, z);
        sink.Add(d, x, y, z, vi);
      }
      break;
    }
    case Layout::kSoa: {
      const T* px = static_cast<const T*>(v.base[0]);
      const T* py = static_cast<const T*>(v.base[1]);
      const T* pz = static_cast<const T*>(v.base[2]);
      if constexpr (kPairs) {
        for (; vi + 2 <= full; vi += 2) {
          PrefetchAhead(px + N * vi, 2 * N * sizeof(T)), PrefetchAhead(py + N * vi, 2 * N * sizeof(T));
          PrefetchAhead(pz + N * vi, 2 * N * sizeof(T));
          sink.AddPair(d, hn::LoadU(d, px + N * vi), hn::LoadU(d, py + N * vi), hn::LoadU(d, pz + N * vi),
                       hn::LoadU(d, px + N * (vi + 1)), hn::LoadU(d, py + N * (vi + 1)),
                       hn::LoadU(d, pz + N * (vi + 1)), vi);
        }
      }
      for (; vi < full; ++vi) {
        PrefetchAhead(px + N * vi, N * sizeof(T)), PrefetchAhead(py + N * vi, N * sizeof(T));
        PrefetchAhead(pz + N * vi, N * sizeof(T));
        sink.Add(d, hn::LoadU(d, px + N * vi), hn::LoadU(d, py + N * vi), hn::LoadU(d, pz + N * vi), vi);
      }
      break;
    }
    case Layout::kGather:
      while (vi < full) {
        const size_t chunk = std::min(kSwizzleVectors, full - vi);
        Swizzle(v, vi * N, chunk * N, chunk * N, bx, by, bz);
        size_t j = 0;
        if constexpr (kPairs) {
          for (; j + 2 <= chunk; j += 2) {
            sink.AddPair(d, hn::Load(d, bx + j * N), hn::Load(d, by + j * N), hn::Load(d, bz + j * N),
                         hn::Load(d, bx + (j + 1) * N), hn::Load(d, by + (j + 1) * N), hn::Load(d, bz + (j + 1) * N),
                         vi + j);
          }
        }
        for (; j < chunk; ++j) {
          sink.Add(d, hn::Load(d, bx + j * N), hn::Load(d, by + j * N), hn::Load(d, bz + j * N), vi + j);
        }
        vi += chunk;
      }
      break;
  }
  if (full * N < n) {
    Swizzle(v, full * N, n - full * N, N, bx, by, bz);
    sink.Add(d, hn::Load(d, bx), hn::Load(d, by), hn::Load(d, bz), vi);
    ++vi;
  }
  return vi;
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_STREAM_INL_H_
