// KdopRaw: what a k-DOP pass computes before scaling and outward rounding.
//
// Every implementation (the scalar reference and each SIMD target) produces
// exactly this, bit for bit; FinishKdop then turns it into a Kdop the same
// way for all of them, which is why every target returns identical volumes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "bvkit/aabb.h"
#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit::internal {

/// Whether direction `n` is an axis (+-1 in one component, 0 elsewhere):
/// such projections are exact and are taken on raw coordinates.
inline bool IsAxis(const Vec3& n) {
  int zeros = (n.x == 0.0) + (n.y == 0.0) + (n.z == 0.0);
  double s = n.x + n.y + n.z;
  return zeros == 2 && (s == 1.0 || s == -1.0);
}

/// The evaluation vector as the kernels use it: rounded to float for float32
/// input (exact for the integer normals of the fixed sets).
inline Vec3 EvalInPrecision(const Vec3& e, ScalarType type) {
  if (type == ScalarType::kFloat64) return e;
  return {static_cast<double>(static_cast<float>(e.x)), static_cast<double>(static_cast<float>(e.y)),
          static_cast<double>(static_cast<float>(e.z))};
}

/// What a pass with extremes on a fixed set records for a growth pass on the
/// same target (SIMD only): per box block (box_vectors consecutive vectors
/// of `lanes` points, as the streaming loops form them), six vectors: the
/// per-lane exact minima of x, y, z, then the maxima. A growth pass then
/// skips every box block whose lane boxes' far corners all pass its vector
/// filter, unread (kernels::GrowthPass): a bound of what the filter would
/// compute for each of the block's points, so the pass is unchanged.
struct LaneBoxes {
  size_t begin = 0;   ///< sequence position of the pass's first point
  size_t points = 0;  ///< points of the pass
  size_t lanes = 0, box_vectors = 0;
  int64_t target = 0;  ///< the Highway target that recorded them
  size_t values = 0;   ///< 6 * lanes per box block
  /// float32 or float64 input (shared: a KdopRaw stays cheap to copy).
  std::shared_ptr<const float[]> f;
  std::shared_ptr<const double[]> d;
};

struct KdopRaw {
  /// Per direction: min and max of Dot(eval, q) computed in the input
  /// precision, where q = p for axis directions and q = p - origin (rounded in
  /// the input precision) otherwise; widened exactly to double.
  std::vector<double> min, max;
  /// Sequence positions (0..size) of the first point attaining min / max.
  /// Empty unless extremes were requested.
  std::vector<size_t> argmin, argmax;
  /// The exact box of the points (needed for the error bound).
  Aabb box;
  /// Passes with extremes on a fixed set, SIMD targets: one LaneBoxes per
  /// chunk, in order (empty when not recorded).
  std::vector<LaneBoxes> lane_boxes;
  /// The local origin: the view's first point.
  Vec3 origin;
  /// Set by the wide fallback (reference::ComputeKdopRawWide) for input
  /// whose projections could overflow the input precision: the values were
  /// computed in double on the points scaled by 2^-scale_exp, and `exact_box`
  /// keeps the unscaled box for the axis slabs.
  bool in_double = false;
  int scale_exp = 0;
  Aabb exact_box;
};

/// Whether projections of the points in `box` could overflow `type` (an
/// integer normal sums up to 5 coordinates of p - o): then the pass is redone
/// wide. Decided on the exact box, so it is the same for every target.
bool NeedsWidePass(const Aabb& box, ScalarType type);

/// Scales raw extents to the unit normals and rounds them outward by the
/// proven error bound, so the Kdop contains every point exactly.
Kdop FinishKdop(const KdopRaw& raw, const NormalSet& normals, ScalarType type);
/// The same into caller arrays of normals.size() entries.
void FinishKdopInto(const KdopRaw& raw, const NormalSet& normals, ScalarType type, double* lo, double* hi);

