// Per-target tracking of where a pass with extremes reached its bounds.
//
// Plain passes keep one min and one max vector per direction in registers.
// Passes with extremes find, per bound, the first block (BlockShift: 8 or 32
// vectors) where a lane reached it; afterwards only the lanes that reached it
// there are rescanned in scalar to find the earliest point attaining it, which
// gives exactly the reference's lowest-index tie rule (extremes_resolve-inl.h).
// Fixed sets that keep their accumulators in registers store them after every
// block (prefix bounds: one store per bound a block), and the first block
// reaching a bound is then found by a scan (a binary search beyond
// kLinearBlocks); grouped and custom sets merge each block into per-lane
// running bounds and the block of their last strict improvement (a compare
// and two blends per bound a block). Fixed sets track the axes otherwise:
// every 2^kBoxShift vectors their accumulators, the box block's per-lane exact
// boxes, are stored as they are (six vector stores; KdopRaw::lane_boxes, which
// let a growth or far-point pass skip the blocks its filter clears), and the
// axes' extremes are then resolved from those boxes.
#if defined(BVKIT_EXTREMES_TRACK_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_EXTREMES_TRACK_INL_H_
#undef BVKIT_EXTREMES_TRACK_INL_H_
#else
#define BVKIT_EXTREMES_TRACK_INL_H_
#endif

#include <algorithm>
#include <cstddef>
#include <limits>
#include <memory>

#include "hwy/aligned_allocator.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// log2 of the vectors per tracked block. A merge costs about 15 operations
/// per direction (against ~4 per vector of the pass), so long passes take 32
/// vectors; the resolve projects up to a block's vectors per bound, a fixed
/// cost that short passes (in cache, a few microseconds in all) feel, so
/// they take 8 (docs/tuning.md).
inline size_t BlockShift(size_t n) { return n < 16384 ? 3 : 5; }

/// log2 of the vectors per prefix-bounds block: BlockShift's, and 128
/// vectors from 512k points. The records take 2 vectors per direction a
/// block: for the 26-DOP a fifth of the input's size again at 32 vectors, a
/// twentieth at 128, which keeps the stores of passes out of cache small.
inline size_t PrefixShift(size_t n) { return n < (size_t{1} << 19) ? BlockShift(n) : 7; }

/// Vectors per box block of a fixed-set pass with extremes, 2^kBoxShift (128
/// float points on AVX2); the boxes take an eighth of the input's size
/// again. Half of 8 vectors' stores: faster from 100k points, and noise on
/// small sets, where the larger boxes clear fewer points (docs/tuning.md).
inline constexpr size_t kBoxShift = 4;

/// Running per-lane bounds and the block of their last strict improvement,
/// kept in memory (touched once per block), for directions [first, m), or
/// (RecordPrefix) every block's prefix bounds: fixed sets resolve their axes
/// (0, 1, 2) from the lane boxes instead.
template <typename T>
struct ExtremeTrack {
  using I = hwy::MakeSigned<T>;
  // Aligned: the vector code uses aligned loads and stores on these.
  hwy::AlignedFreeUniquePtr<T[]> run_min, run_max;
  hwy::AlignedFreeUniquePtr<I[]> blk_min, blk_max;
  size_t shift;  ///< BlockShift of the pass
  size_t mask;   ///< vectors per block - 1, kept for the per-vector test
  size_t first;  ///< the first tracked direction
  size_t end;    ///< one past the last
  ExtremeTrack(size_t m, size_t lanes, size_t block_shift, size_t first_tracked = 0)
      : shift(block_shift), mask((size_t{1} << block_shift) - 1), first(first_tracked), end(m) {
    if (m <= first) return;  // plain passes (and the 6-DOP's axes) track nothing
    const size_t count = (m - first) * lanes;
    run_min = hwy::AllocateAligned<T>(count), run_max = hwy::AllocateAligned<T>(count);
    blk_min = hwy::AllocateAligned<I>(count), blk_max = hwy::AllocateAligned<I>(count);
    for (size_t i = 0; i < count; ++i) {
      run_min[i] = std::numeric_limits<T>::infinity(), run_max[i] = -std::numeric_limits<T>::infinity();
      blk_min[i] = blk_max[i] = 0;
    }
  }

  /// The lane boxes (fixed sets; internal::LaneBoxes): 6 vectors per box
  /// block.
  std::shared_ptr<T[]> boxes;  // not zeroed: every entry is stored once
  size_t box_values = 0, box_shift = 0, box_mask = 0;

  size_t BlockVectors() const { return mask + 1; }

