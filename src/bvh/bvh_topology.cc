// The tree's shape: top-down splits of primitive centroids into a flat,
// depth-first node array.
//
// The median along the widest centroid extent, placed at a multiple of the
// leaf size so that every leaf but one is full; split="sah" builds in
// bvh_sah.cc.
// Every decision is a function of the node's primitives (ties broken by
// primitive index), and std::nth_element / std::partition are deterministic
// for a given input order, so the tree is the same for any thread count:
// threads only decide which task builds which subtree.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "bvh/bvh_parallel.h"
#include "bvh/bvh_sah.h"
#include "bvh/bvh_state.h"

namespace bvkit::bvh_internal {
namespace {

/// Ranges of fewer primitives are built serially inside one task.
constexpr size_t kSerialRangeBelow = 4096;

/// Four floats in one vector register (GCC/Clang vector extension: SSE on
/// x86, NEON on Arm); lane 3 is unused.
typedef float V4 __attribute__((vector_size(16)));

inline V4 Min(V4 a, V4 b) { return b < a ? b : a; }
inline V4 Max(V4 a, V4 b) { return a < b ? b : a; }

/// Trivially constructible (arrays of bins are initialised only as far as
/// used); Box::Empty() is the empty box.
struct Box {
  V4 lo, hi;
  static Box Empty() {
    constexpr float inf = std::numeric_limits<float>::infinity();
    return {V4{inf, inf, inf, 0.0f}, V4{-inf, -inf, -inf, 0.0f}};
  }
  void Merge(const Box& o) { lo = Min(lo, o.lo), hi = Max(hi, o.hi); }
};

/// A primitive as the splits move it: its centroid beside its index, so that
/// selection and partitioning read contiguous memory instead of following
/// the index on every access.
struct MedianItem {
  float c[3];
  uint32_t id;
};
/// Medians of ranges of at least this many primitives are found by a
/// histogram of the centroids (min(n, 1024) bins; two branch-free passes) and
/// nth_element only inside the bin holding the median; nth_element alone
/// mispredicted about every other comparison.
constexpr size_t kSelectByHistogramAbove = 48;
constexpr int kSelectBins = 1024;

template <typename Item>
class Builder {
 public:
  Builder(const SplitInput& in, BvhSplit split, size_t leaf, int threads, Item* perm)
      : in_(in), split_(split), leaf_(leaf), threads_(threads), perm_(perm) {}

  void Subtree(uint32_t b, uint32_t e, int depth, std::vector<BvhNode>& out, internal::TsanHandoff* handoff) {
    const size_t self = out.size();
    out.push_back({b, e - b, 0});
    if (e - b <= leaf_) return;
    const uint32_t mid = Split(b, e, depth, handoff);
    if (handoff != nullptr && e - b >= kSerialRangeBelow) {
      std::vector<BvhNode> left, right;
      left.reserve(2 * (mid - b) / leaf_ + 2);
      right.reserve(2 * (e - mid) / leaf_ + 2);
      Invoke2(
          *handoff, [&] { Subtree(b, mid, depth + 1, left, handoff); },
          [&] { Subtree(mid, e, depth + 1, right, handoff); });
      Append(left, out);
      out[self].right = static_cast<uint32_t>(out.size());
      Append(right, out);
      return;
    }
    Subtree(b, mid, depth + 1, out, handoff);
    out[self].right = static_cast<uint32_t>(out.size());
    Subtree(mid, e, depth + 1, out, handoff);
  }

 private:
  /// A subtree built in its own array (root at 0) moved to the end of `out`.
  static void Append(const std::vector<BvhNode>& part, std::vector<BvhNode>& out) {
    const uint32_t base = static_cast<uint32_t>(out.size());
    for (BvhNode n : part) {
      if (!n.leaf()) n.right += base;
      out.push_back(n);
    }
  }

  Box CentroidBounds(uint32_t b, uint32_t e) const {
    Box box = Box::Empty();
    for (uint32_t i = b; i < e; ++i) {
      const V4 c = {perm_[i].c[0], perm_[i].c[1], perm_[i].c[2], 0.0f};
      box.lo = Min(box.lo, c), box.hi = Max(box.hi, c);
    }
    return box;
  }

