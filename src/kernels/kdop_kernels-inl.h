// Per-target k-DOP and AABB passes; included once per target by
// kdop_kernels.cc (foreach_target.h). See kdop_kernels.h for the contract.
//
// Plain passes keep one min and one max vector per direction in registers.
// Passes with extremes find, per bound, the first block (BlockShift: 8 or 32
// vectors) where a lane reached it; afterwards only the lanes that reached it
// there are rescanned in scalar to find the earliest point attaining it, which
// gives exactly the reference's lowest-index tie rule. Fixed sets that keep
// their accumulators in registers store them after every block (prefix
// bounds: one store per bound a block), and the first block reaching a bound
// is then found by a scan (a binary search beyond kLinearBlocks); grouped and
// custom sets merge each block into per-lane running bounds and the block of
// their last strict improvement (a compare and two blends per bound a block).
// Fixed sets track the axes otherwise: every 2^kBoxShift vectors their
// accumulators, the box block's per-lane exact boxes, are stored as they are
// (six vector stores; KdopRaw::lane_boxes, which let a growth or far-point
// pass skip the blocks its filter clears), and the axes' extremes are then
// resolved from those boxes.
#if defined(BVKIT_KDOP_KERNELS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_KDOP_KERNELS_INL_H_
#undef BVKIT_KDOP_KERNELS_INL_H_
#else
#define BVKIT_KDOP_KERNELS_INL_H_
#endif

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "core/kdop_raw.h"
#include "hwy/aligned_allocator.h"
#include "hwy/highway.h"
#include "kernels/stream-inl.h"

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

/// acc + A * q for A in {+-1, +-2}, as an addition or subtraction: IEEE
/// defines a - b as a + (-b), so this equals the reference's sum exactly.
template <int A, class V>
HWY_INLINE V AddTerm(V acc, V q) {
  static_assert(A == 1 || A == -1 || A == 2 || A == -2);
  if constexpr (A == 1) return hn::Add(acc, q);
  if constexpr (A == -1) return hn::Sub(acc, q);
  if constexpr (A == 2) return hn::Add(acc, hn::Add(q, q));
  if constexpr (A == -2) return hn::Sub(acc, hn::Add(q, q));
}

template <int A, class V>
HWY_INLINE V FirstTerm(V q) {
  static_assert(A == 1 || A == 2, "the tables' first non-zero component is positive");
  if constexpr (A == 1) return q;
  if constexpr (A == 2) return hn::Add(q, q);
}

/// The reference's ProjectInt: zero terms skipped, summed x, y, z.
template <int A, int B, int C, class V>
HWY_INLINE V ProjectInt(V x, V y, V z) {
  if constexpr (A != 0) {
    const V s = FirstTerm<A>(x);
    const V t = [&] { if constexpr (B != 0) return AddTerm<B>(s, y); else return s; }();
    if constexpr (C != 0) return AddTerm<C>(t, z); else return t;
  } else if constexpr (B != 0) {
    const V t = FirstTerm<B>(y);
    if constexpr (C != 0) return AddTerm<C>(t, z); else return t;
  } else {
    return FirstTerm<C>(z);
  }
}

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
  HWY_INLINE void StoreBox(D d, size_t box, hn::Vec<D> lx, hn::Vec<D> ly, hn::Vec<D> lz, hn::Vec<D> hx,
                           hn::Vec<D> hy, hn::Vec<D> hz) {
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

/// The scalar projection of sequence point k: ((e.x qx + e.y qy) + e.z qz),
/// the custom sets' expression and, since products by 0, +-1 and +-2 are
/// exact, the fixed sets' value too. `e` holds the coefficients in T
/// (Coefficients: converted once per bound, not per point).
template <typename T>
HWY_INLINE T ProjectScalar(const PointsView& v, size_t k, const T (&e)[3], bool axis, T ox, T oy, T oz) {
  const size_t i = v.BufferIndex(k);
  T x = LoadScalar<T>(v.base[0], i, v.stride), y = LoadScalar<T>(v.base[1], i, v.stride),
    z = LoadScalar<T>(v.base[2], i, v.stride);
  if (!axis) x = x - ox, y = y - oy, z = z - oz;
  return (e[0] * x + e[1] * y) + e[2] * z;
}
template <typename T>
struct Coefficients {
  T e[3];
  explicit Coefficients(const Vec3& v) : e{static_cast<T>(v.x), static_cast<T>(v.y), static_cast<T>(v.z)} {}
};

/// The earliest sequence position attaining a bound in a block of `vectors`
/// vectors of `lanes` points from `begin`, looking only at the candidate
/// lanes (ascending): sequence order is vector, then lane. Positions from n
/// on (the tail's padding) are skipped; 0 when none attains it.
template <class Attains>
HWY_INLINE size_t EarliestInBlock(size_t begin, size_t vectors, size_t lanes, const size_t* candidates,
                                  size_t count, size_t n, const Attains& attains) {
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
      const size_t found = EarliestInBlock(block * block_points, block_vectors, lanes, candidates, count, n,
                                           [&](size_t k) {
                                             return ProjectScalar<T>(v, k, c.e, axis[dir], ox, oy, oz) == value;
                                           });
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
void ResolveAxesFromBoxes(D d, const PointsView& v, const ExtremeTrack<hn::TFromD<D>>& track,
                          internal::KdopRaw& raw) {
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
      found = EarliestInBlock(first * block_vectors * N, block_vectors, N, candidates, count, n, [&](size_t k) {
        return ProjectScalar<T>(v, k, c.e, false, ox, oy, oz) == value;
      });
    }
    (is_min ? raw.argmin : raw.argmax)[dir] = found;
    (is_min ? raw.min : raw.max)[dir] = static_cast<double>(value);
  }
}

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

