// Per-target passes of the oriented boxes; included once per target by
// obb_kernels.cc (foreach_target.h). See obb_kernels.h for the contract.
//
// Pass 1 is the fixed k-DOP sink of kdop_kernels-inl.h (accumulators in
// registers, values only, the same projections) that also reduces the axis
// accumulators every kObbBlockVectors vectors into the block's box, and the
// other directions every kObbSuperBlocks blocks into the super-block's
// extremes. The attainment scan visits, per bound, the super-blocks whose
// own extreme equals it (exact) and in them the blocks whose box corner can
// reach it, along that one direction. The final pass tests the block boxes
// a vector of blocks at a time and streams only the runs of blocks that can
// widen its bounds, with 3, 6 or 9 accumulator pairs in registers.
#if defined(BVKIT_OBB_KERNELS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_OBB_KERNELS_INL_H_
#undef BVKIT_OBB_KERNELS_INL_H_
#else
#define BVKIT_OBB_KERNELS_INL_H_
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "bvkit/normal_sets.h"
#include "hwy/highway.h"
#include "kernels/kdop_kernels-inl.h"
#include "kernels/obb_kernels.h"
#include "kernels/stream-inl.h"
#include "parallel/chunks.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// Vectors per block: 128 float points on AVX-512, 64 on AVX2 (measured: 4
/// prunes slightly more but costs pass 1 a tenth more).
inline constexpr size_t kObbBlockVectors = 8;

template <typename T>
HWY_INLINE std::vector<T>& BlockStore(ObbBlocks& b) {
  if constexpr (sizeof(T) == 4) return b.f;
  else return b.d;
}
template <typename T>
HWY_INLINE const std::vector<T>& BlockStore(const ObbBlocks& b) {
  if constexpr (sizeof(T) == 4) return b.f;
  else return b.d;
}

// ------------------------------------------------------------------ pass 1

/// Blocks per super-block: the k-DOP's other directions are reduced per
/// super-block (64 vectors), the axes per block.
inline constexpr size_t kObbSuperBlocks = 8;

template <class D, size_t kCount>
struct BlocksSink {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  static constexpr const IntNormal* kTable = kNormals98;

  V ox, oy, oz, probe;
  V mn[kCount], mx[kCount];
  T* box;  // 6 arrays of `stride`
  T* sup;  // 2 kCount arrays of `sup_stride`: min of direction d, then max
  size_t stride, sup_stride;

  template <size_t... Dir>
  HWY_INLINE void ResetFrom(D d, size_t first, std::index_sequence<Dir...>) {
    ((Dir >= first ? (mn[Dir] = hn::Set(d, std::numeric_limits<T>::infinity()),
                      mx[Dir] = hn::Set(d, -std::numeric_limits<T>::infinity()))
                   : mn[Dir]),
     ...);
  }
  template <size_t... Dir>
  HWY_INLINE void Update(D d, V x, V y, V z, std::index_sequence<Dir...> dirs) {
    const V qx = hn::Sub(x, ox), qy = hn::Sub(y, oy), qz = hn::Sub(z, oz);
    UpdateBounds<kTable, true>(d, x, y, z, qx, qy, qz, mn, mx, probe, dirs);  // kNormals98: (1, 1, 1) is 3
  }
  HWY_INLINE void Add(D d, V x, V y, V z, size_t vi) {
    Update(d, x, y, z, std::make_index_sequence<kCount>());
    if (vi % kObbBlockVectors == kObbBlockVectors - 1) FlushBlock(d, vi / kObbBlockVectors);
    if (vi % (kObbBlockVectors * kObbSuperBlocks) == kObbBlockVectors * kObbSuperBlocks - 1) {
      FlushSuper(d, vi / (kObbBlockVectors * kObbSuperBlocks));
    }
  }
  /// The block's box from the axis accumulators, which then restart.
  HWY_INLINE void FlushBlock(D d, size_t block) {
    box[block] = hn::GetLane(hn::MinOfLanes(d, mn[0]));
    box[stride + block] = hn::GetLane(hn::MinOfLanes(d, mn[1]));
    box[2 * stride + block] = hn::GetLane(hn::MinOfLanes(d, mn[2]));
    box[3 * stride + block] = hn::GetLane(hn::MaxOfLanes(d, mx[0]));
    box[4 * stride + block] = hn::GetLane(hn::MaxOfLanes(d, mx[1]));
    box[5 * stride + block] = hn::GetLane(hn::MaxOfLanes(d, mx[2]));
    ResetFrom(d, 0, std::make_index_sequence<3>());
  }
  template <size_t... Dir>
  HWY_INLINE void FlushSuperDirs(D d, size_t s, std::index_sequence<Dir...>) {
    ((sup[(3 + Dir) * sup_stride + s] = hn::GetLane(hn::MinOfLanes(d, mn[3 + Dir])),
      sup[(kCount + 3 + Dir) * sup_stride + s] = hn::GetLane(hn::MaxOfLanes(d, mx[3 + Dir]))),
     ...);
  }
  /// The super-block's extremes of the non-axis directions (its blocks' boxes
  /// give the axes later).
  HWY_INLINE void FlushSuper(D d, size_t s) {
    FlushSuperDirs(d, s, std::make_index_sequence<kCount - 3>());
    ResetFrom(d, 3, std::make_index_sequence<kCount>());
  }
};

