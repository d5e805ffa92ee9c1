// Per-target resolve of a pass with extremes: from what ExtremeTrack
// recorded (extremes_track-inl.h) to each bound's earliest attaining point,
// projecting only the candidate lanes of one block per bound.
#if defined(BVKIT_EXTREMES_RESOLVE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_EXTREMES_RESOLVE_INL_H_
#undef BVKIT_EXTREMES_RESOLVE_INL_H_
#else
#define BVKIT_EXTREMES_RESOLVE_INL_H_
#endif

#include <algorithm>
#include <limits>
#include <vector>

#include "base/kdop_raw.h"
#include "hwy/highway.h"
#include "kernels/extremes_track-inl.h"
#include "kernels/kdop_project-inl.h"
#include "kernels/stream-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// The earliest sequence position attaining a bound in a block of `vectors`
/// vectors of `lanes` points from `begin`, looking only at the candidate
/// lanes (ascending): sequence order is vector, then lane. Positions from n
/// on (the tail's padding) are skipped; 0 when none attains it.
template <class Attains>
HWY_INLINE size_t EarliestInBlock(size_t begin, size_t vectors, size_t lanes, const size_t* candidates, size_t count,
                                  size_t n, const Attains& attains) {
  for (size_t j = 0; j < vectors; ++j) {
    for (size_t c = 0; c < count; ++c) {
      const size_t k = begin + j * lanes + candidates[c];
      if (k < n && attains(k)) return k;
    }
  }
  return 0;
}

/// The lanes set in `hit`, ascending, into `candidates`; returns their count.
template <class D>
HWY_INLINE size_t CandidateLanes(D d, hn::Mask<D> hit, size_t* candidates) {
  using T = hn::TFromD<D>;
  HWY_ALIGN T hit_lanes[HWY_MAX_BYTES / sizeof(T)];
  hn::Store(hn::VecFromMask(d, hit), d, hit_lanes);
  size_t count = 0;
  for (size_t l = 0; l < hn::Lanes(d); ++l) {
    if (hit_lanes[l] != T(0)) candidates[count++] = l;
  }
  return count;
}

/// Finds, per direction, the earliest point attaining each bound. The
/// tracking names, per lane, the first block where that lane reached its
/// extreme; the earliest block over the lanes attaining the bound holds the
/// answer, and in it only those lanes can attain it (a lane that reached the
/// bound later, or never, did not there). So only their positions in that
/// block (one per vector) are projected, in sequence order (vector, then
/// lane), instead of the whole block. (The tail's padding repeats point 0,
/// which then attains the bound itself in block 0, lane 0, and comes first.)
/// Only the tracked directions are resolved (fixed sets: the axes are left
/// to ResolveAxesFromBoxes).
template <typename T>
void ResolveExtremes(const PointsView& v, const std::vector<Vec3>& eval, const std::vector<char>& axis,
                     const ExtremeTrack<T>& track, size_t lanes, internal::KdopRaw& raw) {
  using I = typename ExtremeTrack<T>::I;
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(T);
  const size_t block_vectors = track.BlockVectors();
  const size_t n = v.size(), block_points = block_vectors * lanes;
  const T ox = static_cast<T>(raw.origin.x), oy = static_cast<T>(raw.origin.y), oz = static_cast<T>(raw.origin.z);
  const size_t m = raw.min.size();
  raw.argmin.assign(m, 0);
  raw.argmax.assign(m, 0);
  for (size_t dir = track.first; dir < track.end; ++dir) {
    for (int side = 0; side < 2; ++side) {
      const T* run = (side == 0 ? track.run_min : track.run_max).get() + (dir - track.first) * lanes;
      const I* blk = (side == 0 ? track.blk_min : track.blk_max).get() + (dir - track.first) * lanes;
      T value;
      size_t block;
      ExtremeTrack<T>::Reduce(run, blk, lanes, side == 0, &value, &block);
      size_t candidates[kMaxLanes], count = 0;
      for (size_t l = 0; l < lanes; ++l) {
        if (run[l] == value && static_cast<size_t>(blk[l]) == block) candidates[count++] = l;
      }
      const Coefficients<T> c(eval[dir]);
      const size_t found =
          EarliestInBlock(block * block_points, block_vectors, lanes, candidates, count, n,
                          [&](size_t k) { return ProjectScalar<T>(v, k, c.e, axis[dir], ox, oy, oz) == value; });
      (side == 0 ? raw.argmin : raw.argmax)[dir] = found;
      (side == 0 ? raw.min : raw.max)[dir] = static_cast<double>(value);
    }
  }
}