// ---------------------------------------------------------------- fixed sets

/// Accumulators a group of FixedSink may keep in registers: 8 on targets
/// with 16 vector registers (SSE4, AVX2), 26 on AVX-512 (32), where only the
/// 98-DOP groups (kGrouped): in one pass its 98 accumulators spilled on
/// every vector. Grouping the 18- and 26-DOP there as well did not pay
/// (docs/tuning.md).
inline constexpr size_t kRegisterAccumulators =
    (HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_SSE4 || HWY_TARGET == HWY_SSSE3) ? 8
    : (HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL)                        ? 26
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
    (GroupPass<G * kCount / kGroups>(
         d, std::make_index_sequence<(G + 1) * kCount / kGroups - G * kCount / kGroups>()),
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
    ((raw.min[Dir] = hn::GetLane(hn::MinOfLanes(d, mn[Dir])),
      raw.max[Dir] = hn::GetLane(hn::MaxOfLanes(d, mx[Dir]))),
     ...);
  }
};

template <class D, const IntNormal* kTable, size_t kCount, bool kExtremes>
void FixedKdop(D d, const PointsView& v, const NormalSet& normals, internal::KdopRaw& raw, bool* maybe_nonfinite) {
  using T = hn::TFromD<D>;
  const size_t N = hn::Lanes(d);
  const T x0 = static_cast<T>(raw.origin.x), y0 = static_cast<T>(raw.origin.y), z0 = static_cast<T>(raw.origin.z);
  raw.min.resize(kCount);
  raw.max.resize(kCount);
  using Sink = FixedSink<D, kTable, kCount, kExtremes>;
  constexpr bool kPrefix = kExtremes && !Sink::kGrouped;
  ExtremeTrack<T> track(kExtremes && !kPrefix ? kCount : 0, N,
                        kPrefix ? PrefixShift(v.size()) : BlockShift(v.size()), 3);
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
    if constexpr (sizeof(T) == 4) boxes.f = std::move(track.boxes); else boxes.d = std::move(track.boxes);
    raw.lane_boxes.push_back(std::move(boxes));
  } else {
    sink.ReduceAll(d, raw, std::make_index_sequence<kCount>());
  }
  for (int c = 0; c < 3; ++c) raw.box.lo[c] = raw.min[c], raw.box.hi[c] = raw.max[c];
}

// --------------------------------------------------------------- custom sets

