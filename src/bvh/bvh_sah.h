// The binned-SAH topology (split="sah"): bvh_sah.cc.
#pragma once

#include <cstddef>

#include "bvh/bvh_state.h"

namespace bvkit::bvh_internal {

/// Builds state.nodes and state.primitives by binned SAH over the centroids.
void BuildSahTopology(const SplitInput& input, size_t leaf_size, int threads, Bvh::State& state);

}  // namespace bvkit::bvh_internal
