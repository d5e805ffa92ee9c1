// The simultaneous descent of two trees (or of one tree against itself):
// node pairs whose volumes may meet are split, the larger node first, down
// to leaf pairs, whose triangles are compared exactly (docs/collide.md).
#pragma once

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "bvkit/bvh.h"
#include "bvkit/collide.h"
#include "bvkit/errors.h"
#include "collide/collide_frame.h"
#include "collide/node_tests.h"
#include "collide/tri_tri.h"

namespace bvkit::internal {

/// One mesh of a query: its tree, the vertices the tree bounds, and the
/// motion its triangles are moved by before the exact test (nullptr: none).
struct MeshSide {
  const Bvh* tree;
  PointsView vertices;
  const RigidMotion* move;
  const char* name;
};

/// A leaf's triangles gathered in double (moved when the side moves), with
/// their closed boxes, original indices and vertex indices.
struct LeafTriangles {
  uint32_t node = UINT32_MAX;
  size_t count = 0;
  std::vector<Vec3> corners;          ///< 3 per triangle
  std::vector<double> boxes;          ///< lo xyz, hi xyz per triangle
  std::vector<uint32_t> ids;          ///< original triangle index
  std::vector<uint32_t> verts;        ///< 3 vertex indices per triangle
  std::vector<TrianglePlane> planes;  ///< per triangle, for the exact test (made on first use)
  std::vector<uint8_t> plane_made;    ///< whether planes[p] is made
  const TrianglePlane& Plane(size_t p) {
    if (!plane_made[p]) planes[p] = MakeTrianglePlane(&corners[3 * p]), plane_made[p] = 1;
    return planes[p];
  }
};

void GatherLeaf(const MeshSide& side, uint32_t node, LeafTriangles& out);

/// What a query shares across its tasks.
struct QueryShared {
  const CollideFrame* frame;
  MeshSide a, b;
  bool first = false;        ///< stop at the first pair
  bool self = false;         ///< a and b are one tree: unordered pairs without shared vertices
  std::atomic<bool>* found;  ///< first: set when a pair is found (every task stops)
};

struct TaskResult {
  std::vector<TrianglePair> pairs;
  CollideStats stats;
};

struct NodePair {
  uint32_t a, b;
};

inline bool BoxesTouch(const double* p, const double* q) {
  return p[0] <= q[3] && q[0] <= p[3] && p[1] <= q[4] && q[1] <= p[4] && p[2] <= q[5] && q[2] <= p[5];
}

/// The largest side of the box around two closed boxes: at least every
/// |coordinate difference| between points of the two (rounding is monotone).
inline double CommonExtent(const double* p, const double* q) {
  double e = 0;
  for (int c = 0; c < 3; ++c) {
    const double lo = p[c] < q[c] ? p[c] : q[c];
    const double hi = p[3 + c] > q[3 + c] ? p[3 + c] : q[3 + c];
    const double d = hi - lo;
    e = d > e ? d : e;
  }
  return e;
}

template <class GA, class GB>
class Traversal {
  struct KeepAll {  // Run's donate: offers nothing
    bool operator()(const NodePair&) const { return false; }
  };

 public:
  Traversal(const QueryShared& q, const GA& ga, const GB& gb, const Faces& faces)
      : q_(q), ga_(ga), gb_(gb), faces_(faces), na_(q.a.tree->nodes().data()), nb_(q.b.tree->nodes().data()) {
    // Slab trees: a's node gets intervals along b's cones, b's along a's.
    cache_a_.l.resize(q.frame->plan.b.size()), cache_a_.h.resize(q.frame->plan.b.size());
    cache_b_.l.resize(q.frame->plan.a.size()), cache_b_.h.resize(q.frame->plan.a.size());
  }

  /// Handles the pair (i, j): prunes it, tests a leaf pair, or pushes the
  /// child pairs through push(i', j').
  template <class Push>
  void Process(uint32_t i, uint32_t j, TaskResult& out, Push&& push) {
    const BvhNode& x = na_[i];
    const BvhNode& y = nb_[j];
    if (q_.self && i == j) {
      if (x.leaf()) {
        LeafPair(i, j, out);
      } else {
        push(i + 1, i + 1), push(i + 1, x.right), push(x.right, x.right);
      }
      return;
    }
    ++out.stats.node_tests;
    if (q_.frame->prune) {
      if (i != cur_a_) ga_.Load(i, va_), cur_a_ = i, SetCache(va_, cache_a_);
      if (j != cur_b_) gb_.Load(j, vb_), cur_b_ = j, SetCache(vb_, cache_b_);
      if (Disjoint(*q_.frame, faces_, va_, vb_)) return;
    }
    if (x.leaf() && y.leaf()) {
      LeafPair(i, j, out);
    } else if (y.leaf() || (!x.leaf() && SplitA(i, j))) {
      // The far child's volume is fetched while the near one is tested.
      ga_.Prefetch(x.right), __builtin_prefetch(na_ + x.right);
      if (q_.first && RightFirst(ga_, i + 1, x.right, gb_.Center(j))) {
        push(i + 1, j), push(x.right, j);
      } else {
        push(x.right, j), push(i + 1, j);
      }
    } else {
      gb_.Prefetch(y.right), __builtin_prefetch(nb_ + y.right);
      if (q_.first && RightFirst(gb_, j + 1, y.right, ga_.Center(i))) {
        push(i, j + 1), push(i, y.right);
      } else {
        push(i, y.right), push(i, j + 1);
      }
    }
  }

