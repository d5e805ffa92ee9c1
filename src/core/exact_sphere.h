// The fast exact minimum sphere: a core-set loop seeded by EPOS-26.
#pragma once

#include <vector>

#include "bvkit/partial.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"
#include "core/engine.h"

namespace bvkit::internal {

/// Exact minimum sphere by core sets (docs/tuning.md: 1 to 3 passes on
/// every shared mesh): solve exactly (min_sphere_solver.h) on the 26-DOP's
/// extremal points; while points lie outside by more than 2^-40 relative, add
/// the 16 farthest and solve again. The last pass also rounds the radius
/// outward over every point. After kMaxCoreSetRounds each round adds twice
/// as many points as the one before, so it always terminates with the right
/// sphere (MinimumSphereSearch in bvkit/partial.h, shared with bvkit.dask).
/// The passes run on exec's target and threads with identical results.
MinimumSphere CoreSetMinimumSphere(const PointsView& points, const Exec& exec);

inline constexpr int kMaxCoreSetRounds = MinimumSphereSearch::kRoundsBeforeDoubling;
/// A point counts as outside a round's sphere when farther than r (1 + 2^-40);
/// each round adds the kCoreSetAddPerRound farthest such points.
inline constexpr double kCoreSetTolerance = 0x1p-40;
inline constexpr size_t kCoreSetAddPerRound = 16;

/// One core-set round's solve: the exact sphere of `candidates` (in a scaled
/// local frame), its radius rounded outward over the candidates, and the
/// support as positions in `candidates`. Cost: the solver on m points.
struct CandidateSphere {
  Sphere sphere;
  std::vector<size_t> support;
};
CandidateSphere SolveCandidates(const std::vector<Vec3>& candidates);

}  // namespace bvkit::internal
