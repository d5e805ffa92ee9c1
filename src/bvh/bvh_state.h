// What a Bvh holds, and the three steps that make it: the topology
// (bvh_topology.cc), the node volumes (bvh_slabs.cc for AABB and k-DOP,
// bvh_fitted.cc for spheres and OBBs), and the byte form (bvh_bytes.cc).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "base/kdop_raw.h"
#include "base/large_vector.h"
#include "bvh/bvh_obb_fit.h"
#include "bvkit/bvh.h"
#include "core/engine.h"

namespace bvkit {

/// The refit workspace: kept so that a refit allocates nothing once warm.
struct BvhWorkspace {
  internal::LargeVector<float> proj32, raw32;     ///< per-vertex projections and per-node raw rows (float input)
  internal::LargeVector<double> proj64, raw64;    ///< the same in double (float64 input, or the wide mode)
  std::vector<double> finished_lo, finished_hi;   ///< per-node double bounds before float rounding
  std::vector<uint32_t> index_scratch;            ///< sphere/OBB trees: a node's vertex list
  std::vector<double> corners;                    ///< OBB trees: corner x, then y, then z, in tree order
  std::vector<bvh_internal::ObbMoments> moments;  ///< OBB trees: per node
};

struct Bvh::State {
  BvhVolume volume;
  BvhSplit split = BvhSplit::kSah;
  size_t leaf_size = 4;
  bool triangles = true;
  size_t vertex_count = 0;

  std::vector<BvhNode> nodes;
  std::vector<uint32_t> primitives;  ///< original indices in tree order
  std::vector<uint32_t> faces;       ///< 3 corners per primitive in tree order (triangles only)

  NormalSet normals;                    ///< k-DOP trees (the 6-DOP's axes for AABB trees)
  internal::FinishPlan plan32, plan64;  ///< k-DOP trees: the finish's constants per precision
  std::vector<Vec3> slab_normals;
  Vec3 origin;
  size_t slab_count = 0;
  std::vector<float> lo, hi;  ///< AABB and k-DOP trees: nodes x slab_count
  std::vector<Sphere> spheres;
  std::vector<Obb> obbs;

  BvhWorkspace workspace;

  /// Node i's vertices (buffer indices), duplicates possible: its primitives' corners.
  template <typename F>
  void ForEachVertex(size_t node, F&& f) const {
    const BvhNode& n = nodes[node];
    if (triangles) {
      for (size_t k = 3 * size_t(n.first); k < 3 * size_t(n.first + n.count); ++k) f(faces[k]);
    } else {
      for (size_t p = n.first; p < n.first + n.count; ++p) f(primitives[p]);
    }
  }
  /// One past the last node of node i's subtree (subtrees are contiguous).
  size_t SubtreeEnd(size_t i) const {
    while (!nodes[i].leaf()) i = nodes[i].right;
    return i + 1;
  }
};

namespace bvh_internal {

/// Primitive boxes and centroids for the splits, in float, scaled by a power
/// of two so that any finite input fits (split decisions only: the volumes
/// come from the vertices). Boxes for split="sah", centroids for "median".
struct SplitInput {
  size_t count = 0;
  internal::LargeVector<float> lo[3], hi[3], centroid[3];
};

/// Builds the nodes and the permutation (state.nodes, state.primitives).
void BuildTopology(const SplitInput& input, BvhSplit split, size_t leaf_size, int threads, Bvh::State& state);
/// BuildTopology for split="median" (bvh_median.cc).
void BuildMedianTopology(const SplitInput& input, size_t leaf_size, int threads, Bvh::State& state);

/// Node volumes from `vertices` (validated: finite, vertex_count rows).
/// `box`: the exact box of all vertices (decides the wide mode, as NeedsWidePass).
void ComputeSlabVolumes(Bvh::State& state, const PointsView& vertices, const internal::Exec& exec, const Aabb& box);
void ComputeFittedVolumes(Bvh::State& state, const PointsView& vertices, const Options& options);

/// The largest float <= x (x finite or infinite, not NaN): the float bound
/// that still contains everything x bounds. Steps one float down by the bits
/// (libm's nextafter was a visible cost over every node and slab), with
/// selects rather than branches (whether the conversion rounded up is a coin
/// toss per slab, and mispredicted branches were most of the tree's finish).
inline float RoundDown(double x) {
  const float f = static_cast<float>(x);
  uint32_t b;
  std::memcpy(&b, &f, 4);
  // Away from zero for negatives, toward zero for positives (inf -> FLT_MAX);
  // from +-0 to -denorm_min.
  const uint32_t away = b + ((b >> 31) << 1) - 1;
  const uint32_t stepped = (b << 1) == 0 ? 0x80000001u : away;
  const uint32_t r = static_cast<double>(f) > x ? stepped : b;
  float out;
  std::memcpy(&out, &r, 4);
  return out;
}
inline float RoundUp(double x) { return -RoundDown(-x); }

}  // namespace bvh_internal
}  // namespace bvkit
