// Per-target sink of the fixed normal sets (6, 14, 18, 26, 98-DOP): their
// directions are compile-time integer tables, so each projection is a few
// additions and every accumulator has a constant index, which lets GCC keep
// the bounds in registers. Shared by the single pass (kdop_kernels-inl.h),
// the batch kernels and the OBB kernels.
#if defined(BVKIT_FIXED_SINK_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_FIXED_SINK_INL_H_
#undef BVKIT_FIXED_SINK_INL_H_
#else
#define BVKIT_FIXED_SINK_INL_H_
#endif

#include <algorithm>
#include <cstddef>
#include <limits>
#include <utility>

#include "base/kdop_raw.h"
#include "bvkit/normal_sets.h"
#include "hwy/highway.h"
#include "kernels/extremes_track-inl.h"
#include "kernels/kdop_project-inl.h"
#include "kernels/nonfinite_probe-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// Accumulators a group of FixedSink may keep in registers: 8 on targets
/// with 16 vector registers (SSE4, AVX2), 26 on AVX-512 (32), where only the
/// 98-DOP groups (kGrouped): in one pass its 98 accumulators spilled on
/// every vector. Grouping the 18- and 26-DOP there as well did not pay
/// (docs/tuning.md).
inline constexpr size_t kRegisterAccumulators =
    (HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_SSE4 || HWY_TARGET == HWY_SSSE3) ? 8
    : (HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL)                       ? 26
                                                                                  : 0;

/// Whether a pass over kCount directions folds each projection into its
/// bounds as soon as it is computed, instead of computing all projections
/// first: with 3 kCount vectors live (projections and bounds) beyond even
/// AVX-512's 32 registers, GCC spilled bounds on every vector. Smaller sets
/// keep the plain order, which was faster for them (docs/tuning.md).
inline constexpr bool FoldProjections(size_t directions) { return 3 * directions > 32; }

/// Direction Dir of kTable: the raw point's coordinate for the axes, the
/// projection of q = p - o for the rest (the reference's ProjectInt).
template <const IntNormal* kTable, size_t Dir, class V>
HWY_INLINE V ProjectFixed(V x, V y, V z, V qx, V qy, V qz) {
  if constexpr (Dir < 3) return ProjectInt<kTable[Dir].x, kTable[Dir].y, kTable[Dir].z>(x, y, z);
  else return ProjectInt<kTable[Dir].x, kTable[Dir].y, kTable[Dir].z>(qx, qy, qz);
}
template <const IntNormal* kTable, bool kCornerProbe, size_t Dir, class D, class V>
HWY_INLINE void FoldBound(D d, V x, V y, V z, V qx, V qy, V qz, V* mn, V* mx, V& probe) {
  const V p = ProjectFixed<kTable, Dir>(x, y, z, qx, qy, qz);
  mn[Dir] = hn::Min(mn[Dir], p), mx[Dir] = hn::Max(mx[Dir], p);
  if constexpr (kCornerProbe && Dir == 3) probe = AddNonFiniteProbe(d, probe, p);
}
/// One vector of points into the bounds mn/mx of every direction Dir, in the
/// order FoldProjections picks; with kCornerProbe, direction 3 (the (1, 1, 1)
/// corner, which involves every coordinate) also feeds the NaN/inf probe.
/// mn and mx are a sink's arrays, indexed only by constants, so that they
/// stay in registers.
template <const IntNormal* kTable, bool kCornerProbe, class D, class V, size_t... Dir>
HWY_INLINE void UpdateBounds(D d, V x, V y, V z, V qx, V qy, V qz, V* mn, V* mx, V& probe,
                             std::index_sequence<Dir...>) {
  if constexpr (FoldProjections(sizeof...(Dir))) {
    (FoldBound<kTable, kCornerProbe, Dir>(d, x, y, z, qx, qy, qz, mn, mx, probe), ...);
  } else {
    const V p[sizeof...(Dir)] = {ProjectFixed<kTable, Dir>(x, y, z, qx, qy, qz)...};
    ((mn[Dir] = hn::Min(mn[Dir], p[Dir]), mx[Dir] = hn::Max(mx[Dir], p[Dir])), ...);
    if constexpr (kCornerProbe) probe = AddNonFiniteProbe(d, probe, p[3]);
  }
}

