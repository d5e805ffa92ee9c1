// The median split's topology (split="median") from presorted lists.
//
// Each primitive's centroid is sorted once along each axis (LSD radix sort of
// the float keys, stable, so ties go to the lower index: the order
// (centroid[axis], index)). A node then
// holds its primitives as three ranges, one per axis, each sorted: its
// centroid bounds are the ranges' first and last keys, the split along the
// widest axis is the first part of that axis's range, and the other two
// ranges are partitioned stably by a side flag per primitive. That is two
// branch-free streaming passes a level in place of selection by comparison
// (whose branches mispredicted) and a bounds pass per node. The split is the
// same as selection would give: the smallest primitives by (centroid[axis], index)
// at a multiple of the leaf size. Leaves list their primitives in the order
// of axis 0's range, or of the parent's split axis where both children are
// leaves (no partition is needed there). Every step is a function of the
// input alone; threads only decide which task builds which subtree.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "bvh/bvh_parallel.h"
#include "bvh/bvh_state.h"

namespace bvkit::bvh_internal {
namespace {

/// Ranges of fewer primitives are built serially inside one task.
constexpr size_t kSerialRangeBelow = 4096;
/// Ranges of at least this many primitives mark and partition in parallel.
constexpr size_t kParallelSplitFrom = 1 << 17;

/// The float's order as an unsigned key (-0 taken as +0, as the comparison
/// x < y does).
inline uint32_t OrderKey(float f) {
  f += 0.0f;
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

/// ids[0..n) sorted by (key[id], id): LSD radix sort of (key << 32 | id),
/// 11 + 11 + 10 bits. Each pass counts and scatters in chunks, in parallel
/// when `parallel`: every chunk writes from the positions the chunks before
/// it leave for each digit, so the passes are stable, and as the sorted
/// values are distinct the result is the same for any chunking.
void SortByKey(const float* key, size_t n, uint32_t* ids, int threads, bool parallel) {
  // Uninitialised (every entry is written before it is read): zeroing them
  // was a visible share of a median build.
  internal::LargeVector<uint64_t> a_store(n), b_store(n);
  uint64_t* a = a_store.data();
  uint64_t* b = b_store.data();
  constexpr int kDigits = 3;
  constexpr int kShift[kDigits] = {32, 43, 54};
  constexpr uint32_t kMask[kDigits] = {0x7FF, 0x7FF, 0x3FF};
  constexpr size_t kBuckets = 2048;
  // A single chunk (serial, or under 128k keys): its counts are then the whole
  // array's, which do not depend on the order, so one pass counts every digit.
  const size_t chunk = parallel ? size_t(1) << 17 : std::max<size_t>(n, 1);
  const size_t chunks = (n + chunk - 1) / chunk;
  const bool one_chunk = chunks <= 1;
  auto each_chunk = [&](auto&& body) { ForChunks(threads, parallel, n, chunk, body); };
  // next[c * kBuckets + k]: where chunk c writes its next value of digit k.
  std::vector<size_t> next(chunks * kBuckets);
  std::vector<size_t> serial_counts(one_chunk ? kDigits * kBuckets : 0, 0);
  each_chunk([&](size_t, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const uint64_t v = uint64_t(OrderKey(key[i])) << 32 | uint64_t(i);
      a[i] = v;
      if (one_chunk) {
        for (int d = 0; d < kDigits; ++d) ++serial_counts[d * kBuckets + ((v >> kShift[d]) & kMask[d])];
      }
    }
  });
  for (int d = 0; d < kDigits; ++d) {
    const int shift = kShift[d];
    const uint64_t mask = kMask[d];
    if (!one_chunk) {
      each_chunk([&](size_t c, size_t begin, size_t end) {
        size_t* count = next.data() + c * kBuckets;
        std::fill(count, count + kBuckets, size_t(0));
        for (size_t i = begin; i < end; ++i) ++count[(a[i] >> shift) & mask];
      });
    } else {
      std::copy_n(serial_counts.data() + d * kBuckets, kBuckets, next.data());
    }
    size_t sum = 0;
    for (size_t k = 0; k < kBuckets; ++k) {
      for (size_t c = 0; c < chunks; ++c) {
        const size_t x = next[c * kBuckets + k];
        next[c * kBuckets + k] = sum, sum += x;
      }
    }
    each_chunk([&](size_t c, size_t begin, size_t end) {
      size_t* at = next.data() + c * kBuckets;
      for (size_t i = begin; i < end; ++i) {
        const uint64_t v = a[i];
        b[at[(v >> shift) & mask]++] = v;
      }
    });
    std::swap(a, b);
  }
  each_chunk([&](size_t, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) ids[i] = static_cast<uint32_t>(a[i]);
  });
}

/// side[id] = 0 for the ids of split[b, e) left of position `mid`, 1 for the
/// others. (Separate functions with their own copies of the bounds: in the
/// caller they are captured by reference for the tasks, and every byte store
/// would reload them.)
void MarkSides(const uint32_t* split, uint8_t* side, size_t b, size_t e, size_t mid) {
  const size_t m = std::min(std::max(mid, b), e);
  for (size_t i = b; i < m; ++i) side[split[i]] = 0;
  for (size_t i = m; i < e; ++i) side[split[i]] = 1;
}

/// from[b, e) split stably by side into to[b, mid) and to[mid, e), branch-free
/// and in registers: a branch mispredicted every other primitive, and
/// positions kept in memory chained each store to the next.
void Partition(const uint32_t* from, uint32_t* to, const uint8_t* side, size_t b, size_t mid, size_t e) {
  size_t l = b, r = mid;
  for (size_t i = b; i < e; ++i) {
    const uint32_t id = from[i];
    const size_t s = side[id];
    to[l ^ ((l ^ r) & (0 - s))] = id;
    l += s ^ 1, r += s;
  }
}

class MedianBuilder {
 public:
  MedianBuilder(const SplitInput& in, size_t leaf, size_t n, uint32_t* lists, uint8_t* side, uint32_t* perm,
                BvhNode* nodes)
      : in_(in), leaf_(leaf), n_(n), lists_(lists), side_(side), perm_(perm), nodes_(nodes) {}