  uint32_t Split(uint32_t b, uint32_t e, int depth, internal::TsanHandoff* handoff) {
    const Box cb = CentroidBounds(b, e);
    int axis = -1;
    float widest = 0.0f;
    for (int c = 0; c < 3; ++c) {
      const float extent = cb.hi[c] - cb.lo[c];
      if (extent > widest) widest = extent, axis = c;
    }
    return MedianSplit(b, e, axis, cb);
  }

  /// Splits at a multiple of the leaf size: the primitives before `mid` are
  /// the smallest by (centroid[axis], index), a set that does not depend on
  /// how it is found.
  uint32_t MedianSplit(uint32_t b, uint32_t e, int axis, const Box& cb) const {
    const size_t leaves = (e - b + leaf_ - 1) / leaf_;
    const uint32_t mid = static_cast<uint32_t>(b + (leaves + 1) / 2 * leaf_);
    if (axis < 0) return mid;  // all centroids equal: any split is as good; keep the order
    const auto less = [axis](const Item& x, const Item& y) {
      return x.c[axis] < y.c[axis] || (x.c[axis] == y.c[axis] && x.id < y.id);
    };
    const size_t n = e - b;
    if (n < kSelectByHistogramAbove) {
      std::nth_element(perm_ + b, perm_ + mid, perm_ + e, less);
      return mid;
    }
    // Bins are monotone in the key, so the median's bin holds it and every
    // primitive of a lower bin precedes it.
    const float lo = cb.lo[axis];
    const int bins = static_cast<int>(std::min<size_t>(kSelectBins, n));
    const float scale = float(bins) * (1.0f - 0x1p-20f) / (cb.hi[axis] - lo);
    const auto bin = [&](const Item& it) {
      const float t = (it.c[axis] - lo) * scale;
      const int k = t > 0.0f ? static_cast<int>(t) : 0;
      return std::min(k, bins - 1);
    };
    uint32_t hist[kSelectBins];
    std::fill(hist, hist + bins, 0u);
    for (uint32_t i = b; i < e; ++i) ++hist[bin(perm_[i])];
    const size_t rank = mid - b;
    size_t before = 0;
    int k = 0;
    while (before + hist[k] <= rank) before += hist[k++];
    thread_local std::vector<Item> scratch;
    if (scratch.size() < n) scratch.resize(n);
    size_t at[3] = {0, before, before + hist[k]};
    for (uint32_t i = b; i < e; ++i) {
      const int kb = bin(perm_[i]);
      const int region = (kb > k) + (kb >= k);
      scratch[at[region]++] = perm_[i];
    }
    std::copy(scratch.begin(), scratch.begin() + static_cast<ptrdiff_t>(n), perm_ + b);
    std::nth_element(perm_ + b + before, perm_ + mid, perm_ + b + before + hist[k], less);
    return mid;
  }

  const SplitInput& in_;
  BvhSplit split_;
  size_t leaf_;
  int threads_;
  Item* perm_;
};

template <typename Item>
void BuildWith(const SplitInput& input, BvhSplit split, size_t leaf_size, int threads, Bvh::State& state) {
  const size_t n = input.count;
  std::vector<Item> items(n);
  for (size_t i = 0; i < n; ++i) {
    Item& it = items[i];
    for (int c = 0; c < 3; ++c) it.c[c] = input.centroid[c][i];
    it.id = static_cast<uint32_t>(i);
  }
  state.nodes.clear();
  state.nodes.reserve(2 * n / leaf_size + 2);
  Builder<Item> builder(input, split, leaf_size, threads, items.data());
  if (!UseThreads(threads, n, 4 * kSerialRangeBelow)) {
    builder.Subtree(0, static_cast<uint32_t>(n), 0, state.nodes, nullptr);
  } else {
    InArena(threads, [&](internal::TsanHandoff& handoff) {
      builder.Subtree(0, static_cast<uint32_t>(n), 0, state.nodes, &handoff);
    });
  }
  state.nodes.shrink_to_fit();
  state.primitives.resize(n);
  for (size_t i = 0; i < n; ++i) state.primitives[i] = items[i].id;
}

}  // namespace

void BuildTopology(const SplitInput& input, BvhSplit split, size_t leaf_size, int threads, Bvh::State& state) {
  if (split == BvhSplit::kSah) return BuildSahTopology(input, leaf_size, threads, state);
  BuildWith<MedianItem>(input, split, leaf_size, threads, state);
}

}  // namespace bvkit::bvh_internal
