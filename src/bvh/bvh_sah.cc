// The binned-SAH topology (split="sah"): top-down splits of the primitive
// centroids into a flat, depth-first node array.
//
// Each primitive is one 32-byte record (its box; its index in the box's
// unused fourth lane), and the records move between two buffers: a node's
// partition reads one and writes its children's ranges into the other, so
// nothing is copied back. The partition also bounds each child's centroids,
// so no node makes a pass just for its centroid bounds. Centroids are kept
// doubled (lo + hi, exact scaling by 2), which changes no decision.
//
// Every decision is a function of the node's records in their order (the
// partition is stable, ties go to the lower axis and bin), so the tree is the
// same for any thread count: threads only decide which task builds which
// subtree. Bin counts: docs/tuning.md.
#include "bvh/bvh_sah.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "bvh/bvh_parallel.h"

namespace bvkit::bvh_internal {
namespace {

/// GCC/Clang vector extension (SSE on x86, NEON on Arm); lane 3 is unused
/// by the arithmetic (in a record's `lo` it holds the primitive index).
typedef float V4 __attribute__((vector_size(16)));
typedef int32_t V4i __attribute__((vector_size(16)));

inline V4 Min(V4 a, V4 b) { return b < a ? b : a; }
inline V4 Max(V4 a, V4 b) { return a < b ? b : a; }

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kMaxScale = std::numeric_limits<float>::max();
constexpr int kMaxBins = 32;
/// Ranges of fewer primitives are built serially inside one task.
constexpr size_t kSerialRangeBelow = 4096;
/// Ranges of more primitives are binned in parallel chunks of this size.
constexpr size_t kBinChunk = 64 * 1024;
/// Below this depth SAH splits; deeper (pathological inputs) the median split
/// guarantees a logarithmic remaining depth.
constexpr int kMaxSahDepth = 64;
/// Ranges of at least this many primitives bin into two sets (BinTwoSets).
constexpr size_t kTwoSetsFrom = 256;

struct alignas(16) Record {
  V4 lo, hi;  // lo[3]: the index's bits; hi[3] = 0
  uint32_t id() const { return static_cast<uint32_t>(reinterpret_cast<const V4i&>(lo)[3]); }
  /// The doubled centroid, lane 3 zero (the index's bits are masked off
  /// before the add, so no denormal reaches the FPU).
  V4 Centroid2() const {
    const V4i xyz = {-1, -1, -1, 0};
    return reinterpret_cast<V4>(reinterpret_cast<V4i>(lo) & xyz) + hi;
  }
};

/// A box: lanes 0-2 (lane 3 of lo is not meaningful).
struct Bounds {
  V4 lo = {kInf, kInf, kInf, kInf}, hi = {-kInf, -kInf, -kInf, -kInf};
  void Add(const Record& r) { lo = Min(lo, r.lo), hi = Max(hi, r.hi); }
};

/// Half the surface area of a box (lanes 0-2), in float.
inline float HalfArea(V4 lo, V4 hi) {
  const V4 d = hi - lo;
  return d[0] * d[1] + d[1] * d[2] + d[2] * d[0];
}

/// Centroid -> bin on all three axes at once; binning and partitioning use it.
struct BinMap {
  V4 lo = {0, 0, 0, 0}, scale = {0, 0, 0, 0};
  int bins = 2;
  V4i Of(V4 c) const {
    // Clamped in float (two instructions; the same bins as clamping the
    // integers). The operand order sends a NaN to bin 0 (Max returns its
    // first operand when a comparison fails), so no index can leave the bins.
    const V4 zero = {0, 0, 0, 0}, last = {float(bins - 1), float(bins - 1), float(bins - 1), 0};
    return __builtin_convertvector(Min(last, Max(zero, (c - lo) * scale)), V4i);
  }
};

/// Only the first `bins` entries per axis are initialised and used.
struct Bins {
  V4 lo[3][kMaxBins], hi[3][kMaxBins];
  uint32_t count[3][kMaxBins];
  explicit Bins(int bins) {
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < bins; ++k) {
        lo[a][k] = V4{kInf, kInf, kInf, kInf}, hi[a][k] = V4{-kInf, -kInf, -kInf, -kInf}, count[a][k] = 0;
      }
    }
  }
  void Merge(const Bins& o, int bins) {
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < bins; ++k) {
        lo[a][k] = Min(lo[a][k], o.lo[a][k]), hi[a][k] = Max(hi[a][k], o.hi[a][k]);
        count[a][k] += o.count[a][k];
      }
    }
  }
  void Add(const Record* r, size_t n, const BinMap& map) {
    for (size_t i = 0; i < n; ++i) AddOne(r[i], map.Of(r[i].Centroid2()));
  }
  void AddOne(const Record& r, V4i k) {
    const V4 rl = r.lo, rh = r.hi;
    const int k0 = k[0], k1 = k[1], k2 = k[2];
    lo[0][k0] = Min(lo[0][k0], rl), hi[0][k0] = Max(hi[0][k0], rh);
    lo[1][k1] = Min(lo[1][k1], rl), hi[1][k1] = Max(hi[1][k1], rh);
    lo[2][k2] = Min(lo[2][k2], rl), hi[2][k2] = Max(hi[2][k2], rh);
    ++count[0][k0], ++count[1][k1], ++count[2][k2];
  }
};