template <const IntNormal* kTable, bool kCornerProbe, size_t Dir, class D, class V>
HWY_INLINE void FoldBoundPair(D d, const V (&a)[6], const V (&b)[6], V* mn, V* mx, V& probe) {
  const V pa = ProjectFixed<kTable, Dir>(a[0], a[1], a[2], a[3], a[4], a[5]);
  const V pb = ProjectFixed<kTable, Dir>(b[0], b[1], b[2], b[3], b[4], b[5]);
  mn[Dir] = hn::Min(mn[Dir], hn::Min(pa, pb)), mx[Dir] = hn::Max(mx[Dir], hn::Max(pa, pb));
  if constexpr (kCornerProbe && Dir == 3) probe = AddNonFiniteProbe(d, AddNonFiniteProbe(d, probe, pa), pb);
}
/// Two vectors of points (x, y, z, then q = p - o, each) into the bounds with
/// one update of each bound, min(bound, min(pa, pb)): the bounds of two
/// UpdateBounds (min and max are exact, so their order changes no value; the
/// sign of a zero bound, which it can change, the finish normalises), with
/// half the bound updates where the bounds live on the stack (FixedSink::kPaired).
template <const IntNormal* kTable, bool kCornerProbe, class D, class V, size_t... Dir>
HWY_INLINE void UpdateBoundsPair(D d, const V (&a)[6], const V (&b)[6], V* mn, V* mx, V& probe,
                                 std::index_sequence<Dir...>) {
  (FoldBoundPair<kTable, kCornerProbe, Dir>(d, a, b, mn, mx, probe), ...);
}

/// Vectors buffered between the grouped passes of FixedSink (a block's end
/// in a pass with extremes drains earlier): each group's loop then ends,
/// with its mispredicted exit, once per this many vectors.
inline constexpr size_t kGroupedVectors = 32;

template <class D, const IntNormal* kTable, size_t kCount, bool kExtremes>
struct FixedSink {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  // The (1, 1, 1) corner projection involves every coordinate: it doubles as
  // the NaN/inf probe where the set has it.
  static_assert(kTable[0].x == 1 && kTable[1].y == 1 && kTable[2].z == 1, "axes first: FlushBox reads the box");
  static constexpr bool kHasCorner = kCount > 3 && kTable[3].x == 1 && kTable[3].y == 1 && kTable[3].z == 1;
  // Grouped (the 98-DOP on SSE4, AVX2 and AVX-512): Add buffers the points,
  // and each group of directions then runs over the buffer with its
  // accumulators in registers. Each lane still sees the same points in the
  // same order, so the bounds are those of one pass. Smaller sets stay in
  // one pass: their spills cost less than the groups' reloads and repeated
  // p - o (that pass is bound by the FP ports, not by the spill stores;
  // docs/tuning.md).
  static constexpr bool kGrouped = kRegisterAccumulators != 0 && kCount > 16;
  static constexpr size_t kGroups =
      kGrouped ? (2 * kCount + kRegisterAccumulators - 1) / std::max<size_t>(kRegisterAccumulators, 1) : 1;
  static constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(T);
  static constexpr size_t kBuffer = kGrouped ? kGroupedVectors * kMaxLanes : 1;
  // Paired (StreamPoints<true>) on AVX2: with 16 vector registers most of
  // the 2 kCount bounds of the 14-, 18- and 26-DOP live on the stack, each
  // update a load, an operation and a store, and a pair of vectors updates
  // each bound once. Off on SSE4 (no time saved) and on AVX-512, whose 32
  // registers hold the bounds (slower there; docs/tuning.md).
  static constexpr bool kPaired = !kGrouped && kCount > 3 && HWY_TARGET == HWY_AVX2;

  V ox, oy, oz, probe;
  V mn[kCount], mx[kCount];
  ExtremeTrack<T>* track;
  size_t buffered = 0;
  HWY_ALIGN T bx[kBuffer];
  HWY_ALIGN T by[kBuffer];
  HWY_ALIGN T bz[kBuffer];