template <class D, size_t kCount>
void KdopBlocks(D d, const PointsView& v, const Vec3& origin, internal::KdopRaw& raw, ObbBlocks& blocks,
                bool* maybe_nonfinite) {
  using T = hn::TFromD<D>;
  const size_t N = hn::Lanes(d), n = v.size();
  raw.origin = origin;
  raw.min.assign(kCount, std::numeric_limits<double>::infinity());
  raw.max.assign(kCount, -std::numeric_limits<double>::infinity());
  raw.argmin.clear(), raw.argmax.clear();
  *maybe_nonfinite = false;
  blocks.block_points = kObbBlockVectors * N;
  blocks.super_blocks = kObbSuperBlocks;
  blocks.directions = kCount;
  blocks.count = (n + blocks.block_points - 1) / blocks.block_points;
  blocks.stride = (blocks.count + 15) / 16 * 16;
  blocks.super_count = (blocks.count + kObbSuperBlocks - 1) / kObbSuperBlocks;
  blocks.super_stride = (blocks.super_count + 15) / 16 * 16;
  std::vector<T>& store = BlockStore<T>(blocks);
  store.resize(6 * blocks.stride + 2 * kCount * blocks.super_stride);
  if (n == 0) return;
  T* box = store.data();
  T* sup = box + 6 * blocks.stride;
  BlocksSink<D, kCount> sink;
  sink.ox = hn::Set(d, static_cast<T>(origin.x)), sink.oy = hn::Set(d, static_cast<T>(origin.y));
  sink.oz = hn::Set(d, static_cast<T>(origin.z)), sink.probe = hn::Zero(d);
  sink.ResetFrom(d, 0, std::make_index_sequence<kCount>());
  sink.box = box, sink.sup = sup, sink.stride = blocks.stride, sink.sup_stride = blocks.super_stride;
  const size_t vectors = StreamPoints(d, v, sink);
  *maybe_nonfinite = !hn::AllTrue(d, hn::Eq(sink.probe, hn::Zero(d)));
  if (vectors % kObbBlockVectors != 0) sink.FlushBlock(d, vectors / kObbBlockVectors);
  if (vectors % (kObbBlockVectors * kObbSuperBlocks) != 0) {
    sink.FlushSuper(d, vectors / (kObbBlockVectors * kObbSuperBlocks));
  }
  // Padding: copies of block 0 and super-block 0.
  for (int a = 0; a < 6; ++a) {
    for (size_t b = blocks.count; b < blocks.stride; ++b) box[a * blocks.stride + b] = box[a * blocks.stride];
  }
  // The super-blocks' axis extremes, from their blocks' boxes.
  for (size_t sb = 0; sb < blocks.super_count; ++sb) {
    const size_t b0 = sb * kObbSuperBlocks, b1 = std::min(blocks.count, b0 + kObbSuperBlocks);
    for (int c = 0; c < 3; ++c) {
      T lo = box[c * blocks.stride + b0], hi = box[(3 + c) * blocks.stride + b0];
      for (size_t b = b0 + 1; b < b1; ++b) {
        lo = std::min(lo, box[c * blocks.stride + b]), hi = std::max(hi, box[(3 + c) * blocks.stride + b]);
      }
      sup[c * blocks.super_stride + sb] = lo, sup[(kCount + c) * blocks.super_stride + sb] = hi;
    }
  }
  for (size_t a = 0; a < 2 * kCount; ++a) {
    T* row = sup + a * blocks.super_stride;
    for (size_t b = blocks.super_count; b < blocks.super_stride; ++b) row[b] = row[0];
  }
  for (size_t dir = 0; dir < kCount; ++dir) {  // the k-DOP, from the super-blocks'
    auto lo = hn::Set(d, std::numeric_limits<T>::infinity());
    auto hi = hn::Set(d, -std::numeric_limits<T>::infinity());
    for (size_t b = 0; b + N <= blocks.super_stride; b += N) {
      lo = hn::Min(lo, hn::LoadU(d, sup + dir * blocks.super_stride + b));
      hi = hn::Max(hi, hn::LoadU(d, sup + (kCount + dir) * blocks.super_stride + b));
    }
    raw.min[dir] = hn::GetLane(hn::MinOfLanes(d, lo));
    raw.max[dir] = hn::GetLane(hn::MaxOfLanes(d, hi));
  }
  for (int c = 0; c < 3; ++c) raw.box.lo[c] = raw.min[c], raw.box.hi[c] = raw.max[c];
}

