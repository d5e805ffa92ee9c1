// The tree's shape: top-down splits of primitive centroids into a flat,
// depth-first node array.
//
// Binned SAH (the AABB surface area of each side's primitive boxes, 32 bins
// per axis, as Wald 2007) or the median along the widest centroid extent,
// placed at a multiple of the leaf size so that every leaf but one is full.
// Every decision is a function of the node's primitives (ties broken by
// primitive index), and std::nth_element / std::partition are deterministic
// for a given input order, so the tree is the same for any thread count:
// threads only decide which task builds which subtree.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "bvh/bvh_parallel.h"
#include "bvh/bvh_state.h"

namespace bvkit::bvh_internal {
namespace {

constexpr int kMaxBins = 32;
/// Ranges of fewer primitives are built serially inside one task.
constexpr size_t kSerialRangeBelow = 4096;
/// Ranges of more primitives are binned in parallel chunks of this size.
constexpr size_t kBinChunk = 64 * 1024;
/// Below this depth SAH splits; deeper (pathological inputs) the median split
/// guarantees a logarithmic remaining depth.
constexpr int kMaxSahDepth = 64;

struct Box {
  float lo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity()};
  float hi[3] = {-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity()};
  void Merge(const Box& o) {
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], o.lo[c]), hi[c] = std::max(hi[c], o.hi[c]);
  }
  /// Half the surface area, in double (the cost only compares areas).
  double HalfArea() const {
    if (lo[0] > hi[0]) return 0.0;
    const double dx = double(hi[0]) - lo[0], dy = double(hi[1]) - lo[1], dz = double(hi[2]) - lo[2];
    return dx * dy + dy * dz + dz * dx;
  }
};

struct Bins {
  uint32_t count[3][kMaxBins] = {};
  Box box[3][kMaxBins];
  void Merge(const Bins& o, int bins) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < bins; ++b) count[a][b] += o.count[a][b], box[a][b].Merge(o.box[a][b]);
    }
  }
};

/// Maps a centroid coordinate to its bin; the same formula bins and partitions.
struct BinMap {
  float lo[3] = {0, 0, 0}, scale[3] = {0, 0, 0};
  int bins = kMaxBins;
  int Of(int axis, float c) const {
    const float t = (c - lo[axis]) * scale[axis];
    const int b = t > 0.0f ? static_cast<int>(t) : 0;
    return std::min(b, bins - 1);
  }
};

