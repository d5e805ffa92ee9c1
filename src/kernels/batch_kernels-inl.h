// Per-target batch k-DOP passes; included once per target by batch_kernels.cc
// (foreach_target.h). See batch_kernels.h for the contract.
//
// Two shapes, both built on the single-object FixedSink (the same projection
// expressions, so the same values):
// - Objects of at least kLaneObjectsBelow vectors stream alone, whole vectors
//   only: the last, partial vector is the object's last N points again
//   (overlapping; min and max do not mind repeats), then one reduction per
//   bound.
// - Smaller objects run N at a time, one object per lane (Jolt's AABox4
//   idea, generalised): their points are transposed into a small buffer,
//   sorted by size so that the lanes of a group finish together, and padded
//   with each object's first point; the lanes of the accumulators are then
//   the objects' raw bounds, with no horizontal reduction at all. Each lane
//   subtracts its own object's origin.
#if defined(BVKIT_BATCH_KERNELS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_BATCH_KERNELS_INL_H_
#undef BVKIT_BATCH_KERNELS_INL_H_
#else
#define BVKIT_BATCH_KERNELS_INL_H_
#endif

#include <algorithm>
#include <array>
#include <cstring>
#include <type_traits>
#include <utility>
#include <vector>

#include "bvkit/normal_sets.h"
#include "hwy/highway.h"
#include "kernels/batch_kernels.h"
#include "kernels/fixed_sink-inl.h"
#include "kernels/stream-inl.h"
#include "parallel/chunks.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {

/// Objects of fewer than this many vectors of points share vectors (one
/// object per lane): an object's own reductions cost about as much as two
/// vectors of points (docs/tuning.md).
inline constexpr size_t kLaneObjectsBelow = 4;

/// Reads sequence point k of a view in T, for one layout.
template <typename T, Layout kLayout, typename Index>
struct PointReader {
  const PointsView& v;
  const Index* list;
  HWY_INLINE void Read(size_t k, T& x, T& y, T& z) const {
    if constexpr (kLayout == Layout::kPacked) {
      const T* p = static_cast<const T*>(v.base[0]) + 3 * k;
      std::memcpy(&x, p, sizeof(T));
      std::memcpy(&y, p + 1, sizeof(T));
      std::memcpy(&z, p + 2, sizeof(T));
    } else {
      size_t i = k;
      if constexpr (!std::is_same_v<Index, void>) i = static_cast<size_t>(list[k]);
      x = LoadScalar<T>(v.base[0], i, v.stride);
      y = LoadScalar<T>(v.base[1], i, v.stride);
      z = LoadScalar<T>(v.base[2], i, v.stride);
    }
  }
};

template <class D, const IntNormal* kTable, size_t kCount>
struct BatchKdop {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  using Sink = FixedSink<D, kTable, kCount, false>;

  /// One level of a transposing tree: ConcatEven / ConcatOdd pair lanes 2i
  /// and 2i + 1 of two vectors at once, so each level halves the vectors
  /// and the lanes per accumulator (lane order inside an accumulator does
  /// not matter to min and max). Exact: only min and max of the same values
  /// (which of two equal zeros survives is not kept: the finish makes zeros
  /// canonical).
  template <bool kMin, size_t K, size_t... I>
  static HWY_INLINE std::array<V, K / 2> Halve(D d, const std::array<V, K>& v, std::index_sequence<I...>) {
    const auto pair = [d](V lo, V hi) {
      const V even = hn::ConcatEven(d, hi, lo), odd = hn::ConcatOdd(d, hi, lo);
      return kMin ? hn::Min(even, odd) : hn::Max(even, odd);
    };
    return {{pair(v[2 * I], v[2 * I + 1])...}};
  }
  /// Lane j of the result: the minimum (kMin) or maximum over all lanes of
  /// v[j], for K = N vectors: K - 1 pair steps of three operations, where a
  /// MinOfLanes per accumulator costs two per level for each one. All
  /// indices are compile-time, so the vectors stay in registers (with a
  /// run-time indexed array GCC kept them on the stack; docs/tuning.md).
  template <bool kMin, size_t K>
  static HWY_INLINE V TransposeReduce(D d, const std::array<V, K>& v) {
    if constexpr (K == 1) {
      return v[0];
    } else {
      return TransposeReduce<kMin, K / 2>(d, Halve<kMin>(d, v, std::make_index_sequence<K / 2>()));
    }
  }