// ------------------------------------------------------- attainment scan

/// The lexicographic order of ObbLexLess (x, then y, then z; -0 before +0)
/// as a signed integer order per coordinate: the float's bits, all but the
/// sign flipped for negatives (a total order of the non-NaN floats).
template <class D>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> LexKey(D, hn::Vec<D> v) {
  using T = hn::TFromD<D>;
  using TI = hwy::MakeSigned<T>;
  const hn::RebindToSigned<D> di;
  const auto bits = hn::BitCast(di, v);
  const auto magnitude = hn::Set(di, static_cast<TI>(~(TI{1} << (8 * sizeof(T) - 1))));
  return hn::Xor(bits, hn::And(hn::ShiftRight<8 * sizeof(T) - 1>(bits), magnitude));
}

/// Per lane: whether (x, y, z) comes before (bx, by, bz) in ObbLexLess's order.
template <class D>
HWY_INLINE hn::Mask<D> LexLessLanes(D d, hn::Vec<D> x, hn::Vec<D> y, hn::Vec<D> z, hn::Vec<D> bx, hn::Vec<D> by,
                                    hn::Vec<D> bz) {
  const auto kx = LexKey(d, x), ky = LexKey(d, y), kz = LexKey(d, z);
  const auto bkx = LexKey(d, bx), bky = LexKey(d, by), bkz = LexKey(d, bz);
  const auto less = hn::Or(
      hn::Lt(kx, bkx), hn::And(hn::Eq(kx, bkx), hn::Or(hn::Lt(ky, bky), hn::And(hn::Eq(ky, bky), hn::Lt(kz, bkz)))));
  return hn::RebindMask(d, less);
}

/// Streams the points of a block that may attain `value` along direction
/// Dir (a compile-time normal: the k-DOP kernels' own projection); keeps per
/// lane the lexicographically smallest point attaining it, in registers, so
/// that sets with many ties (points on an axis-aligned face all attain that
/// axis's bound) cost a compare and three blends per vector, not a scalar
/// loop. Finish folds the lanes into *best.
template <class D, size_t Dir>
struct AttainSink {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  static constexpr IntNormal kE = kNormals98[Dir];
  V ox, oy, oz, target;
  V bx, by, bz;      // per lane: the smallest attaining point so far
  hn::Mask<D> seen;  // per lane: whether there is one

