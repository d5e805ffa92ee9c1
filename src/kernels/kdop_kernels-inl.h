// Per-target k-DOP passes; included once per target through kdop_entry-inl.h
// (kdop_kernels_f32.cc, kdop_kernels_f64.cc) and by the OBB kernels. See
// kdop_kernels.h for the contract. The parts, one concept each:
// - kdop_project-inl.h: the reference's projections, vector and scalar;
// - nonfinite_probe-inl.h: the NaN/inf probe;
// - extremes_track-inl.h, extremes_resolve-inl.h: where a pass with extremes
//   reached each bound, and the earliest point attaining it;
// - fixed_sink-inl.h: the fixed sets' sink (also used by the batch and OBB
//   kernels);
// - custom_kdop-inl.h: any other normal set.
// This file holds the fixed sets' pass and the entry that picks a set's pass.
#if defined(BVKIT_KDOP_KERNELS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_KDOP_KERNELS_INL_H_
#undef BVKIT_KDOP_KERNELS_INL_H_
#else
#define BVKIT_KDOP_KERNELS_INL_H_
#endif

#include <utility>
#include <vector>

#include "base/kdop_raw.h"
#include "bvkit/kdop.h"
#include "bvkit/normal_sets.h"
#include "hwy/highway.h"
#include "kernels/custom_kdop-inl.h"
#include "kernels/extremes_resolve-inl.h"
#include "kernels/extremes_track-inl.h"
#include "kernels/fixed_sink-inl.h"
#include "kernels/kdop_project-inl.h"
#include "kernels/nonfinite_probe-inl.h"
#include "kernels/stream-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D, const IntNormal* kTable, size_t kCount, bool kExtremes>
void FixedKdop(D d, const PointsView& v, const NormalSet& normals, internal::KdopRaw& raw, bool* maybe_nonfinite) {
  using T = hn::TFromD<D>;
  const size_t N = hn::Lanes(d);
  const T x0 = static_cast<T>(raw.origin.x), y0 = static_cast<T>(raw.origin.y), z0 = static_cast<T>(raw.origin.z);
  raw.min.resize(kCount);
  raw.max.resize(kCount);
  using Sink = FixedSink<D, kTable, kCount, kExtremes>;
  constexpr bool kPrefix = kExtremes && !Sink::kGrouped;
  ExtremeTrack<T> track(kExtremes && !kPrefix ? kCount : 0, N, kPrefix ? PrefixShift(v.size()) : BlockShift(v.size()),
                        3);
  if constexpr (kPrefix) track.RecordPrefix(v.size(), N, kCount);
  if constexpr (kExtremes) track.RecordBoxes(v.size(), N, Sink::kGrouped ? track.shift : kBoxShift);
  Sink sink(d, x0, y0, z0, &track);
  const size_t vectors = StreamPoints<Sink::kPaired>(d, v, sink);
  sink.Finish(d);
  *maybe_nonfinite = !hn::AllTrue(d, hn::Eq(sink.probe, hn::Zero(d)));
  if constexpr (kExtremes) {
    if (vectors % track.BoxVectors() != 0) sink.FlushBox(d, track.BoxOf(vectors));
    if (vectors % track.BlockVectors() != 0) sink.Flush(d, track.BlockOf(vectors));
    if constexpr (kPrefix) {
      ResolvePrefix(d, v, normals.eval(), track, raw);
    } else {
      std::vector<char> axis(kCount);
      for (size_t i = 0; i < kCount; ++i) axis[i] = i < 3;
      ResolveExtremes<T>(v, normals.eval(), axis, track, N, raw);
    }
    ResolveAxesFromBoxes(d, v, track, raw);
    internal::LaneBoxes boxes;
    boxes.points = v.size(), boxes.lanes = N, boxes.box_vectors = track.BoxVectors(), boxes.target = HWY_TARGET;
    boxes.values = track.box_values;
    if constexpr (sizeof(T) == 4) boxes.f = std::move(track.boxes);
    else boxes.d = std::move(track.boxes);
    raw.lane_boxes.push_back(std::move(boxes));
  } else {
    sink.ReduceAll(d, raw, std::make_index_sequence<kCount>());
  }
  for (int c = 0; c < 3; ++c) raw.box.lo[c] = raw.min[c], raw.box.hi[c] = raw.max[c];
}

// ------------------------------------------------------------------ entries

template <typename T>
void KdopRawT(const PointsView& v, const NormalSet& normals, bool extremes, internal::KdopRaw* raw, bool* bad) {
  const hn::ScalableTag<T> d;
  if (!normals.is_fixed()) return CustomKdop(d, v, normals, extremes, *raw, bad);
  switch (normals.fixed_k()) {
#define BVKIT_FIXED_CASE(K, TABLE, COUNT)                                                  \
  case K:                                                                                  \
    return extremes ? FixedKdop<decltype(d), TABLE, COUNT, true>(d, v, normals, *raw, bad) \
                    : FixedKdop<decltype(d), TABLE, COUNT, false>(d, v, normals, *raw, bad);
    BVKIT_FIXED_CASE(6, kNormals98, 3)
    BVKIT_FIXED_CASE(14, kNormals98, 7)
    BVKIT_FIXED_CASE(18, kNormals18, 9)
    BVKIT_FIXED_CASE(26, kNormals98, 13)
    BVKIT_FIXED_CASE(98, kNormals98, 49)
#undef BVKIT_FIXED_CASE
    default: return CustomKdop(d, v, normals, extremes, *raw, bad);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_KDOP_KERNELS_INL_H_
