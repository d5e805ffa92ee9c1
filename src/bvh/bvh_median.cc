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

/// The float's order as an unsigned key (-0 taken as +0, as the comparison
/// x < y does).
inline uint32_t OrderKey(float f) {
  f += 0.0f;
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

/// ids[0..n) sorted by (key[id], id): LSD radix sort of (key << 32 | id),
/// 11 + 11 + 10 bits, stable.
void SortByKey(const float* key, size_t n, uint32_t* ids) {
  // Uninitialised (every entry is written before it is read): zeroing them
  // was a visible share of a median build.
  std::unique_ptr<uint64_t[]> a_store(new uint64_t[n]), b_store(new uint64_t[n]);
  uint64_t* a = a_store.get();
  uint64_t* b = b_store.get();
  constexpr int kDigits = 3;
  constexpr int kShift[kDigits] = {32, 43, 54};
  constexpr uint32_t kMask[kDigits] = {0x7FF, 0x7FF, 0x3FF};
  std::vector<uint32_t> count(kDigits * 2048, 0);
  for (size_t i = 0; i < n; ++i) {
    const uint64_t v = uint64_t(OrderKey(key[i])) << 32 | uint64_t(i);
    a[i] = v;
    for (int d = 0; d < kDigits; ++d) ++count[d * 2048 + ((v >> kShift[d]) & kMask[d])];
  }
  for (int d = 0; d < kDigits; ++d) {
    uint32_t* c = count.data() + d * 2048;
    uint32_t sum = 0;
    for (int k = 0; k < 2048; ++k) {
      const uint32_t x = c[k];
      c[k] = sum, sum += x;
    }
    for (size_t i = 0; i < n; ++i) {
      const uint64_t v = a[i];
      b[c[(v >> kShift[d]) & kMask[d]]++] = v;
    }
    std::swap(a, b);
  }
  for (size_t i = 0; i < n; ++i) ids[i] = static_cast<uint32_t>(a[i]);
}

/// side[id] = 0 for the ids of split[b, mid), 1 for those of split[mid, e).
/// (Separate functions with their own copies of the bounds: in the caller
/// they are captured by reference for the tasks, and every byte store would
/// reload them.)
void MarkSides(const uint32_t* split, uint8_t* side, size_t b, size_t mid, size_t e) {
  for (size_t i = b; i < mid; ++i) side[split[i]] = 0;
  for (size_t i = mid; i < e; ++i) side[split[i]] = 1;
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
  MedianBuilder(const SplitInput& in, size_t leaf, size_t n, uint32_t* lists, uint8_t* side, uint32_t* perm)
      : in_(in), leaf_(leaf), n_(n), lists_(lists), side_(side), perm_(perm) {}

  /// The subtree of [b, e), whose sorted ranges are in buffer `parity`.
  void Subtree(uint32_t b, uint32_t e, int parity, std::vector<BvhNode>& out, internal::TsanHandoff* handoff) {
    const size_t self = out.size();
    out.push_back({b, e - b, 0});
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
    if (n <= 2 * leaf_) {  // two leaves: no child splits again
      std::memcpy(perm_ + b, split + b, n * 4);
      out.push_back({b, mid - b, 0});
      out[self].right = static_cast<uint32_t>(out.size());
      out.push_back({mid, e - mid, 0});
      return;
    }
    MarkSides(split, side_, b, mid, e);
    const int next = parity ^ 1;
    std::memcpy(List(next, a) + b, split + b, n * 4);
    for (int c = 0; c < 3; ++c) {
      if (c != a) Partition(List(parity, c), List(next, c), side_, b, mid, e);
    }
    if (handoff != nullptr && n >= kSerialRangeBelow) {
      std::vector<BvhNode> lo, hi;
      lo.reserve(2 * (mid - b) / leaf_ + 2);
      hi.reserve(2 * (e - mid) / leaf_ + 2);
      Invoke2(*handoff, [&] { Subtree(b, mid, next, lo, handoff); }, [&] { Subtree(mid, e, next, hi, handoff); });
      Append(lo, out);
      out[self].right = static_cast<uint32_t>(out.size());
      Append(hi, out);
      return;
    }
    Subtree(b, mid, next, out, handoff);
    out[self].right = static_cast<uint32_t>(out.size());
    Subtree(mid, e, next, out, handoff);
  }

 private:
  uint32_t* List(int parity, int axis) const { return lists_ + (size_t(3 * parity + axis)) * n_; }

  static void Append(const std::vector<BvhNode>& part, std::vector<BvhNode>& out) {
    const uint32_t base = static_cast<uint32_t>(out.size());
    for (BvhNode node : part) {
      if (!node.leaf()) node.right += base;
      out.push_back(node);
    }
  }

  const SplitInput& in_;
  size_t leaf_, n_;
  uint32_t* lists_;
  uint8_t* side_;
  uint32_t* perm_;
};

}  // namespace

void BuildMedianTopology(const SplitInput& input, size_t leaf_size, int threads, Bvh::State& state) {
  const size_t n = input.count;
  std::unique_ptr<uint32_t[]> lists(new uint32_t[6 * n]);  // written before read, like side
  std::unique_ptr<uint8_t[]> side(new uint8_t[n]);
  state.primitives.resize(n);
  const bool parallel = UseThreads(threads, n, 4 * kSerialRangeBelow);
  ForRange(threads, parallel, 3, 1, [&](size_t c) { SortByKey(input.centroid[c].data(), n, lists.get() + c * n); });
  state.nodes.clear();
  state.nodes.reserve(2 * n / leaf_size + 2);
  MedianBuilder builder(input, leaf_size, n, lists.get(), side.get(), state.primitives.data());
  if (!parallel) {
    builder.Subtree(0, static_cast<uint32_t>(n), 0, state.nodes, nullptr);
  } else {
    InArena(threads, [&](internal::TsanHandoff& handoff) {
      builder.Subtree(0, static_cast<uint32_t>(n), 0, state.nodes, &handoff);
    });
  }
  state.nodes.shrink_to_fit();
}

}  // namespace bvkit::bvh_internal