  HWY_INLINE V Project(V x, V y, V z) const {
    if constexpr (Dir < 3) return ProjectInt<kE.x, kE.y, kE.z>(x, y, z);
    return ProjectInt<kE.x, kE.y, kE.z>(hn::Sub(x, ox), hn::Sub(y, oy), hn::Sub(z, oz));
  }
  HWY_INLINE void Start(D d, T value) {
    target = hn::Set(d, value);
    bx = by = bz = hn::Zero(d);
    seen = hn::FirstN(d, 0);
  }
  HWY_INLINE void Add(D d, V x, V y, V z, size_t) {
    const auto hit = hn::Eq(Project(x, y, z), target);
    if (HWY_LIKELY(hn::AllFalse(d, hit))) return;
    const auto take = hn::Or(hn::AndNot(seen, hit), hn::And(hit, LexLessLanes(d, x, y, z, bx, by, bz)));
    bx = hn::IfThenElse(take, x, bx), by = hn::IfThenElse(take, y, by), bz = hn::IfThenElse(take, z, bz);
    seen = hn::Or(seen, hit);
  }
  /// The smallest of the lanes' points into *best (if before it, or none yet).
  HWY_INLINE void Finish(D d, Vec3* best, char* found) const {
    constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(T);
    HWY_ALIGN T px[kMaxLanes], py[kMaxLanes], pz[kMaxLanes], pm[kMaxLanes];
    hn::Store(bx, d, px), hn::Store(by, d, py), hn::Store(bz, d, pz);
    hn::Store(hn::VecFromMask(d, seen), d, pm);
    for (size_t l = 0; l < hn::Lanes(d); ++l) {
      if (pm[l] == T(0)) continue;
      const Vec3 q(px[l], py[l], pz[l]);
      if (!*found || ObbLexLess(q, *best)) *best = q, *found = 1;
    }
  }
};

/// The attaining points of direction Dir's two bounds (Attainers).
template <class D, size_t kCount, size_t Dir>
HWY_INLINE void AttainDirection(D d, const PointsView& v, const internal::KdopRaw& raw, const ObbBlocks& blocks,
                                Vec3* best, char* found) {
  using T = hn::TFromD<D>;
  constexpr IntNormal e = kNormals98[Dir];
  const T* box = BlockStore<T>(blocks).data();
  const T* sup = box + 6 * blocks.stride;
  const size_t n = v.size(), s = blocks.stride;
  AttainSink<D, Dir> sink;
  sink.ox = hn::Set(d, static_cast<T>(raw.origin.x));
  sink.oy = hn::Set(d, static_cast<T>(raw.origin.y));
  sink.oz = hn::Set(d, static_cast<T>(raw.origin.z));
  const hn::CappedTag<T, 1> d1;
  AttainSink<decltype(d1), Dir> corner;  // the same projection on one lane
  corner.ox = hn::Set(d1, static_cast<T>(raw.origin.x));
  corner.oy = hn::Set(d1, static_cast<T>(raw.origin.y));
  corner.oz = hn::Set(d1, static_cast<T>(raw.origin.z));
  for (int side = 0; side < 2; ++side) {
    const T value = static_cast<T>(side == 0 ? raw.min[Dir] : raw.max[Dir]);
    sink.Start(d, value);
    const T* row = sup + (side * kCount + Dir) * blocks.super_stride;
    const bool hi = side == 1;
    for (size_t sb = 0; sb < blocks.super_count; ++sb) {
      if (row[sb] != value) continue;  // the super-block's own extreme: exact
      const size_t b1 = std::min(blocks.count, (sb + 1) * kObbSuperBlocks);
      for (size_t b = sb * kObbSuperBlocks; b < b1; ++b) {
        // The block box's corner in the direction (monotone rounding): an
        // upper bound of the block's projections (lower for the minimum).
        const T cx = (e.x > 0) == hi ? box[3 * s + b] : box[b];
        const T cy = (e.y > 0) == hi ? box[4 * s + b] : box[s + b];
        const T cz = (e.z > 0) == hi ? box[5 * s + b] : box[2 * s + b];
        const T f = hn::GetLane(corner.Project(hn::Set(d1, cx), hn::Set(d1, cy), hn::Set(d1, cz)));
        if (hi ? f < value : f > value) continue;
        const size_t begin = b * blocks.block_points, end = std::min(n, begin + blocks.block_points);
        StreamPoints(d, internal::SubView(v, begin, end), sink);
      }
    }
    sink.Finish(d, best + 2 * Dir + side, found + 2 * Dir + side);
  }
}

template <class D, size_t kCount, size_t... Dir>
HWY_INLINE void AttainAll(D d, const PointsView& v, const internal::KdopRaw& raw, const ObbBlocks& blocks, Vec3* best,
                          char* found, std::index_sequence<Dir...>) {
  (AttainDirection<D, kCount, Dir>(d, v, raw, blocks, best, found), ...);
}

