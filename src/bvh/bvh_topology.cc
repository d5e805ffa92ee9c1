// The tree's shape: top-down splits of primitive centroids into a flat,
// depth-first node array. split="sah" builds in bvh_sah.cc (binned SAH over
// the primitives' AABB areas), split="median" in bvh_median.cc (the median
// along the widest centroid extent, at a multiple of the leaf size). Both
// decide from the primitives alone (ties by index), so the tree is the same
// for any thread count.
#include "bvh/bvh_sah.h"
#include "bvh/bvh_state.h"

namespace bvkit::bvh_internal {

void BuildTopology(const SplitInput& input, BvhSplit split, size_t leaf_size, int threads, Bvh::State& state) {
  if (split == BvhSplit::kSah) return BuildSahTopology(input, leaf_size, threads, state);
  BuildMedianTopology(input, leaf_size, threads, state);
}

}  // namespace bvkit::bvh_internal
