// The pieces of ComputeObb (include/bvkit/obb.h), one file each:
//   obb_pass.cc    order-free extremal points and the final pass (kernels/obb_kernels.h)
//   obb_dito.cc    DiTO's candidate frames and their selection
//   obb_pca.cc     the covariance frame
//   obb_minimal.cc the minimal box's frames (on convex_hull.cc's hull)
//   obb_finish.cc  the final pass, the axis rule, slabs -> center/half-extents
//   obb.cc         the public functions and the batch
#pragma once

#include <array>
#include <vector>

#include "base/kdop_raw.h"
#include "bvkit/obb.h"
#include "core/engine.h"
#include "kernels/obb_kernels.h"
#include "parallel/chunks.h"

namespace bvkit::internal {

/// Three directions (rows), unit and orthogonal up to rounding.
using Frame = std::array<Vec3, 3>;

/// An origin for the passes that does not depend on the order of the points:
/// 0, or the centre of `box` rounded to the input precision when the points
/// lie far from 0 compared with their extent (where float projections from 0
/// would lose the digits that tell extremal points apart).
Vec3 CanonicalOrigin(const Aabb& box, ScalarType type);

/// The extremal points of the fixed k-DOP (k = 14 or 26), one per bound
/// (2 d: the minimum along direction d, 2 d + 1: the maximum), chosen
/// independently of the order of the points: the unique row attaining a
/// bound, or, when several rows attain it, the lexicographically smallest
/// (x, y, z) among them, -0 before +0 (obb_pass.cc). Also returns the exact
/// box, the origin used, and the block boxes for the final pass. One k-DOP
/// pass that also records the blocks' boxes (again from a shifted origin for
/// points far from 0), then a scan of the blocks that can reach a bound.
struct ExtremalPoints {
  std::vector<Vec3> points;  ///< 2 * (k / 2) entries, possibly repeated
  Aabb box;
  Vec3 origin;
  ChunkPlan plan;                          ///< the chunks of the passes
  std::vector<kernels::ObbBlocks> blocks;  ///< per chunk; empty in the wide case
};
ExtremalPoints FindExtremalPoints(const PointsView& points, int k, const Exec& exec);

/// DiTO's frames for a small set of points (at most 32: the extremal
/// points): the candidates scored by surface area over `pts` (ties kept by
/// the first in a fixed order, so equal inputs give equal frames), the
/// calipers refinement about the axes of the 8 best, a short descent from
/// the two best, and three distinct frames by area (the best descended one,
/// then the best refined ones; DiTO's best frame when fewer exist;
/// obb_dito.cc), then the axis-aligned frame. One to four frames, for
/// FinishObb to choose from.
std::vector<Frame> DitoFrames(const std::vector<Vec3>& pts);

/// The minimal box's frames (obb_minimal.cc) for the points (any order:
/// they are sorted first): one to three, the best by volume on the hull.
std::vector<Frame> MinimalFrames(std::vector<Vec3> points);

/// The eigenvectors of a symmetric 3 x 3 matrix (cyclic Jacobi), largest
/// eigenvalue first, as a right-handed frame; the identity when it is zero.
Frame EigenFrame(const double matrix[3][3]);

/// The eigenvectors of the covariance of all points (largest eigenvalue
/// first), relative to `origin`; the identity for points without spread.
/// `box` is the points' exact box (for the scaling).
Frame PcaFrame(const PointsView& points, const Vec3& origin, const Aabb& box);

/// The outward-rounded slabs (kdop_finish.cc) of all points along the
/// directions of `set` (at most 9), from `origin`: with `ext` (DiTO), the
/// block pass seeded by the extremal points (axis directions come from the
/// exact box); without (PCA, or the wide case), the engine's custom-normal
/// k-DOP pass. Both give the same bits. lo and hi have set.size() entries.
void FinalSlabs(const PointsView& points, const NormalSet& set, const Vec3& origin, const ExtremalPoints* ext,
                const Exec& exec, double* lo, double* hi);

/// The box of all points along one of `frames` (1 to 4, at most 9 axes that
/// are not coordinate axes): FinalSlabs over all
/// their axes, the frame whose slabs have the smaller volume (the first on a
/// tie), then the axis rule and the frame form (obb.h).
Obb FinishObb(const PointsView& points, const std::vector<Frame>& frames, const Vec3& origin, const Exec& exec,
              const ExtremalPoints* ext = nullptr);
/// The axis-aligned box as an Obb (exact slabs, identity axes).
Obb ObbFromAabb(const Aabb& box);
/// Fills center and half_extents from axes, lo and hi (the proven padding).
void FrameFormFromSlabs(Obb& obb);

/// ComputeObb without validation (shared with the batch).
Obb BuildObb(const PointsView& points, ObbMethod method, const Exec& exec);

}  // namespace bvkit::internal
