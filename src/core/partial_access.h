// Private access to the partial types for the library's own drivers (the
// engine's exact sphere, the byte readers), which build them from raw passes.
#pragma once

#include <vector>

#include "bvkit/partial.h"
#include "core/engine.h"
#include "kernels/sphere_kernels.h"

#include "bvkit/errors.h"
#include "core/validate.h"

namespace bvkit {
namespace internal {

/// Validation and target as the single calls do it, rows named from
/// `first_position` (the chunk's first row in the whole set).
Exec PrepareChunk(const PointsView& chunk, size_t first_position, const Options& options);

/// Runs `pass`; a non-finite coordinate's error names its row in the whole set.
template <class Pass>
auto NamingRows(const PointsView& chunk, size_t first_position, Pass&& pass) {
  try {
    return pass();
  } catch (const InputError&) {
    ValidateFinite(chunk, 0, chunk.size(), chunk.indexed() ? 0 : first_position);
    throw;
  }
}

/// Equal bit for bit (signed zeros told apart).
bool SameBits(const Vec3& a, const Vec3& b);

}  // namespace internal

struct PartialAccess {
  /// A custom normal set from stored unit normals, without normalising again.
  static NormalSet CustomFromUnit(std::vector<Vec3> unit);
  static NormalSet& Normals(KdopPartial& p) { return p.normals_; }
  /// The raw pass as FinishKdop takes it.
  static internal::KdopRaw Raw(const KdopPartial& p);
  /// A FarPointsPartial from a distance pass over `points`, whose first
  /// point is `first_position` in the whole set.
  static FarPointsPartial FromPass(const PointsView& points, size_t first_position, const Sphere& round_sphere,
                                   size_t keep, const kernels::FarPoints& far);
  /// The core-set search from the extremal points at sequence positions `ids` of `points`.
  static MinimumSphereSearch Search(const PointsView& points, std::vector<size_t> ids);
};

}  // namespace bvkit