  /// Directions [kFirst, kFirst + N) (the last group padded with its first
  /// direction) reduced into their column entries out[dir * stride].
  template <bool kMin, size_t kFirst, size_t... J>
  static HWY_INLINE void ReduceGroup(D d, const V* acc, double* out, size_t stride, std::index_sequence<J...>) {
    constexpr size_t kInGroup = std::min(sizeof...(J), kCount - kFirst);
    const std::array<V, sizeof...(J)> group{{acc[kFirst + (J < kInGroup ? J : 0)]...}};
    HWY_ALIGN T lanes[sizeof...(J)];
    hn::Store(TransposeReduce<kMin>(d, group), d, lanes);
    for (size_t j = 0; j < kInGroup; ++j) out[(kFirst + j) * stride] = static_cast<double>(lanes[j]);
  }
  template <size_t... G>
  static HWY_INLINE void ReduceGroups(D d, const Sink& sink, double* mn, double* mx, size_t stride,
                                      std::index_sequence<G...>) {
    constexpr size_t N = hn::MaxLanes(D());
    (ReduceGroup<true, G * N>(d, sink.mn, mn, stride, std::make_index_sequence<N>()), ...);
    (ReduceGroup<false, G * N>(d, sink.mx, mx, stride, std::make_index_sequence<N>()), ...);
  }
  /// The object's bounds along every direction into its column entries
  /// mn[d * stride], mx[d * stride], N directions per transposing reduction.
  static HWY_INLINE void ReduceInto(D d, const Sink& sink, double* mn, double* mx, size_t stride) {
    constexpr size_t N = hn::MaxLanes(D());
    ReduceGroups(d, sink, mn, mx, stride, std::make_index_sequence<(kCount + N - 1) / N>());
  }

  /// The vectors of one object of n >= N points into the sink: whole
  /// vectors, then, when n is not a multiple of N, the last N points again
  /// as one more vector (overlapping). Paired sinks (as the single call's
  /// StreamPoints<true>) take them two at a time, the last pair possibly
  /// ending with that overlapping vector. load(at, x, y, z) reads the N
  /// points from sequence position `at` of the object; prefetch(vi, count)
  /// covers the loads of its vectors [vi, vi + count).
  template <class Load, class Prefetch>
  static HWY_INLINE void StreamAlone(D d, Sink& sink, size_t n, const Load& load, const Prefetch& prefetch) {
    const size_t N = hn::Lanes(d);
    const size_t full = n / N;
    const bool tail = full * N < n;
    size_t vi = 0;
    V xa, ya, za, xb, yb, zb;
    if constexpr (Sink::kPaired) {
      for (; vi + 2 <= full; vi += 2) {
        prefetch(vi, 2);
        load(N * vi, xa, ya, za), load(N * (vi + 1), xb, yb, zb);
        sink.AddPair(d, xa, ya, za, xb, yb, zb, vi);
      }
      if (vi < full && tail) {
        load(N * vi, xa, ya, za), load(n - N, xb, yb, zb);
        sink.AddPair(d, xa, ya, za, xb, yb, zb, vi);
        vi += 2;
      }
    }
    for (; vi < full; ++vi) {
      prefetch(vi, 1);
      load(N * vi, xa, ya, za);
      sink.Add(d, xa, ya, za, vi);
    }
    if (tail && vi == full) {
      load(n - N, xa, ya, za);
      sink.Add(d, xa, ya, za, full);
    }
  }

  /// One object of n >= N points at sequence positions [begin, begin + n):
  /// its column entries mn[d * stride], mx[d * stride], origin[c * stride].
  template <Layout kLayout, typename Reader>
  static void Alone(D d, const PointsView& v, const Reader& reader, size_t begin, size_t n, double* mn, double* mx,
                    size_t stride, double* origin, uint8_t* status) {
    const size_t N = hn::Lanes(d);
    T x0, y0, z0;
    reader.Read(begin, x0, y0, z0);
    if (origin != nullptr) {
      origin[0] = static_cast<double>(x0), origin[stride] = static_cast<double>(y0);
      origin[2 * stride] = static_cast<double>(z0);
    }
    Sink sink(d, x0, y0, z0, nullptr);
    if constexpr (kLayout == Layout::kPacked) {
      const T* p = static_cast<const T*>(v.base[0]) + 3 * begin;
      StreamAlone(
          d, sink, n, [&](size_t at, V& x, V& y, V& z) { LoadXyz(d, p + 3 * at, x, y, z); },
          [&](size_t vi, size_t vectors) { PrefetchAhead(p + 3 * N * vi, 3 * N * vectors * sizeof(T)); });
    } else if constexpr (kLayout == Layout::kSoa) {
      const T* px = static_cast<const T*>(v.base[0]) + begin;
      const T* py = static_cast<const T*>(v.base[1]) + begin;
      const T* pz = static_cast<const T*>(v.base[2]) + begin;
      StreamAlone(
          d, sink, n,
          [&](size_t at, V& x, V& y, V& z) {
            x = hn::LoadU(d, px + at), y = hn::LoadU(d, py + at), z = hn::LoadU(d, pz + at);
          },
          [&](size_t vi, size_t vectors) {
            PrefetchAhead(px + N * vi, N * vectors * sizeof(T)), PrefetchAhead(py + N * vi, N * vectors * sizeof(T));
            PrefetchAhead(pz + N * vi, N * vectors * sizeof(T));
          });
    } else {
      const PointsView sub = internal::SubView(v, begin, begin + n);
      StreamPoints<Sink::kPaired>(d, sub, sink);
    }
    sink.Finish(d);
    *status = hn::AllTrue(d, hn::Eq(sink.probe, hn::Zero(d))) ? kBatchOk : kBatchNonFinite;
    ReduceInto(d, sink, mn, mx, stride);
  }