  FixedSink(D d, T x0, T y0, T z0, ExtremeTrack<T>* t)
      : ox(hn::Set(d, x0)), oy(hn::Set(d, y0)), oz(hn::Set(d, z0)), probe(hn::Zero(d)), track(t) {
    Reset(d);
  }
  // Every access to mn/mx uses a compile-time index (fold expressions, no
  // loops): then GCC keeps the sink's accumulators in registers instead of
  // storing all of them back to the stack on every vector.
  template <size_t... Dir>
  HWY_INLINE void ResetAll(D d, std::index_sequence<Dir...>) {
    ((mn[Dir] = hn::Set(d, std::numeric_limits<T>::infinity()),
      mx[Dir] = hn::Set(d, -std::numeric_limits<T>::infinity())),
     ...);
  }
  HWY_INLINE void Reset(D d) { ResetAll(d, std::make_index_sequence<kCount>()); }
  /// Directions [kFrom, kTo) only: Flush resets the non-axis ones, FlushBox
  /// the axes.
  template <size_t kFrom, size_t kTo, size_t... Dir>
  HWY_INLINE void ResetRange(D d, std::index_sequence<Dir...>) {
    ((Dir >= kFrom && Dir < kTo ? (mn[Dir] = hn::Set(d, std::numeric_limits<T>::infinity()),
                                   mx[Dir] = hn::Set(d, -std::numeric_limits<T>::infinity()))
                                : mn[Dir]),
     ...);
  }
  template <size_t... Dir>
  HWY_INLINE void Update(D d, V x, V y, V z, std::index_sequence<Dir...> dirs) {
    const V qx = hn::Sub(x, ox), qy = hn::Sub(y, oy), qz = hn::Sub(z, oz);
    UpdateBounds<kTable, kHasCorner>(d, x, y, z, qx, qy, qz, mn, mx, probe, dirs);
    if constexpr (!kHasCorner) probe = AddNonFiniteProbe(d, probe, hn::Add(hn::Add(x, y), z));
  }
  /// Directions [kBegin, kBegin + sizeof...(I)) over the buffered vectors,
  /// their accumulators (and the probe, in the group that computes it) in
  /// locals for the loop.
  template <size_t kBegin, size_t... I>
  HWY_INLINE void GroupPass(D d, std::index_sequence<I...>) {
    constexpr size_t kSize = sizeof...(I);
    constexpr bool kProbeCorner = kHasCorner && kBegin <= 3 && 3 < kBegin + kSize;
    constexpr bool kProbeSum = !kHasCorner && kBegin == 0;
    const size_t N = hn::Lanes(d);
    V lmn[kSize] = {mn[kBegin + I]...};
    V lmx[kSize] = {mx[kBegin + I]...};
    V pr = probe;
    for (size_t j = 0; j < buffered; ++j) {
      const V x = hn::Load(d, bx + j * N), y = hn::Load(d, by + j * N), z = hn::Load(d, bz + j * N);
      const V qx = hn::Sub(x, ox), qy = hn::Sub(y, oy), qz = hn::Sub(z, oz);
      const V p[kSize] = {ProjectFixed<kTable, kBegin + I>(x, y, z, qx, qy, qz)...};
      ((lmn[I] = hn::Min(lmn[I], p[I]), lmx[I] = hn::Max(lmx[I], p[I])), ...);
      if constexpr (kProbeCorner) pr = AddNonFiniteProbe(d, pr, p[3 - kBegin]);
      if constexpr (kProbeSum) pr = AddNonFiniteProbe(d, pr, hn::Add(hn::Add(x, y), z));
    }
    ((mn[kBegin + I] = lmn[I], mx[kBegin + I] = lmx[I]), ...);
    probe = pr;
  }
  template <size_t... G>
  HWY_INLINE void DrainGroups(D d, std::index_sequence<G...>) {
    (GroupPass<G * kCount / kGroups>(d, std::make_index_sequence<(G + 1) * kCount / kGroups - G * kCount / kGroups>()),
     ...);
  }
  /// Runs the buffered vectors through every group (grouped sinks only).
  /// Out of line, with the count in memory: inlined into the streaming loop,
  /// GCC unrolled the groups' loops over the whole buffer and spilled again.
  HWY_NOINLINE void DrainBuffer(D d) {
    DrainGroups(d, std::make_index_sequence<kGroups>());
    buffered = 0;
  }
  HWY_INLINE void Drain(D d) {
    if constexpr (kGrouped) {
      if (buffered != 0) DrainBuffer(d);
    }
  }
  /// Completes mn, mx and probe: call once after the last Add.
  HWY_INLINE void Finish(D d) { Drain(d); }
  HWY_INLINE void AddPair(D d, V x0, V y0, V z0, V x1, V y1, V z1, size_t vi) {
    const V a[6] = {x0, y0, z0, hn::Sub(x0, ox), hn::Sub(y0, oy), hn::Sub(z0, oz)};
    const V b[6] = {x1, y1, z1, hn::Sub(x1, ox), hn::Sub(y1, oy), hn::Sub(z1, oz)};
    UpdateBoundsPair<kTable, kHasCorner>(d, a, b, mn, mx, probe, std::make_index_sequence<kCount>());
    if constexpr (!kHasCorner) {
      probe = AddNonFiniteProbe(d, probe, hn::Add(hn::Add(x0, y0), z0));
      probe = AddNonFiniteProbe(d, probe, hn::Add(hn::Add(x1, y1), z1));
    }
    // Blocks hold an even number of vectors and pairs start at even ones,
    // so a block can end only at the second.
    if constexpr (kExtremes) EndVector(d, vi + 1);
  }
  HWY_INLINE void Add(D d, V x, V y, V z, size_t vi) {
    if constexpr (kGrouped) {
      const size_t N = hn::Lanes(d);
      hn::Store(x, d, bx + buffered * N), hn::Store(y, d, by + buffered * N), hn::Store(z, d, bz + buffered * N);
      if (++buffered == kGroupedVectors) Drain(d);
    } else {
      Update(d, x, y, z, std::make_index_sequence<kCount>());
    }
    if constexpr (kExtremes) EndVector(d, vi);
  }
  /// The block bookkeeping after vector vi (passes with extremes).
  HWY_INLINE void EndVector(D d, size_t vi) {
    // Box blocks and tracking blocks end independently (either may be the
    // longer); grouped sinks box whole tracking blocks, so that their buffer
    // still drains once per block.
    constexpr size_t kBoxMask = (size_t{1} << kBoxShift) - 1;
    if constexpr (!kGrouped) {
      if ((vi & kBoxMask) == kBoxMask) FlushBox(d, vi >> kBoxShift);
      if (track->EndsBlock(vi)) Flush(d, track->BlockOf(vi));
    } else if (track->EndsBlock(vi)) {
      FlushBox(d, track->BlockOf(vi));
      Flush(d, track->BlockOf(vi));
    }
  }
  template <size_t Dir>
  HWY_INLINE void MergeOne(D d, size_t block) {
    if constexpr (Dir >= 3) track->Merge(d, Dir, mn[Dir], mx[Dir], block);  // the axes go to the boxes
  }
  template <size_t... Dir>
  HWY_INLINE void MergeAll(D d, size_t block, std::index_sequence<Dir...>) {
    (MergeOne<Dir>(d, block), ...);
  }
  template <size_t... Dir>
  HWY_INLINE void StorePrefixAll(D d, size_t block, std::index_sequence<Dir...>) {
    ((Dir >= 3 ? track->StorePrefix(d, Dir, mn[Dir], mx[Dir], block) : void()), ...);
  }
  /// Ends tracking block `block` (every direction but the axes): grouped
  /// sinks merge it into the running bounds, the others store their prefix
  /// bounds and carry on.
  HWY_INLINE void Flush(D d, size_t block) {
    Drain(d);
    if constexpr (kGrouped) {
      MergeAll(d, block, std::make_index_sequence<kCount>());
      ResetRange<3, kCount>(d, std::make_index_sequence<kCount>());
    } else {
      StorePrefixAll(d, block, std::make_index_sequence<kCount>());
    }
  }
  /// Ends box block `box`: the axes' accumulators hold its box.
  HWY_INLINE void FlushBox(D d, size_t box) {
    Drain(d);
    track->StoreBox(d, box, mn[0], mn[1], mn[2], mx[0], mx[1], mx[2]);
    ResetRange<0, 3>(d, std::make_index_sequence<kCount>());
  }
  template <size_t... Dir>
  HWY_INLINE void ReduceAll(D d, internal::KdopRaw& raw, std::index_sequence<Dir...>) {
    ((raw.min[Dir] = hn::GetLane(hn::MinOfLanes(d, mn[Dir])), raw.max[Dir] = hn::GetLane(hn::MaxOfLanes(d, mx[Dir]))),
     ...);
  }
};

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_FIXED_SINK_INL_H_