  /// Nodes of a subtree over n primitives: every split puts whole leaves on
  /// each side, so a subtree has ceil(n / leaf) leaves. Each subtree is then
  /// written in place at its depth-first position, from any task.
  size_t NodeCount(size_t n) const { return 2 * ((n + leaf_ - 1) / leaf_) - 1; }

  /// The subtree of [b, e) at node `at`, whose sorted ranges are in buffer `parity`.
  void Subtree(uint32_t b, uint32_t e, int parity, size_t at, internal::TsanHandoff* handoff) {
    nodes_[at] = {b, e - b, 0};
    const size_t n = e - b;
    if (n <= leaf_) {
      std::memcpy(perm_ + b, List(parity, 0) + b, n * 4);
      return;
    }
    int axis = -1;
    float widest = 0.0f;
    for (int c = 0; c < 3; ++c) {
      const uint32_t* l = List(parity, c);
      const float extent = in_.centroid[c][l[e - 1]] - in_.centroid[c][l[b]];
      if (extent > widest) widest = extent, axis = c;
    }
    const size_t leaves = (n + leaf_ - 1) / leaf_;
    const uint32_t mid = static_cast<uint32_t>(b + (leaves + 1) / 2 * leaf_);
    const int a = axis < 0 ? 0 : axis;  // all centroids equal: any split is as good
    const uint32_t* split = List(parity, a);
    const size_t right_at = at + 1 + NodeCount(mid - b);
    nodes_[at].right = static_cast<uint32_t>(right_at);
    if (n <= 2 * leaf_) {  // two leaves: no child splits again
      std::memcpy(perm_ + b, split + b, n * 4);
      nodes_[at + 1] = {b, mid - b, 0};
      nodes_[right_at] = {mid, e - mid, 0};
      return;
    }
    const int next = parity ^ 1;
    const int c1 = a == 0 ? 1 : 0, c2 = a == 2 ? 1 : 2;  // the other two axes
    if (handoff != nullptr && n >= kParallelSplitFrom) {
      // The root's few levels: the marks in chunks, then the two other
      // axes' partitions and the split axis's copy as tasks.
      constexpr size_t kChunk = kParallelSplitFrom / 4;
      ForRangeIn(*handoff, (n + kChunk - 1) / kChunk, 1, [&](size_t c) {
        const size_t from = b + c * kChunk;
        MarkSides(split, side_, from, std::min<size_t>(e, from + kChunk), mid);
      });
      Invoke2(
          *handoff, [&] { Partition(List(parity, c1), List(next, c1), side_, b, mid, e); },
          [&] {
            Partition(List(parity, c2), List(next, c2), side_, b, mid, e);
            std::memcpy(List(next, a) + b, split + b, n * 4);
          });
    } else {
      MarkSides(split, side_, b, e, mid);
      std::memcpy(List(next, a) + b, split + b, n * 4);
      Partition(List(parity, c1), List(next, c1), side_, b, mid, e);
      Partition(List(parity, c2), List(next, c2), side_, b, mid, e);
    }
    if (handoff != nullptr && n >= kSerialRangeBelow) {
      Invoke2(
          *handoff, [&] { Subtree(b, mid, next, at + 1, handoff); }, [&] { Subtree(mid, e, next, right_at, handoff); });
      return;
    }
    Subtree(b, mid, next, at + 1, handoff);
    Subtree(mid, e, next, right_at, handoff);
  }

 private:
  uint32_t* List(int parity, int axis) const { return lists_ + (size_t(3 * parity + axis)) * n_; }

  const SplitInput& in_;
  size_t leaf_, n_;
  uint32_t* lists_;
  uint8_t* side_;
  uint32_t* perm_;
  BvhNode* nodes_;
};

}  // namespace

void BuildMedianTopology(const SplitInput& input, size_t leaf_size, int threads, Bvh::State& state) {
  const size_t n = input.count;
  internal::LargeVector<uint32_t> lists(6 * n);  // written before read, like side
  internal::LargeVector<uint8_t> side(n);
  internal::ResizeLarge(state.primitives, n);
  const bool parallel = UseThreads(threads, n, 4 * kSerialRangeBelow);
  for (int c = 0; c < 3; ++c) SortByKey(input.centroid[c].data(), n, lists.data() + c * n, threads, parallel);
  state.nodes.clear();
  internal::ResizeLarge(state.nodes, 2 * ((n + leaf_size - 1) / leaf_size) - 1);  // MedianBuilder::NodeCount
  MedianBuilder builder(input, leaf_size, n, lists.data(), side.data(), state.primitives.data(), state.nodes.data());
  if (!parallel) {
    builder.Subtree(0, static_cast<uint32_t>(n), 0, 0, nullptr);
  } else {
    InArena(threads,
            [&](internal::TsanHandoff& handoff) { builder.Subtree(0, static_cast<uint32_t>(n), 0, 0, &handoff); });
  }
}

}  // namespace bvkit::bvh_internal