/// Neighbouring primitives tend to fall into the same bins, which chains
/// every update through memory; two sets (even and odd records) halve the
/// chains, and are merged afterwards.
void BinTwoSets(const Record* r, size_t n, const BinMap& map, Bins& out) {
  Bins odd(map.bins);
  size_t i = 0;
  for (; i + 1 < n; i += 2) {
    const V4i k0 = map.Of(r[i].Centroid2()), k1 = map.Of(r[i + 1].Centroid2());
    out.AddOne(r[i], k0);
    odd.AddOne(r[i + 1], k1);
  }
  if (i < n) out.AddOne(r[i], map.Of(r[i].Centroid2()));
  out.Merge(odd, map.bins);
}

/// src[begin, end) written stably to dst from li (left of the split) and ri
/// (right). Its own function with copies of the split: captured by
/// reference, every record store could alias them and reload them.
void PartitionRange(const Record* src, Record* dst, size_t begin, size_t end, size_t li, size_t ri, BinMap map,
                    int axis, int bin) {
  for (size_t i = begin; i < end; ++i) {  // branch-free
    const bool side = map.Of(src[i].Centroid2())[axis] > bin;
    dst[side ? ri : li] = src[i];
    li += !side, ri += side;
  }
}

/// Bins for a node of n primitives (Wald 2007 bins small nodes more
/// coarsely; figures in docs/tuning.md).
inline int BinsFor(size_t n) {
  const size_t bins = n < 64 ? 8 : n < 1024 ? 16 : kMaxBins;
  return static_cast<int>(std::min<size_t>(bins, std::max<size_t>(2, n)));
}

class SahBuilder {
 public:
  SahBuilder(size_t leaf, uint32_t* primitives) : leaf_(leaf), primitives_(primitives) {}

  /// Subtrees of at least `count` primitives are built as tasks, each into
  /// its own array that its parent then copies in: a level of copying per
  /// level of tasks, so only as many levels as the threads need (the tree
  /// is the same for any value).
  void ForkFrom(size_t count) { fork_from_ = std::max(count, kSerialRangeBelow); }

  /// Builds [b, e), whose records lie in src (dst: the other buffer) and
  /// whose doubled centroids `cb` bounds.
  void Subtree(uint32_t b, uint32_t e, int depth, Record* src, Record* dst, const Bounds& cb, std::vector<BvhNode>& out,
               internal::TsanHandoff* handoff) {
    const size_t self = out.size();
    out.push_back({b, e - b, 0});
    if (e - b <= leaf_) {
      for (uint32_t i = b; i < e; ++i) primitives_[i] = src[i].id();
      return;
    }
    Bounds lb, rb;
    bool moved = true;
    uint32_t mid = depth < kMaxSahDepth ? SahSplit(b, e, src, dst, cb, lb, rb, handoff) : b;
    if (mid == b) mid = FallbackSplit(b, e, src, cb, lb, rb), moved = false;
    Record* from = moved ? dst : src;
    Record* to = moved ? src : dst;
    if (handoff != nullptr && e - b >= fork_from_) {
      std::vector<BvhNode> left, right;
      left.reserve(2 * (mid - b) / leaf_ + 2);
      right.reserve(2 * (e - mid) / leaf_ + 2);
      Invoke2(
          *handoff, [&] { Subtree(b, mid, depth + 1, from, to, lb, left, handoff); },
          [&] { Subtree(mid, e, depth + 1, from, to, rb, right, handoff); });
      out[self].right = static_cast<uint32_t>(out.size() + left.size());
      AppendTwo(left, right, out, *handoff);
      return;
    }
    Subtree(b, mid, depth + 1, from, to, lb, out, handoff);
    out[self].right = static_cast<uint32_t>(out.size());
    Subtree(mid, e, depth + 1, from, to, rb, out, handoff);
  }

