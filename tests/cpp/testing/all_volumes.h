// Every volume bvkit computes for one view, for comparing implementations
// (targets, thread counts, batches) bit for bit.
#pragma once

#include <string>
#include <vector>

#include "bvkit/bvkit.h"

namespace bvkit::testing {

struct AllVolumes {
  Aabb aabb;
  std::vector<KdopExtremes> kdops;  ///< k = 6, 14, 18, 26, 98, then a custom set
  std::vector<Kdop> plain_kdops;    ///< the same sets without extremes
  std::vector<Sphere> spheres;      ///< ritter, epos6, epos14, epos26, epos98
  MinimumSphere exact;
};

/// The custom normal set the comparisons use (unnormalised on purpose).
NormalSet TestCustomNormals();

AllVolumes ComputeAll(const PointsView& view, const Options& options);

/// Empty when equal bit for bit; otherwise what differs first.
std::string Difference(const AllVolumes& a, const AllVolumes& b);

}  // namespace bvkit::testing
