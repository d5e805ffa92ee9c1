// SIMD passes of the oriented boxes (DiTO, src/core/obb_pass.cc and
// obb_finish.cc), Google Highway, one source for every target
// (obb_kernels-inl.h, compiled per target by obb_kernels.cc).
//
// The three passes share one idea: the first pass also records the exact box
// of every block of consecutive points, and the later two skip every block
// that provably cannot change their answer. Rounding is monotone, so a
// projection evaluated in floating point (the kernels' exact expression) is
// a monotone function of each coordinate: evaluated at the block box's
// corner, it bounds the projection of every point of the block (exactly, not
// up to rounding). All three return exactly what a full pass would, for
// every target, so they are bit-identical to each other and to the scalar
// target (which runs Highway's scalar fallback, HWY_EMU128).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "base/kdop_raw.h"
#include "bvkit/points.h"
#include "bvkit/vec3.h"

namespace bvkit::kernels {

/// What pass 1 records about consecutive blocks of a view's points: block b
/// holds sequence positions [b * block_points, min(n, (b + 1) * block_points)),
/// super-block s the blocks [s * super_blocks, (s + 1) * super_blocks). In
/// the input precision: the blocks' exact boxes, six arrays (lo x, y, z, hi
/// x, y, z) of `stride` entries, then the super-blocks' k-DOP extremes
/// (2 * directions arrays of `super_stride`: the minima along each direction,
/// then the maxima). Counts are rounded up to the strides; the extra entries
/// repeat entry 0.
struct ObbBlocks {
  size_t block_points = 0, count = 0, stride = 0;
  size_t super_blocks = 0, super_count = 0, super_stride = 0, directions = 0;
  std::vector<float> f;   ///< float32 input
  std::vector<double> d;  ///< float64 input
};

/// Pass 1: the fixed k-DOP (k = 14 or 26) of `v`, values only, as
/// ComputeKdopRaw computes them from `origin` (min, max, box; no argmin), and
/// the block boxes. Sets *maybe_nonfinite when a coordinate may be NaN or
/// infinite. An empty view gives no blocks.
void ObbKdopBlocks(const PointsView& v, int k, const Vec3& origin, int64_t target, internal::KdopRaw* raw,
                   ObbBlocks* blocks, bool* maybe_nonfinite);

/// The points attaining the bounds of `raw` (pass 1's values from its origin,
/// possibly over more points than `v`): for bound j (2 d: minimum along
/// direction d, 2 d + 1: maximum), found[j] says whether some point of `v`
/// attains it, and best[j] is the lexicographically smallest (x, y, z) of
/// those (-0 before +0): a function of the point set. Visits only the blocks
/// of the super-blocks attaining a bound whose box can reach it, along that
/// one direction.
void ObbAttainers(const PointsView& v, int k, const internal::KdopRaw& raw, const ObbBlocks& blocks, int64_t target,
                  Vec3* best, char* found);

/// The final pass: for `count` (at most 9) directions `eval`, none an axis,
/// min and max of ((e.x qx + e.y qy) + e.z qz) in the input precision with
/// q = p - origin (CustomKdop's expression), over the points of `v` and the
/// values lo[i], hi[i] come in with (+-inf, or values some point attains:
/// then a chunk's answer merges exactly with the others'). Blocks whose
/// projected box lies within [lo, hi] on every direction are skipped.
/// `target` 0: Highway's scalar fallback (also for the other two passes).
void ObbAxesPass(const PointsView& v, const Vec3* eval, size_t count, const Vec3& origin, const ObbBlocks& blocks,
                 int64_t target, double* lo, double* hi);

/// The tie rule's total order: lexicographic (x, y, z), -0 before +0.
inline bool ObbLexLess(const Vec3& a, const Vec3& b) {
  for (int c = 0; c < 3; ++c) {
    if (a[c] != b[c]) return a[c] < b[c];
    if (std::signbit(a[c]) != std::signbit(b[c])) return std::signbit(a[c]);
  }
  return false;
}

/// The projection the final pass evaluates, for one point (seeds).
double ObbProject(ScalarType type, const Vec3& eval, const Vec3& origin, const Vec3& p);

}  // namespace bvkit::kernels