 private:
  /// Two subtrees built in their own arrays (roots at 0) moved to the end of
  /// `out`, one after the other; large ones copied in parallel chunks.
  static void AppendTwo(const std::vector<BvhNode>& left, const std::vector<BvhNode>& right, std::vector<BvhNode>& out,
                        internal::TsanHandoff& handoff) {
    const size_t base = out.size(), total = left.size() + right.size();
    out.resize(base + total);
    constexpr size_t kChunk = 1 << 15;
    auto copy = [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const bool in_left = i < left.size();
        BvhNode n = in_left ? left[i] : right[i - left.size()];
        if (!n.leaf()) n.right += static_cast<uint32_t>(in_left ? base : base + left.size());
        out[base + i] = n;
      }
    };
    if (total < 2 * kChunk) return copy(0, total);
    ForRangeIn(handoff, (total + kChunk - 1) / kChunk, 1,
               [&](size_t c) { copy(c * kChunk, std::min(total, (c + 1) * kChunk)); });
  }

  /// The SAH split of src[b, e) written stably into dst[b, e); returns b
  /// where no split has two non-empty sides. `box` bounds the primitives'
  /// boxes; the bins span it (doubled), and lb/rb become the sides' boxes.
  uint32_t SahSplit(uint32_t b, uint32_t e, const Record* src, Record* dst, const Bounds& box, Bounds& lb, Bounds& rb,
                    internal::TsanHandoff* handoff) {
    const size_t n = e - b;
    BinMap map;
    map.bins = BinsFor(n);
    bool any = false;
    for (int a = 0; a < 3; ++a) {
      const float lo2 = box.lo[a] + box.lo[a], extent = (box.hi[a] + box.hi[a]) - lo2;
      map.lo[a] = lo2;
      // Slightly under bins / extent, so that the maximum lands in the last bin.
      // At most FLT_MAX (a subnormal extent would overflow it), so that
      // (c - lo) * scale is never 0 * inf.
      map.scale[a] = extent > 0.0f ? std::min(float(map.bins) * (1.0f - 0x1p-20f) / extent, kMaxScale) : 0.0f;
      any |= extent > 0.0f;
    }
    if (!any) return b;
    Bins bins(map.bins);
    const bool chunked = handoff != nullptr && n > 2 * kBinChunk;
    const size_t chunks = chunked ? (n + kBinChunk - 1) / kBinChunk : 0;
    std::vector<Bins> parts;  // set up only when chunked: a Bins is a few KB to initialise
    if (chunked) {
      parts.assign(chunks, Bins(map.bins));
      ForRangeIn(*handoff, chunks, 1, [&](size_t c) {
        const size_t cb0 = b + c * kBinChunk, ce = std::min<size_t>(e, cb0 + kBinChunk);
        BinTwoSets(src + cb0, ce - cb0, map, parts[c]);
      });
      for (const Bins& part : parts) bins.Merge(part, map.bins);  // exact: sums and min/max
    } else if (n >= kTwoSetsFrom) {
      BinTwoSets(src + b, n, map, bins);
    } else {
      bins.Add(src + b, n, map);
    }
    int best_axis = -1, best_bin = -1;
    float best_cost = kInf;
    for (int a = 0; a < 3; ++a) {
      if (map.scale[a] == 0.0f) continue;
      float right_area[kMaxBins];
      uint32_t right_count[kMaxBins];
      V4 lo = {kInf, kInf, kInf, kInf}, hi = -lo;
      uint32_t count = 0;
      for (int k = map.bins - 1; k > 0; --k) {
        lo = Min(lo, bins.lo[a][k]), hi = Max(hi, bins.hi[a][k]);
        count += bins.count[a][k];
        right_area[k] = HalfArea(lo, hi), right_count[k] = count;
      }
      lo = V4{kInf, kInf, kInf, kInf}, hi = -lo, count = 0;
      for (int k = 0; k < map.bins - 1; ++k) {
        lo = Min(lo, bins.lo[a][k]), hi = Max(hi, bins.hi[a][k]);
        count += bins.count[a][k];
        if (count == 0 || right_count[k + 1] == 0) continue;
        const float cost = HalfArea(lo, hi) * float(count) + right_area[k + 1] * float(right_count[k + 1]);
        if (cost < best_cost) best_cost = cost, best_axis = a, best_bin = k;
      }
    }
    if (best_axis < 0) return b;
    uint32_t left = 0;
    for (int k = 0; k < map.bins; ++k) {
      Bounds& side = k <= best_bin ? lb : rb;
      side.lo = Min(side.lo, bins.lo[best_axis][k]), side.hi = Max(side.hi, bins.hi[best_axis][k]);
      if (k <= best_bin) left += bins.count[best_axis][k];
    }
    // Branch-free and stable; chunked, each chunk writes from where the
    // chunks before it end on either side (its bins counted its left side).
    auto partition = [&](size_t begin, size_t end, size_t li, size_t ri) {
      PartitionRange(src, dst, begin, end, li, ri, map, best_axis, best_bin);
    };
    if (!chunked) {
      partition(b, e, b, b + left);
      return b + left;
    }
    std::vector<size_t> left_before(chunks + 1, 0);
    for (size_t c = 0; c < chunks; ++c) {
      size_t count = 0;
      for (int k = 0; k <= best_bin; ++k) count += parts[c].count[best_axis][k];
      left_before[c + 1] = left_before[c] + count;
    }
    ForRangeIn(*handoff, chunks, 1, [&](size_t c) {
      const size_t begin = b + c * kBinChunk, end = std::min<size_t>(e, begin + kBinChunk);
      partition(begin, end, b + left_before[c], b + left + (begin - b - left_before[c]));
    });
    return b + left;
  }

  /// In place (pathological depth or all centroids equal): the half with the
  /// smaller (centroid on the widest axis, index) goes left.
  uint32_t FallbackSplit(uint32_t b, uint32_t e, Record* src, const Bounds& cb, Bounds& lb, Bounds& rb) const {
    const uint32_t mid = b + (e - b) / 2;
    int axis = -1;
    float widest = 0.0f;
    for (int a = 0; a < 3; ++a) {
      const float extent = cb.hi[a] - cb.lo[a];
      if (extent > widest) widest = extent, axis = a;
    }
    if (axis >= 0) {
      std::nth_element(src + b, src + mid, src + e, [axis](const Record& x, const Record& y) {
        const float cx = x.Centroid2()[axis], cy = y.Centroid2()[axis];
        return cx < cy || (cx == cy && x.id() < y.id());
      });
    }
    for (uint32_t i = b; i < mid; ++i) lb.Add(src[i]);
    for (uint32_t i = mid; i < e; ++i) rb.Add(src[i]);
    return mid;
  }

  size_t leaf_;
  uint32_t* primitives_;
  size_t fork_from_ = kSerialRangeBelow;
};

}  // namespace