  /// Prefix bounds (fixed sets whose accumulators stay in registers): after
  /// each block, the running lane bounds of every direction in [first, end),
  /// min then max, `2 (end - first)` vectors a block.
  hwy::AlignedFreeUniquePtr<T[]> prefix;
  size_t prefix_blocks = 0;
  /// Switches a track built with m == 0 (no running bounds) to prefix bounds
  /// for directions [first, m) over n points.
  void RecordPrefix(size_t n, size_t lanes, size_t m) {
    end = m;
    prefix_blocks = ((n + lanes - 1) / lanes + mask) >> shift;
    if (prefix_blocks != 0 && PrefixSlots() != 0) {
      prefix = hwy::AllocateAligned<T>(prefix_blocks * PrefixSlots() * lanes);
    }
  }
  size_t PrefixSlots() const { return 2 * (end - first); }
  template <class D>
  HWY_INLINE void StorePrefix(D d, size_t dir, hn::Vec<D> mn, hn::Vec<D> mx, size_t block) {
    const size_t N = hn::Lanes(d);
    T* HWY_RESTRICT r = prefix.get() + (block * PrefixSlots() + 2 * (dir - first)) * N;
    hn::Store(mn, d, r), hn::Store(mx, d, r + N);
  }

  /// Records box blocks of 2^shift vectors for a pass over n points.
  void RecordBoxes(size_t n, size_t lanes, size_t shift) {
    box_shift = shift, box_mask = (size_t{1} << shift) - 1;
    const size_t box_points = lanes << shift;
    box_values = 6 * lanes * ((n + box_points - 1) / box_points);
    if (box_values == 0) return;  // no points (Highway allocates no empty arrays)
    hwy::AlignedFreeUniquePtr<T[]> storage = hwy::AllocateAligned<T>(box_values);
    boxes = std::shared_ptr<T[]>(storage.release(), hwy::AlignedFreer());
  }
  size_t BoxVectors() const { return box_mask + 1; }
  size_t BoxOf(size_t vi) const { return vi >> box_shift; }
  template <class D>
  HWY_INLINE void StoreBox(D d, size_t box, hn::Vec<D> lx, hn::Vec<D> ly, hn::Vec<D> lz, hn::Vec<D> hx, hn::Vec<D> hy,
                           hn::Vec<D> hz) {
    const size_t N = hn::Lanes(d);
    T* HWY_RESTRICT b = boxes.get() + 6 * N * box;
    // Plain stores, not non-temporal ones: the growth pass reads the boxes
    // soon after (docs/tuning.md).
    hn::Store(lx, d, b), hn::Store(ly, d, b + N), hn::Store(lz, d, b + 2 * N);
    hn::Store(hx, d, b + 3 * N), hn::Store(hy, d, b + 4 * N), hn::Store(hz, d, b + 5 * N);
  }
  /// The block holding vector vi, and whether vi is its last vector.
  size_t BlockOf(size_t vi) const { return vi >> shift; }
  bool EndsBlock(size_t vi) const { return (vi & mask) == mask; }

  template <class D>
  HWY_INLINE void Merge(D d, size_t dir, hn::Vec<D> bmin, hn::Vec<D> bmax, size_t block) {
    const hn::RebindToSigned<D> di;
    const size_t N = hn::Lanes(d);
    const size_t at = (dir - first) * N;
    T* rmin = run_min.get() + at;
    T* rmax = run_max.get() + at;
    I* kmin = blk_min.get() + at;
    I* kmax = blk_max.get() + at;
    const auto vb = hn::Set(di, static_cast<I>(block));
    const auto rn = hn::Load(d, rmin);
    const auto lt = hn::Lt(bmin, rn);
    hn::Store(hn::IfThenElse(lt, bmin, rn), d, rmin);
    hn::Store(hn::IfThenElse(hn::RebindMask(di, lt), vb, hn::Load(di, kmin)), di, kmin);
    const auto rx = hn::Load(d, rmax);
    const auto gt = hn::Gt(bmax, rx);
    hn::Store(hn::IfThenElse(gt, bmax, rx), d, rmax);
    hn::Store(hn::IfThenElse(hn::RebindMask(di, gt), vb, hn::Load(di, kmax)), di, kmax);
  }

  /// The bound over lanes and the earliest block holding a point attaining it.
  static void Reduce(const T* run, const I* blk, size_t lanes, bool is_min, T* value, size_t* block) {
    T best = run[0];
    for (size_t l = 1; l < lanes; ++l) best = is_min ? std::min(best, run[l]) : std::max(best, run[l]);
    I b = std::numeric_limits<I>::max();
    for (size_t l = 0; l < lanes; ++l) {
      if (run[l] == best) b = std::min(b, blk[l]);
    }
    *value = best;
    *block = static_cast<size_t>(b);
  }
};

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_EXTREMES_TRACK_INL_H_