  template <size_t... Dir>
  static HWY_INLINE void StoreLanes(D d, const Sink& sink, T* tmn, T* tmx, std::index_sequence<Dir...>) {
    const size_t N = hn::Lanes(d);
    ((hn::Store(sink.mn[Dir], d, tmn + Dir * N), hn::Store(sink.mx[Dir], d, tmx + Dir * N)), ...);
  }

  /// Up to N small objects (relative numbers `objs`, count of them, sizes
  /// non-decreasing), one per lane; lanes past count repeat the last object.
  /// Lane j goes to column entry j (mn[d * stride + j], ...): contiguous.
  template <typename Reader>
  static void Shared(D d, const Reader& reader, const int64_t* offsets, size_t i0, const uint32_t* objs, size_t count,
                     double* mn, double* mx, size_t stride, double* origin, uint8_t* status) {
    constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(T);
    constexpr size_t kMaxSteps = kLaneObjectsBelow * kMaxLanes;
    const size_t N = hn::Lanes(d);
    HWY_ALIGN T bx[kMaxSteps * kMaxLanes];
    HWY_ALIGN T by[kMaxSteps * kMaxLanes];
    HWY_ALIGN T bz[kMaxSteps * kMaxLanes];
    const size_t last = objs[count - 1];
    const size_t steps = static_cast<size_t>(offsets[i0 + last + 1] - offsets[i0 + last]);  // the largest
    for (size_t j = 0; j < N; ++j) {
      const size_t o = i0 + objs[j < count ? j : count - 1];
      const size_t begin = static_cast<size_t>(offsets[o]);
      const size_t n = static_cast<size_t>(offsets[o + 1]) - begin;
      size_t k = 0;
      for (; k < n; ++k) reader.Read(begin + k, bx[k * N + j], by[k * N + j], bz[k * N + j]);
      for (; k < steps; ++k) bx[k * N + j] = bx[j], by[k * N + j] = by[j], bz[k * N + j] = bz[j];
    }
    Sink sink(d, T(0), T(0), T(0), nullptr);
    sink.ox = hn::Load(d, bx), sink.oy = hn::Load(d, by), sink.oz = hn::Load(d, bz);
    for (size_t k = 0; k < steps; ++k) {
      sink.Add(d, hn::Load(d, bx + k * N), hn::Load(d, by + k * N), hn::Load(d, bz + k * N), k);
    }
    sink.Finish(d);
    HWY_ALIGN T tmn[kCount * kMaxLanes];
    HWY_ALIGN T tmx[kCount * kMaxLanes];
    HWY_ALIGN T probe[kMaxLanes];
    StoreLanes(d, sink, tmn, tmx, std::make_index_sequence<kCount>());
    hn::Store(sink.probe, d, probe);
    for (size_t dir = 0; dir < kCount; ++dir) {
      double* cmn = mn + dir * stride;
      double* cmx = mx + dir * stride;
      for (size_t j = 0; j < count; ++j) cmn[j] = static_cast<double>(tmn[dir * N + j]);
      for (size_t j = 0; j < count; ++j) cmx[j] = static_cast<double>(tmx[dir * N + j]);
    }
    if (origin != nullptr) {  // lane j's first point is its object's first point
      for (size_t j = 0; j < count; ++j) {
        origin[j] = static_cast<double>(bx[j]), origin[stride + j] = static_cast<double>(by[j]);
        origin[2 * stride + j] = static_cast<double>(bz[j]);
      }
    }
    for (size_t j = 0; j < count; ++j) status[j] = probe[j] == T(0) ? kBatchOk : kBatchNonFinite;
  }