/// The per-direction constants of the finishing step, which depend only on
/// the normal set and the precision: a batch computes them once instead of
/// once per object, and the finish itself then divides nothing (the three
/// divisions by the normal's length per slab dominated the cost of finishing
/// a small object).
struct FinishPlan {
  struct Direction {
    bool axis = false;
    int axis_component = 0;
    bool axis_negative = false;
    Vec3 unit;
    double inverse_length = 1.0;   // RN(1 / s)
    double slack_per_reach = 0.0;  // >= gamma_4(uT) |e|_1 / s + |u - e/s|_1 + 8u
  };
  ScalarType type = ScalarType::kFloat64;
  std::vector<Direction> directions;
};
FinishPlan MakeFinishPlan(const NormalSet& normals, ScalarType type);
/// FinishKdopInto with a plan for raw's precision (float64 when raw.in_double); no allocation.
void FinishKdopInto(const KdopRaw& raw, const FinishPlan& plan, double* lo, double* hi);

/// Many objects' raw k-DOPs in structure-of-arrays form, for FinishKdopBatch:
/// object j's value of direction d is min[d * stride + j] (likewise max), its
/// box box_lo[c][j] / box_hi[c][j] and its origin origin[c][j]. Each object
/// is a KdopRaw with in_double false and scale_exp 0 (the wide fallback's
/// raws go through FinishKdopInto one by one).
struct KdopRawColumns {
  size_t count = 0;
  const double* min = nullptr;
  const double* max = nullptr;
  size_t stride = 0;
  const double* box_lo[3] = {nullptr, nullptr, nullptr};
  const double* box_hi[3] = {nullptr, nullptr, nullptr};
  const double* origin[3] = {nullptr, nullptr, nullptr};
  /// Optional: objects with skip[j] != 0 are not written.
  const uint8_t* skip = nullptr;
  /// Optional: object j's output row is object[j] (j when null).
  const uint32_t* object = nullptr;
};
/// FinishKdopInto(raw_j, plan, lo + r * row_stride, hi + r * row_stride), r
/// object j's row, for every object j of `raws`, bit for bit, vectorised across objects on SIMD
/// target `hwy_target` (a HWY_* bit; 0 runs FinishKdopInto object by object).
void FinishKdopBatch(const FinishPlan& plan, const KdopRawColumns& raws, double* lo, double* hi, size_t row_stride,
                     int64_t hwy_target);

/// The most directions FinishTreeRows takes (kdop98's 49, and custom sets up to this).
inline constexpr size_t kTreeRowsMaxDirections = 64;

/// A tree's raw k-DOP rows (bvh/bvh_slabs.cc) finished into its stored float
/// slabs, vectorised across directions: node j's raw minima at
/// raw[2 width j], its maxima width later, each row the directions then the
/// box (x, y, z), every node measured from `origin` (plain raws: not the wide
/// fallback's). Bit for bit FinishKdopInto of each node's KdopRaw with `plan`,
/// then rounded to float outward (lo down, hi up), for nodes [begin, end)
/// into rows of plan.directions.size() floats. `scratch` holds at least
/// 2 ((end - begin) directions + 16) doubles. Only for SIMD targets
/// (`hwy_target` != 0) and at most kTreeRowsMaxDirections directions; the
/// caller's rounding mode is restored (the conversion sets its own).
void FinishTreeRows(const FinishPlan& plan, const double origin[3], const float* raw, size_t width, size_t begin,
                    size_t end, float* lo, float* hi, double* scratch, int64_t hwy_target);
void FinishTreeRows(const FinishPlan& plan, const double origin[3], const double* raw, size_t width, size_t begin,
                    size_t end, float* lo, float* hi, double* scratch, int64_t hwy_target);

/// Ritter's initial sphere from the 6-DOP extremes (reference/ritter_reference.cc).
Sphere RitterInitialSphere(const PointsView& points, const KdopRaw& raw);
/// EPOS's initial sphere: the exact sphere of the extremal points.
Sphere EposInitialSphere(const PointsView& points, const KdopRaw& raw);

}  // namespace bvkit::internal