  /// Depth-first from (i, j).
  void Run(uint32_t i, uint32_t j, TaskResult& out) { RunDonating(i, j, 0, out, KeepAll{}); }

  /// As Run, offering pending pairs to donate(pair), which returns whether
  /// it took the pair (to another task): the oldest first, as those are the
  /// nearest the start and so the largest, and only pairs over `min_count`
  /// primitives together. Whoever runs a pair, each is processed once, so
  /// the pairs found and the counts are the same.
  template <class Donate>
  void RunDonating(uint32_t i, uint32_t j, size_t min_count, TaskResult& out, Donate&& donate) {
    // An index into a vector sized ahead and grown by doubling: the push
    // stays inline (vector::push_back was not inlined here).
    if (stack_.size() < 64) stack_.resize(64);
    size_t bottom = 0, top = 0;
    stack_[top++] = {i, j};
    auto push = [this, &top](uint32_t u, uint32_t v) {
      if (top == stack_.size()) stack_.resize(2 * top);
      stack_[top++] = {u, v};
    };
    while (top > bottom) {
      if (q_.first && q_.found->load(std::memory_order_relaxed)) return;
      const NodePair p = stack_[--top];
      Process(p.a, p.b, out, push);
      if constexpr (!std::is_same_v<std::decay_t<Donate>, KeepAll>) {  // Run offers nothing
        while (top - bottom >= 2) {
          const NodePair& oldest = stack_[bottom];
          if (size_t(na_[oldest.a].count) + nb_[oldest.b].count < min_count || !donate(oldest)) break;
          ++bottom;
        }
      }
    }
  }

 private:
  void LeafPair(uint32_t i, uint32_t j, TaskResult& out) {
    ++out.stats.leaf_pairs;
    if (la_.node != i) GatherLeaf(q_.a, i, la_);
    if (lb_.node != j) GatherLeaf(q_.b, j, lb_);
    const bool same = q_.self && i == j;
    for (size_t p = 0; p < la_.count; ++p) {
      const double* bp = &la_.boxes[6 * p];
      for (size_t r = same ? p + 1 : 0; r < lb_.count; ++r) {
        if (!BoxesTouch(bp, &lb_.boxes[6 * r])) continue;
        if (q_.self && SharesVertex(&la_.verts[3 * p], &lb_.verts[3 * r])) continue;
        ++out.stats.triangle_tests;
        if (!TrianglesIntersect(&la_.corners[3 * p], la_.Plane(p), &lb_.corners[3 * r], lb_.Plane(r),
                                CommonExtent(bp, &lb_.boxes[6 * r]))) {
          continue;
        }
        uint32_t u = la_.ids[p], v = lb_.ids[r];
        if (q_.self && v < u) std::swap(u, v);
        out.pairs.push_back({u, v});
        if (q_.first) {
          q_.found->store(true, std::memory_order_relaxed);
          return;
        }
      }
    }
  }

  /// CollideAny's order: whether the right child goes first, being nearer
  /// the other node's center c by the getter's FirstHitKey (the left one
  /// otherwise, as for all pairs).
  template <class G>
  static bool RightFirst(const G& g, uint32_t left, uint32_t right, const Vec3& c) {
    return g.FirstHitKey(right, c) < g.FirstHitKey(left, c);
  }

  /// Split the larger volume (its box's extent sum; a sphere's 2 sqrt(3) r):
  /// 1-6% fewer node tests than splitting the node with more primitives.
  bool SplitA(uint32_t i, uint32_t j) const { return ga_.Size(i) >= gb_.Size(j); }

  template <class V>
  static void SetCache(V& v, IntervalCache& c) {
    if constexpr (std::is_same_v<V, SlabA> || std::is_same_v<V, SlabB>) {
      c.filled = false;
      v.cache = &c;
    }
  }

  static bool SharesVertex(const uint32_t* s, const uint32_t* t) {
    for (int k = 0; k < 3; ++k) {
      if (s[k] == t[0] || s[k] == t[1] || s[k] == t[2]) return true;
    }
    return false;
  }

  const QueryShared& q_;
  const GA& ga_;
  const GB& gb_;
  const Faces& faces_;
  const BvhNode* na_;
  const BvhNode* nb_;
  std::vector<NodePair> stack_;
  LeafTriangles la_, lb_;
  // The current node volumes (with their interval caches).
  uint32_t cur_a_ = UINT32_MAX, cur_b_ = UINT32_MAX;
  IntervalCache cache_a_, cache_b_;
  decltype(std::declval<const GA&>()(0)) va_{};
  decltype(std::declval<const GB&>()(0)) vb_{};
};

}  // namespace bvkit::internal