void BuildSahTopology(const SplitInput& input, size_t leaf_size, int threads, Bvh::State& state) {
  const size_t n = input.count;
  // Uninitialised (no zeroing pass): every record is written before it is
  // read, the first buffer below and the second by the root's partition.
  internal::LargeVector<Record> a(n), scratch(n);
  state.nodes.clear();
  state.nodes.reserve(2 * n / leaf_size + 2);
  internal::ResizeLarge(state.primitives, n);
  SahBuilder builder(leaf_size, state.primitives.data());
  const uint32_t end = static_cast<uint32_t>(n);
  // The records and their bounds, per chunk (min and max: any order gives the same bounds).
  const size_t chunks = (n + kBinChunk - 1) / kBinChunk;
  std::vector<Bounds> part(chunks);
  auto fill = [&](size_t c) {
    for (size_t i = c * kBinChunk; i < std::min(n, (c + 1) * kBinChunk); ++i) {
      Record& r = a[i];
      r.lo = V4{input.lo[0][i], input.lo[1][i], input.lo[2][i], 0.0f};
      r.hi = V4{input.hi[0][i], input.hi[1][i], input.hi[2][i], 0.0f};
      part[c].Add(r);
      reinterpret_cast<V4i&>(r.lo)[3] = static_cast<int32_t>(i);
    }
  };
  Bounds cb;
  if (!UseThreads(threads, n, 4 * kSerialRangeBelow)) {
    for (size_t c = 0; c < chunks; ++c) fill(c);
    for (const Bounds& p : part) cb.lo = Min(cb.lo, p.lo), cb.hi = Max(cb.hi, p.hi);
    builder.Subtree(0, end, 0, a.data(), scratch.data(), cb, state.nodes, nullptr);
  } else {
    InArena(threads, [&](internal::TsanHandoff& handoff) {
      // About 16 tasks a thread keep the threads busy (docs/tuning.md).
      builder.ForkFrom(n / (16 * static_cast<size_t>(tbb::this_task_arena::max_concurrency())));
      ForRangeIn(handoff, chunks, 1, fill);
      for (const Bounds& p : part) cb.lo = Min(cb.lo, p.lo), cb.hi = Max(cb.hi, p.hi);
      builder.Subtree(0, end, 0, a.data(), scratch.data(), cb, state.nodes, &handoff);
    });
  }
  state.nodes.shrink_to_fit();
}

}  // namespace bvkit::bvh_internal