/// Any normal set: coefficients and bounds live in memory; the three axes
/// are always tracked first (they give the box the error bound needs).
template <class D>
void CustomKdop(D d, const PointsView& v, const NormalSet& normals, bool extremes, internal::KdopRaw& raw,
                bool* maybe_nonfinite) {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  const size_t N = hn::Lanes(d);
  const size_t m = normals.size() + 3;
  std::vector<Vec3> eval = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  eval.insert(eval.end(), normals.eval().begin(), normals.eval().end());
  std::vector<char> axis(m);
  std::vector<T> a(m), b(m), c(m);
  for (size_t i = 0; i < m; ++i) {
    a[i] = static_cast<T>(eval[i].x), b[i] = static_cast<T>(eval[i].y), c[i] = static_cast<T>(eval[i].z);
    axis[i] = internal::IsAxis(eval[i]);
  }
  const T x0 = static_cast<T>(raw.origin.x), y0 = static_cast<T>(raw.origin.y), z0 = static_cast<T>(raw.origin.z);
  ExtremeTrack<T> track(extremes ? m : 0, N, BlockShift(v.size()));
  auto mn_mem = hwy::AllocateAligned<T>(m * N), mx_mem = hwy::AllocateAligned<T>(m * N);
  auto reset = [&] {
    std::fill(mn_mem.get(), mn_mem.get() + m * N, std::numeric_limits<T>::infinity());
    std::fill(mx_mem.get(), mx_mem.get() + m * N, -std::numeric_limits<T>::infinity());
  };
  reset();
  struct Sink {
    D d;
    const std::vector<T>&a, &b, &c;
    const std::vector<char>& axis;
    T* mn;
    T* mx;
    V ox, oy, oz, probe;
    size_t m, N;
    bool extremes;
    ExtremeTrack<T>* track;
    decltype(reset)& reset_fn;
    HWY_INLINE void Add(D, V x, V y, V z, size_t vi) {
      const V qx = hn::Sub(x, ox), qy = hn::Sub(y, oy), qz = hn::Sub(z, oz);
      probe = AddNonFiniteProbe(d, probe, hn::Add(hn::Add(x, y), z));
      for (size_t i = 0; i < m; ++i) {
        const V px = axis[i] ? x : qx, py = axis[i] ? y : qy, pz = axis[i] ? z : qz;
        const V p = hn::Add(hn::Add(hn::Mul(hn::Set(d, a[i]), px), hn::Mul(hn::Set(d, b[i]), py)),
                            hn::Mul(hn::Set(d, c[i]), pz));
        hn::Store(hn::Min(hn::Load(d, mn + i * N), p), d, mn + i * N);
        hn::Store(hn::Max(hn::Load(d, mx + i * N), p), d, mx + i * N);
      }
      if (extremes && track->EndsBlock(vi)) Flush(track->BlockOf(vi));
    }
    void Flush(size_t block) {
      for (size_t i = 0; i < m; ++i) track->Merge(d, i, hn::Load(d, mn + i * N), hn::Load(d, mx + i * N), block);
      reset_fn();
    }
  } sink{d, a, b, c, axis, mn_mem.get(), mx_mem.get(), hn::Set(d, x0), hn::Set(d, y0), hn::Set(d, z0),
         hn::Zero(d), m, N, extremes, &track, reset};
  const size_t vectors = StreamPoints(d, v, sink);
  *maybe_nonfinite = !hn::AllTrue(d, hn::Eq(sink.probe, hn::Zero(d)));
  std::vector<double> all_min(m), all_max(m);
  if (extremes) {
    if (vectors % track.BlockVectors() != 0) sink.Flush(track.BlockOf(vectors));
    internal::KdopRaw box_part;
    box_part.origin = raw.origin;
    box_part.min.resize(m);
    box_part.max.resize(m);
    ResolveExtremes<T>(v, eval, axis, track, N, box_part);
    for (int k = 0; k < 3; ++k) raw.box.lo[k] = box_part.min[k], raw.box.hi[k] = box_part.max[k];
    raw.min.assign(box_part.min.begin() + 3, box_part.min.end());
    raw.max.assign(box_part.max.begin() + 3, box_part.max.end());
    raw.argmin.assign(box_part.argmin.begin() + 3, box_part.argmin.end());
    raw.argmax.assign(box_part.argmax.begin() + 3, box_part.argmax.end());
    return;
  }
  for (size_t i = 0; i < m; ++i) {
    all_min[i] = hn::GetLane(hn::MinOfLanes(d, hn::Load(d, mn_mem.get() + i * N)));
    all_max[i] = hn::GetLane(hn::MaxOfLanes(d, hn::Load(d, mx_mem.get() + i * N)));
  }
  for (int k = 0; k < 3; ++k) raw.box.lo[k] = all_min[k], raw.box.hi[k] = all_max[k];
  raw.min.assign(all_min.begin() + 3, all_min.end());
  raw.max.assign(all_max.begin() + 3, all_max.end());
}

// ------------------------------------------------------------------ entries

template <typename T>
void KdopRawT(const PointsView& v, const NormalSet& normals, bool extremes, internal::KdopRaw* raw, bool* bad) {
  const hn::ScalableTag<T> d;
  if (!normals.is_fixed()) return CustomKdop(d, v, normals, extremes, *raw, bad);
  switch (normals.fixed_k()) {
#define BVKIT_FIXED_CASE(K, TABLE, COUNT)                                          \
  case K:                                                                          \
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