/// The axes' extremes (directions 0, 1, 2) from the lane boxes: the bound is
/// the extreme over every box block's lanes, and the earliest box block
/// with a lane attaining it holds the earliest point attaining it (a lane's
/// bound is attained by one of its points; the tail's padding repeats point
/// 0, in block 0), which a scan of that block then finds.
template <class D>
void ResolveAxesFromBoxes(D d, const PointsView& v, const ExtremeTrack<hn::TFromD<D>>& track, internal::KdopRaw& raw) {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  const size_t N = hn::Lanes(d), n = v.size(), box_points = track.BoxVectors() * N;
  const size_t count = track.box_values / (6 * N);
  const T* boxes = track.boxes.get();
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(T);
  if (count == 0) {  // no points: the empty bounds, as the tracking gives them
    for (int a = 0; a < 3; ++a) raw.min[a] = std::numeric_limits<double>::infinity(), raw.max[a] = -raw.min[a];
    return;
  }
  // One sweep for the six bounds (lo x, y, z, hi x, y, z: a box block's layout).
  V run[6];
  for (size_t j = 0; j < 6; ++j) run[j] = hn::LoadU(d, boxes + j * N);
  for (size_t box = 1; box < count; ++box) {
    const T* b = boxes + 6 * N * box;
    for (size_t j = 0; j < 3; ++j) run[j] = hn::Min(run[j], hn::LoadU(d, b + j * N));
    for (size_t j = 3; j < 6; ++j) run[j] = hn::Max(run[j], hn::LoadU(d, b + j * N));
  }
  for (size_t j = 0; j < 6; ++j) {
    const int a = static_cast<int>(j % 3);
    const T value = hn::GetLane(j < 3 ? hn::MinOfLanes(d, run[j]) : hn::MaxOfLanes(d, run[j]));
    const V wanted = hn::Set(d, value);
    size_t box = 0;
    auto hit = hn::FirstN(d, 0);
    for (; box < count; ++box) {
      hit = hn::Eq(hn::LoadU(d, boxes + 6 * N * box + j * N), wanted);
      if (!hn::AllFalse(d, hit)) break;
    }
    // Only the lanes whose box attains the bound hold points attaining it:
    // their positions in the block (one per vector), in sequence order.
    size_t candidates[kMaxLanes];
    const size_t hits = CandidateLanes(d, hit, candidates);
    // (No box attains it only for NaN input, which the probe rejects: then
    // box == count and the block starts past the points.)
    const size_t found = EarliestInBlock(box * box_points, track.BoxVectors(), N, candidates, hits, n, [&](size_t k) {
      return LoadScalar<T>(v.base[a], v.BufferIndex(k), v.stride) == value;
    });
    (j < 3 ? raw.argmin : raw.argmax)[a] = found;
    (j < 3 ? raw.min : raw.max)[a] = static_cast<double>(value);
  }
}

/// Up to this many blocks ResolvePrefix scans for a bound's first block
/// instead of bisecting: the scan's loads are independent, where each step
/// of a bisection waits for the load before it. Past 128 blocks a longer
/// scan gained nothing (docs/tuning.md).
inline constexpr size_t kLinearBlocks = 128;
/// The coarse step of ResolvePrefix's scan, before the block-by-block one:
/// about a third of the iterations (docs/tuning.md).
inline constexpr size_t kScanStride = 8;

/// The tracked directions' bounds and earliest points from prefix bounds.
/// The last block's record holds each bound's lanes. A lane's record, once
/// equal to the bound, stays equal (its running extreme cannot pass the
/// bound), so the first block where a lane reaches it is found by a scan or
/// a binary search; in that block only the lanes that reach it there can
/// hold the earliest point attaining it (EarliestInBlock).
template <class D>
void ResolvePrefix(D d, const PointsView& v, const std::vector<Vec3>& eval, const ExtremeTrack<hn::TFromD<D>>& track,
                   internal::KdopRaw& raw) {
  using T = hn::TFromD<D>;
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(T);
  const size_t N = hn::Lanes(d), n = v.size(), blocks = track.prefix_blocks, slots = track.PrefixSlots();
  const size_t block_vectors = track.BlockVectors();
  const T ox = static_cast<T>(raw.origin.x), oy = static_cast<T>(raw.origin.y), oz = static_cast<T>(raw.origin.z);
  raw.argmin.assign(raw.min.size(), 0);
  raw.argmax.assign(raw.max.size(), 0);
  for (size_t slot = 0; slot < slots; ++slot) {
    const size_t dir = track.first + slot / 2;
    const bool is_min = slot % 2 == 0;
    T value = is_min ? std::numeric_limits<T>::infinity() : -std::numeric_limits<T>::infinity();
    size_t found = 0;  // no points: the empty bound, position 0
    if (blocks != 0) {
      const auto record = [&](size_t b) { return hn::Load(d, track.prefix.get() + (b * slots + slot) * N); };
      value = hn::GetLane(is_min ? hn::MinOfLanes(d, record(blocks - 1)) : hn::MaxOfLanes(d, record(blocks - 1)));
      const hn::Vec<D> wanted = hn::Set(d, value);
      size_t first = 0;
      if (blocks <= kLinearBlocks) {
        // Independent loads and a mispredicted exit per loop, where each step of
        // the binary search below waits for the load before it. (Bounded:
        // a NaN bound, which the probe rejects later, equals no record.)
        // Every kScanStride-th block first: records only ever reach the
        // bound and stay there, so a stride whose last block misses it
        // misses it throughout.
        while (first + kScanStride < blocks && hn::AllFalse(d, hn::Eq(record(first + kScanStride - 1), wanted))) {
          first += kScanStride;
        }
        while (first + 1 < blocks && hn::AllFalse(d, hn::Eq(record(first), wanted))) ++first;
      } else {
        // The first block reaching it is in [first, first + len): halve the
        // range without a branch on the data (a selected add, a fixed count).
        for (size_t len = blocks; len > 1;) {
          const size_t half = len / 2;
          first += hn::AllFalse(d, hn::Eq(record(first + half - 1), wanted)) ? half : 0;
          len -= half;
        }
      }
      size_t candidates[kMaxLanes];
      const size_t count = CandidateLanes(d, hn::Eq(record(first), wanted), candidates);
      const Coefficients<T> c(eval[dir]);
      found = EarliestInBlock(first * block_vectors * N, block_vectors, N, candidates, count, n,
                              [&](size_t k) { return ProjectScalar<T>(v, k, c.e, false, ox, oy, oz) == value; });
    }
    (is_min ? raw.argmin : raw.argmax)[dir] = found;
    (is_min ? raw.min : raw.max)[dir] = static_cast<double>(value);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_EXTREMES_RESOLVE_INL_H_