template <class D, size_t kCount>
void Attainers(D d, const PointsView& v, const internal::KdopRaw& raw, const ObbBlocks& blocks, Vec3* best,
               char* found) {
  for (size_t j = 0; j < 2 * kCount; ++j) found[j] = 0;
  if (blocks.count == 0) return;
  AttainAll<D, kCount>(d, v, raw, blocks, best, found, std::make_index_sequence<kCount>());
}

/// Calls body(begin, end) for each run of consecutive marked blocks, as
/// sequence positions of a view of n points.
template <class Body>
HWY_INLINE void ForEachRun(const std::vector<char>& visit, size_t block_points, size_t n, Body&& body) {
  for (size_t b = 0; b < visit.size();) {
    if (!visit[b]) {
      ++b;
      continue;
    }
    size_t e = b + 1;
    while (e < visit.size() && visit[e]) ++e;
    body(b * block_points, std::min(n, e * block_points));
    b = e;
  }
}

// -------------------------------------------------------------- final pass

/// The terms of the final pass's expression ((a qx + b qy) + c qz) at a
/// vector of block boxes' corners (q: the boxes' lo x, y, z, hi x, y, z,
/// relative to the origin): for each coordinate the larger (up) and the
/// smaller (dn) of its term at the box's two bounds, chosen by the
/// coefficient's sign. Rounding is monotone, so the expression over these
/// terms bounds the same expression at every point of the box, and at
/// every point of one face.
template <class D>
struct CornerTerms {
  using V = hn::Vec<D>;
  V up[3], dn[3];
  template <typename T>
  HWY_INLINE CornerTerms(D d, T a, T b, T c, const V* q) {
    const T e[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const V s = hn::Set(d, e[k]);
      up[k] = hn::Mul(s, e[k] >= 0 ? q[3 + k] : q[k]);
      dn[k] = hn::Mul(s, e[k] >= 0 ? q[k] : q[3 + k]);
    }
  }
  static HWY_INLINE V Sum(V x, V y, V z) { return hn::Add(hn::Add(x, y), z); }
  /// Upper and lower bounds of every point's projection.
  HWY_INLINE V Max() const { return Sum(up[0], up[1], up[2]); }
  HWY_INLINE V Min() const { return Sum(dn[0], dn[1], dn[2]); }
  /// At most the largest projection a point of the box attains: the best
  /// over the three faces at the upper bound of their coordinate of the
  /// face's least projection.
  HWY_INLINE V FaceLowerBoundOfMax() const {
    return hn::Max(hn::Max(Sum(up[0], dn[1], dn[2]), Sum(dn[0], up[1], dn[2])), Sum(dn[0], dn[1], up[2]));
  }
  /// At least the smallest projection a point of the box attains.
  HWY_INLINE V FaceUpperBoundOfMin() const {
    return hn::Min(hn::Min(Sum(dn[0], up[1], up[2]), Sum(up[0], dn[1], up[2])), Sum(up[0], up[1], dn[2]));
  }
};

/// Calls body(q) for each vector of blocks (q: their boxes' six bounds,
/// relative to the origin), in order; lanes past the last block repeat
/// block 0 (the stride's padding).
template <class D, class Body>
HWY_INLINE void ForEachBlockVector(D d, const hn::TFromD<D>* box, const ObbBlocks& blocks, hn::Vec<D> ox, hn::Vec<D> oy,
                                   hn::Vec<D> oz, Body&& body) {
  const size_t s = blocks.stride;
  for (size_t b = 0; b < blocks.count; b += hn::Lanes(d)) {
    const hn::Vec<D> q[6] = {hn::Sub(hn::LoadU(d, box + b), ox),         hn::Sub(hn::LoadU(d, box + s + b), oy),
                             hn::Sub(hn::LoadU(d, box + 2 * s + b), oz), hn::Sub(hn::LoadU(d, box + 3 * s + b), ox),
                             hn::Sub(hn::LoadU(d, box + 4 * s + b), oy), hn::Sub(hn::LoadU(d, box + 5 * s + b), oz)};
    body(q);
  }
}