/// A primitive as the splits move it: its centroid beside its index, so that
/// nth_element and partition read contiguous memory instead of following
/// the index into the centroid arrays on every comparison.
struct Item {
  float c[3];
  uint32_t id;
};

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
    Box box;
    for (uint32_t i = b; i < e; ++i) {
      for (int c = 0; c < 3; ++c) {
        const float v = perm_[i].c[c];
        box.lo[c] = std::min(box.lo[c], v), box.hi[c] = std::max(box.hi[c], v);
      }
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
    if (split_ == BvhSplit::kSah && axis >= 0 && depth < kMaxSahDepth) {
      const uint32_t mid = SahSplit(b, e, cb, handoff);
      if (mid > b && mid < e) return mid;
    }
    return MedianSplit(b, e, axis);
  }

  uint32_t MedianSplit(uint32_t b, uint32_t e, int axis) const {
    const size_t leaves = (e - b + leaf_ - 1) / leaf_;
    const uint32_t mid = static_cast<uint32_t>(b + (leaves + 1) / 2 * leaf_);
    if (axis < 0) return mid;  // all centroids equal: any split is as good; keep the order
    std::nth_element(perm_ + b, perm_ + mid, perm_ + e, [axis](const Item& x, const Item& y) {
      return x.c[axis] < y.c[axis] || (x.c[axis] == y.c[axis] && x.id < y.id);
    });
    return mid;
  }

  void BinRange(uint32_t b, uint32_t e, const BinMap& map, Bins& bins) const {
    for (uint32_t i = b; i < e; ++i) {
      const uint32_t p = perm_[i].id;
      Box prim;
      for (int c = 0; c < 3; ++c) prim.lo[c] = in_.lo[c][p], prim.hi[c] = in_.hi[c][p];
      for (int a = 0; a < 3; ++a) {
        const int k = map.Of(a, perm_[i].c[a]);
        ++bins.count[a][k];
        bins.box[a][k].Merge(prim);
      }
    }
  }

  uint32_t SahSplit(uint32_t b, uint32_t e, const Box& cb, internal::TsanHandoff* handoff) {
    const size_t n = e - b;
    BinMap map;
    map.bins = static_cast<int>(std::min<size_t>(kMaxBins, std::max<size_t>(2, n)));
    for (int c = 0; c < 3; ++c) {
      const float extent = cb.hi[c] - cb.lo[c];
      map.lo[c] = cb.lo[c];
      // Slightly under bins / extent, so that the maximum lands in the last bin.
      map.scale[c] = extent > 0.0f ? float(map.bins) * (1.0f - 0x1p-20f) / extent : 0.0f;
    }
    Bins bins;
    if (handoff != nullptr && n > 2 * kBinChunk) {
      const size_t chunks = (n + kBinChunk - 1) / kBinChunk;
      std::vector<Bins> parts(chunks);
      Invoke2ForChunks(*handoff, chunks, [&](size_t c) {
        const uint32_t cb0 = static_cast<uint32_t>(b + c * kBinChunk);
        const uint32_t ce = static_cast<uint32_t>(std::min<size_t>(e, b + (c + 1) * kBinChunk));
        BinRange(cb0, ce, map, parts[c]);
      });
      for (const Bins& part : parts) bins.Merge(part, map.bins);  // exact: sums and min/max
    } else {
      BinRange(b, e, map, bins);
    }
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1, best_bin = -1;
    double right_area[kMaxBins];
    uint32_t right_count[kMaxBins];
    for (int a = 0; a < 3; ++a) {
      if (map.scale[a] == 0.0f) continue;
      Box acc;
      uint32_t count = 0;
      for (int k = map.bins - 1; k > 0; --k) {
        acc.Merge(bins.box[a][k]);
        count += bins.count[a][k];
        right_area[k] = acc.HalfArea(), right_count[k] = count;
      }
      acc = Box();
      count = 0;
      for (int k = 0; k < map.bins - 1; ++k) {
        acc.Merge(bins.box[a][k]);
        count += bins.count[a][k];
        if (count == 0 || right_count[k + 1] == 0) continue;
        const double cost = acc.HalfArea() * count + right_area[k + 1] * right_count[k + 1];
        if (cost < best_cost) best_cost = cost, best_axis = a, best_bin = k;
      }
    }
    if (best_axis < 0) return b;
    Item* mid = std::partition(perm_ + b, perm_ + e,
                               [&](const Item& p) { return map.Of(best_axis, p.c[best_axis]) <= best_bin; });
    return static_cast<uint32_t>(mid - perm_);
  }

  template <typename Body>
  void Invoke2ForChunks(internal::TsanHandoff& handoff, size_t chunks, Body&& body) {
    handoff.BeforeFork();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
      handoff.TaskBegin();
      for (size_t c = r.begin(); c < r.end(); ++c) body(c);
      handoff.TaskEnd();
    });
    handoff.AfterJoin();
  }

  const SplitInput& in_;
  BvhSplit split_;
  size_t leaf_;
  int threads_;
  Item* perm_;
};

}  // namespace

void BuildTopology(const SplitInput& input, BvhSplit split, size_t leaf_size, int threads, Bvh::State& state) {
  const size_t n = input.count;
  std::vector<Item> items(n);
  for (size_t i = 0; i < n; ++i) {
    items[i] = {{input.centroid[0][i], input.centroid[1][i], input.centroid[2][i]}, static_cast<uint32_t>(i)};
  }
  state.nodes.clear();
  state.nodes.reserve(2 * n / leaf_size + 2);
  Builder builder(input, split, leaf_size, threads, items.data());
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

}  // namespace bvkit::bvh_internal