  template <Layout kLayout, typename Reader>
  static void Run(D d, const PointsView& v, const Reader& reader, const int64_t* offsets, size_t i0, size_t i1,
                  size_t max_points, double* mn, double* mx, size_t stride, double* origin, uint32_t* slot_object,
                  uint8_t* status) {
    const size_t N = hn::Lanes(d);
    const size_t small_below = kLaneObjectsBelow * N;
    // Slots: first the other objects in order, then the small ones bucketed
    // by size (a counting sort: sizes < small_below).
    size_t counts[kLaneObjectsBelow * HWY_MAX_BYTES / sizeof(T) + 1] = {};
    size_t small = 0, slot = 0;
    for (size_t i = i0; i < i1; ++i) {
      const size_t n = static_cast<size_t>(offsets[i + 1] - offsets[i]);
      if (n == 0 || n > max_points) {
        slot_object[slot] = static_cast<uint32_t>(i - i0);
        status[slot++] = kBatchSkipped;
      } else if (n < small_below) {
        ++counts[n], ++small;
      } else {
        slot_object[slot] = static_cast<uint32_t>(i - i0);
        Alone<kLayout>(d, v, reader, static_cast<size_t>(offsets[i]), n, mn + slot, mx + slot, stride,
                       origin == nullptr ? nullptr : origin + slot, status + slot);
        ++slot;
      }
    }
    if (small == 0) return;
    uint32_t* order = slot_object + slot;
    size_t start = 0;
    for (size_t n = 0; n < small_below; ++n) {
      const size_t c = counts[n];
      counts[n] = start;
      start += c;
    }
    for (size_t i = i0; i < i1; ++i) {
      const size_t n = static_cast<size_t>(offsets[i + 1] - offsets[i]);
      if (n != 0 && n < small_below && n <= max_points) order[counts[n]++] = static_cast<uint32_t>(i - i0);
    }
    for (size_t g = 0; g < small; g += N) {
      const size_t at = slot + g;
      Shared(d, reader, offsets, i0, order + g, std::min(N, small - g), mn + at, mx + at, stride,
             origin == nullptr ? nullptr : origin + at, status + at);
    }
  }
};

template <typename T, const IntNormal* kTable, size_t kCount>
void BatchKdopT(const PointsView& v, const int64_t* offsets, size_t i0, size_t i1, size_t max_points, double* mn,
                double* mx, size_t stride, double* origin, uint32_t* slot_object, uint8_t* status) {
  const hn::ScalableTag<T> d;
  using B = BatchKdop<decltype(d), kTable, kCount>;
  switch (v.index_type) {
    case IndexType::kUint32: {
      const PointReader<T, Layout::kGather, uint32_t> r{v, static_cast<const uint32_t*>(v.indices)};
      return B::template Run<Layout::kGather>(d, v, r, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object,
                                              status);
    }
    case IndexType::kInt64: {
      const PointReader<T, Layout::kGather, int64_t> r{v, static_cast<const int64_t*>(v.indices)};
      return B::template Run<Layout::kGather>(d, v, r, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object,
                                              status);
    }
    case IndexType::kNone: break;
  }
  switch (DetectLayout<T>(v)) {
    case Layout::kPacked: {
      const PointReader<T, Layout::kPacked, void> r{v, nullptr};
      return B::template Run<Layout::kPacked>(d, v, r, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object,
                                              status);
    }
    case Layout::kSoa: {
      const PointReader<T, Layout::kSoa, void> r{v, nullptr};
      return B::template Run<Layout::kSoa>(d, v, r, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object,
                                           status);
    }
    case Layout::kGather: {
      const PointReader<T, Layout::kGather, void> r{v, nullptr};
      return B::template Run<Layout::kGather>(d, v, r, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object,
                                              status);
    }
  }
}

template <typename T>
void BatchKdopByK(const PointsView& v, const int64_t* offsets, size_t i0, size_t i1, int fixed_k, size_t max_points,
                  double* mn, double* mx, size_t stride, double* origin, uint32_t* slot_object, uint8_t* status) {
  switch (fixed_k) {
    case 6:
      return BatchKdopT<T, kNormals98, 3>(v, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object, status);
    case 14:
      return BatchKdopT<T, kNormals98, 7>(v, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object, status);
    case 18:
      return BatchKdopT<T, kNormals18, 9>(v, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object, status);
    case 26:
      return BatchKdopT<T, kNormals98, 13>(v, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object, status);
    case 98:
      return BatchKdopT<T, kNormals98, 49>(v, offsets, i0, i1, max_points, mn, mx, stride, origin, slot_object, status);
    default: break;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_BATCH_KERNELS_INL_H_