template <class D, size_t kCount>
struct AxesSink {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  V ox, oy, oz;
  V a[kCount], b[kCount], c[kCount];
  V mn[kCount], mx[kCount];

  template <size_t Dir>
  HWY_INLINE void AddOne(V qx, V qy, V qz) {
    const V p = hn::Add(hn::Add(hn::Mul(a[Dir], qx), hn::Mul(b[Dir], qy)), hn::Mul(c[Dir], qz));
    mn[Dir] = hn::Min(mn[Dir], p), mx[Dir] = hn::Max(mx[Dir], p);
  }
  /// Each projection folded into its bounds at once (as FixedSink does for
  /// the 26-DOP, FoldProjections; the coefficients take 3 kCount registers
  /// more here, so every count folds). Against all projections first
  /// (obb_speed, alternating runs, Zen 4): DiTO-26 0.84-0.93x the time and
  /// DiTO-14 0.86-0.93x on AVX-512, about the same on AVX2, within noise on
  /// SSE4.
  template <size_t... Dir>
  HWY_INLINE void Add(D, V x, V y, V z, std::index_sequence<Dir...>) {
    const V qx = hn::Sub(x, ox), qy = hn::Sub(y, oy), qz = hn::Sub(z, oz);
    (AddOne<Dir>(qx, qy, qz), ...);
  }
  HWY_INLINE void Add(D d, V x, V y, V z, size_t) { Add(d, x, y, z, std::make_index_sequence<kCount>()); }
};

template <class D, size_t kCount>
void AxesPassK(D d, const PointsView& v, const Vec3* eval, size_t count, const Vec3& origin, const ObbBlocks& blocks,
               double* lo, double* hi) {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  const size_t N = hn::Lanes(d);
  T ea[kCount], eb[kCount], ec[kCount], slo[kCount], shi[kCount];
  for (size_t i = 0; i < kCount; ++i) {
    const size_t j = i < count ? i : 0;  // padding: repeats of the first direction
    ea[i] = static_cast<T>(eval[j].x), eb[i] = static_cast<T>(eval[j].y), ec[i] = static_cast<T>(eval[j].z);
    slo[i] = static_cast<T>(lo[j]), shi[i] = static_cast<T>(hi[j]);
  }
  const V ox = hn::Set(d, static_cast<T>(origin.x)), oy = hn::Set(d, static_cast<T>(origin.y)),
          oz = hn::Set(d, static_cast<T>(origin.z));
  const T* box = BlockStore<T>(blocks).data();
  // Each face of a block's box holds a point of the block, so a face's
  // least projection (its corner's, by monotone rounding) is at most the
  // projection some point attains: the largest such value over all blocks
  // is a lower bound of the maximum, and likewise for the minimum. Raising
  // the seeds to these bounds before the filter leaves to stream almost
  // only the blocks that hold the extremes (docs/obb.md).
  V face_hi[kCount], face_lo[kCount];
  for (size_t i = 0; i < kCount; ++i) face_hi[i] = hn::Set(d, shi[i]), face_lo[i] = hn::Set(d, slo[i]);
  ForEachBlockVector(d, box, blocks, ox, oy, oz, [&](const V* q) {
    for (size_t i = 0; i < count; ++i) {
      const CornerTerms<D> t(d, ea[i], eb[i], ec[i], q);
      face_hi[i] = hn::Max(face_hi[i], t.FaceLowerBoundOfMax());
      face_lo[i] = hn::Min(face_lo[i], t.FaceUpperBoundOfMin());
    }
  });
  for (size_t i = 0; i < count; ++i) {
    shi[i] = hn::GetLane(hn::MaxOfLanes(d, face_hi[i]));
    slo[i] = hn::GetLane(hn::MinOfLanes(d, face_lo[i]));
  }
  // The blocks to visit: those whose box projects outside [lo, hi] somewhere.
  std::vector<char> visit(blocks.count, 0);
  HWY_ALIGN T flags[HWY_MAX_BYTES / sizeof(T)];
  size_t b = 0;
  ForEachBlockVector(d, box, blocks, ox, oy, oz, [&](const V* q) {
    auto out = hn::FirstN(d, 0);
    for (size_t i = 0; i < count; ++i) {
      const CornerTerms<D> t(d, ea[i], eb[i], ec[i], q);
      out = hn::Or(out, hn::Or(hn::Gt(t.Max(), hn::Set(d, shi[i])), hn::Lt(t.Min(), hn::Set(d, slo[i]))));
    }
    if (!hn::AllFalse(d, out)) {
      hn::Store(hn::VecFromMask(d, out), d, flags);
      for (size_t l = 0; l < N && b + l < blocks.count; ++l) visit[b + l] = flags[l] != T(0);
    }
    b += N;
  });
  AxesSink<D, kCount> sink;
  sink.ox = ox, sink.oy = oy, sink.oz = oz;
  for (size_t i = 0; i < kCount; ++i) {
    sink.a[i] = hn::Set(d, ea[i]), sink.b[i] = hn::Set(d, eb[i]), sink.c[i] = hn::Set(d, ec[i]);
    sink.mn[i] = hn::Set(d, slo[i]), sink.mx[i] = hn::Set(d, shi[i]);
  }
  ForEachRun(visit, blocks.block_points, v.size(), [&](size_t begin, size_t end) {
    AxesSink<D, kCount> run = sink;  // a local the compiler keeps in registers
    StreamPoints(d, internal::SubView(v, begin, end), run);
    sink = run;
  });
  for (size_t i = 0; i < count; ++i) {
    lo[i] = hn::GetLane(hn::MinOfLanes(d, sink.mn[i]));
    hi[i] = hn::GetLane(hn::MaxOfLanes(d, sink.mx[i]));
  }
}

