// Whole algorithms on a resolved target and thread count, without input
// validation: shared by the single-object API and the batch API.
#pragma once

#include "bvkit/compute.h"
#include "core/engine.h"

namespace bvkit::internal {

/// Validates the view and options (structure always; finiteness up front on
/// the scalar path, on the fly in SIMD kernels) and resolves the target.
Exec Prepare(const PointsView& points, const Options& options);

/// Any sphere method on `exec` (ComputeSphere without validation).
Sphere BuildSphere(const PointsView& points, SphereMethod method, const Exec& exec);

}  // namespace bvkit::internal