// ------------------------------------------------------------------ entries

template <typename T>
void KdopBlocksT(const PointsView& v, int k, const Vec3& origin, internal::KdopRaw* raw, ObbBlocks* blocks, bool* bad) {
  const hn::ScalableTag<T> d;
  if (k == 14) return KdopBlocks<decltype(d), 7>(d, v, origin, *raw, *blocks, bad);
  return KdopBlocks<decltype(d), 13>(d, v, origin, *raw, *blocks, bad);
}

void ObbKdopBlocksImpl(const PointsView& v, int k, const Vec3* origin, internal::KdopRaw* raw, ObbBlocks* blocks,
                       bool* bad) {
  if (v.type == ScalarType::kFloat32) return KdopBlocksT<float>(v, k, *origin, raw, blocks, bad);
  return KdopBlocksT<double>(v, k, *origin, raw, blocks, bad);
}

template <typename T>
void AttainersT(const PointsView& v, int k, const internal::KdopRaw& raw, const ObbBlocks& blocks, Vec3* best,
                char* found) {
  const hn::ScalableTag<T> d;
  if (k == 14) return Attainers<decltype(d), 7>(d, v, raw, blocks, best, found);
  return Attainers<decltype(d), 13>(d, v, raw, blocks, best, found);
}

void ObbAttainersImpl(const PointsView& v, int k, const internal::KdopRaw* raw, const ObbBlocks* blocks, Vec3* best,
                      char* found) {
  if (v.type == ScalarType::kFloat32) return AttainersT<float>(v, k, *raw, *blocks, best, found);
  return AttainersT<double>(v, k, *raw, *blocks, best, found);
}

template <typename T>
void AxesPassT(const PointsView& v, const Vec3* eval, size_t count, const Vec3& origin, const ObbBlocks& blocks,
               double* lo, double* hi) {
  const hn::ScalableTag<T> d;
  if (count <= 3) return AxesPassK<decltype(d), 3>(d, v, eval, count, origin, blocks, lo, hi);
  if (count <= 6) return AxesPassK<decltype(d), 6>(d, v, eval, count, origin, blocks, lo, hi);
  return AxesPassK<decltype(d), 9>(d, v, eval, count, origin, blocks, lo, hi);
}

void ObbAxesPassImpl(const PointsView& v, const Vec3* eval, size_t count, const Vec3* origin, const ObbBlocks* blocks,
                     double* lo, double* hi) {
  if (count == 0) return;
  if (v.type == ScalarType::kFloat32) return AxesPassT<float>(v, eval, count, *origin, *blocks, lo, hi);
  return AxesPassT<double>(v, eval, count, *origin, *blocks, lo, hi);
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_OBB_KERNELS_INL_H_
