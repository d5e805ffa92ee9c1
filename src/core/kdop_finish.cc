// From raw projections to a Kdop that contains every point exactly.
//
// For a non-axis direction with stored unit normal u, evaluation vector e
// (as used in the input precision T, unit roundoff uT) and length s:
//   Dot(u, p) = Dot(u, o) + Dot(e, p - o) / s + Dot(u - e / s, p - o).
// The kernel's value f of Dot(e, p - o) errs by at most gamma_4(uT) |e|_1 A,
// with A = max |p_c - o_c| (the subtraction p - o and two additions round),
// and |Dot(u - e/s, p - o)| <= |u - e/s|_1 A. Both are per-direction
// constants times A (FinishPlan::slack_per_reach, rounded up). f / s is
// computed as f * RN(1/s): two roundings, |error| <= (2u + u^2) |f / s|, which
// the final pad covers with the sum's own rounding (4u of the terms' sizes,
// where 2u + u^2 + u would do). Each bound is padded once more for the double
// arithmetic that evaluates it.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <vector>

#include "base/kdop_raw.h"
#include "base/rounding.h"
#include "kernels/finish_kernels.h"

namespace bvkit::internal {

Kdop FinishKdop(const KdopRaw& raw, const NormalSet& normals, ScalarType type) {
  Kdop kdop;
  kdop.normals = normals.unit();
  kdop.lo.resize(normals.size());
  kdop.hi.resize(normals.size());
  FinishKdopInto(raw, normals, type, kdop.lo.data(), kdop.hi.data());
  return kdop;
}

bool NeedsWidePass(const Aabb& box, ScalarType type) {
  const double limit =
      (type == ScalarType::kFloat32 ? double(std::numeric_limits<float>::max()) : std::numeric_limits<double>::max()) /
      16;
  for (int c = 0; c < 3; ++c) {
    if (std::fabs(box.lo[c]) > limit || std::fabs(box.hi[c]) > limit) return true;
  }
  return false;
}

FinishPlan MakeFinishPlan(const NormalSet& normals, ScalarType type) {
  FinishPlan plan;
  plan.type = type;
  const double u_t = type == ScalarType::kFloat32 ? kFloatUnitRoundoff : kUnitRoundoff;
  const double gamma4 = 4.5 * u_t;  // > 4u / (1 - 4u)
  plan.directions.resize(normals.size());
  for (size_t d = 0; d < normals.size(); ++d) {
    FinishPlan::Direction& out = plan.directions[d];
    const Vec3& u = normals.unit()[d];
    const Vec3 e = EvalInPrecision(normals.eval()[d], type);
    out.unit = u;
    // The kernels decide "axis" on the double vector: (1, 0, 1e-50) is no axis
    // even though it rounds to one in float.
    out.axis = IsAxis(normals.eval()[d]);
    if (out.axis) {
      const Vec3& e_axis = normals.eval()[d];
      out.axis_component = e_axis.x != 0 ? 0 : (e_axis.y != 0 ? 1 : 2);
      out.axis_negative = e_axis[out.axis_component] < 0;
      continue;
    }
    const double s = normals.eval_length()[d];
    out.inverse_length = 1.0 / s;
    const double e_l1 = std::fabs(e.x) + std::fabs(e.y) + std::fabs(e.z);
    const double drift = std::fabs(u.x - e.x / s) + std::fabs(u.y - e.y / s) + std::fabs(u.z - e.z / s);
    // Each PadUp turns a rounded non-negative sum, product or quotient into
    // an upper bound of the exact one.
    out.slack_per_reach = PadUp(PadUp(gamma4 * e_l1 / s) + PadUp(drift + 8 * kUnitRoundoff));
  }
  return plan;
}

namespace {

/// A fixed set's plan for each input precision, built once (thread-safe
/// static initialisation): a fixed set has the same directions however the
/// caller obtained it, and building the plan per call (an allocation and a
/// division per direction) was a visible part of a small call
/// (docs/tuning.md).
const FinishPlan& FixedFinishPlan(int k, ScalarType type) {
  static const std::vector<FinishPlan> plans = [] {
    std::vector<FinishPlan> all;
    for (int fixed : kFixedSetKs) {
      for (ScalarType t : {ScalarType::kFloat32, ScalarType::kFloat64}) {
        all.push_back(MakeFinishPlan(NormalSet::FixedRef(fixed), t));
      }
    }
    return all;
  }();
  const size_t i =
      static_cast<size_t>(std::find(std::begin(kFixedSetKs), std::end(kFixedSetKs), k) - std::begin(kFixedSetKs));
  if (i == std::size(kFixedSetKs)) throw std::logic_error("bvkit: no fixed normal set with this k");  // cannot happen
  return plans[2 * i + (type == ScalarType::kFloat64 ? 1 : 0)];
}

}  // namespace

void FinishKdopInto(const KdopRaw& raw, const NormalSet& normals, ScalarType type, double* out_lo, double* out_hi) {
  const ScalarType precision = raw.in_double ? ScalarType::kFloat64 : type;
  if (normals.is_fixed()) {
    FinishKdopInto(raw, FixedFinishPlan(normals.fixed_k(), precision), out_lo, out_hi);
  } else {
    FinishKdopInto(raw, MakeFinishPlan(normals, precision), out_lo, out_hi);
  }
}

void FinishKdopInto(const KdopRaw& raw, const FinishPlan& plan, double* out_lo, double* out_hi) {
  if (raw.in_double && plan.type != ScalarType::kFloat64) {
    // The wide fallback computed in double: its bound is the double one.
    throw std::logic_error("FinishKdopInto: a wide raw needs a float64 plan");
  }
  double reach = 0.0;  // A, rounded up
  for (int c = 0; c < 3; ++c) {
    reach = std::max(reach, PadUp(std::fabs(raw.box.hi[c] - raw.origin[c])));
    reach = std::max(reach, PadUp(std::fabs(raw.box.lo[c] - raw.origin[c])));
  }
  const size_t m = plan.directions.size();
  for (size_t d = 0; d < m; ++d) {
    const FinishPlan::Direction& dir = plan.directions[d];
    if (dir.axis) {  // exact: the projection is a coordinate or its negation
      double lo = raw.min[d], hi = raw.max[d];
      if (raw.scale_exp != 0) {  // from the unscaled box: scaling may have rounded subnormals
        const int c = dir.axis_component;
        lo = dir.axis_negative ? -raw.exact_box.hi[c] : raw.exact_box.lo[c];
        hi = dir.axis_negative ? -raw.exact_box.lo[c] : raw.exact_box.hi[c];
      }
      out_lo[d] = lo + 0.0;  // + 0.0 turns -0 into +0: one canonical result
      out_hi[d] = hi + 0.0;
      continue;
    }
    const Vec3& u = dir.unit;
    const double inv_s = dir.inverse_length;
    const double u_dot_o = Dot(u, raw.origin);
    const double u_dot_o_err =
        4 * kUnitRoundoff *
        (std::fabs(u.x * raw.origin.x) + std::fabs(u.y * raw.origin.y) + std::fabs(u.z * raw.origin.z));
    // Gradual underflow: each of the projection's 8 rounded operations (3
    // subtractions, 3 products, 2 sums) may also err by half the input
    // precision's smallest subnormal, which no relative bound covers (float
    // subnormals, e.g. (0, 9.2e-41, 0) along (1, 2, 3), fell outside). With
    // |e|_1 / s <= sqrt(3) (1 + u) and s >= 1 that is below 8 subnormals.
    // When every point is the origin, all projections are exactly 0.
    const bool one_point = raw.box.lo == raw.origin && raw.box.hi == raw.origin;
    const double tiny_t = one_point                           ? 0.0
                          : plan.type == ScalarType::kFloat32 ? double(std::numeric_limits<float>::denorm_min())
                                                              : kTiny;
    const double slack = PadUp(dir.slack_per_reach * reach) + PadUp(u_dot_o_err) + 8 * tiny_t;
    const double min_s = raw.min[d] * inv_s, max_s = raw.max[d] * inv_s;
    const double lo = u_dot_o + min_s;
    const double hi = u_dot_o + max_s;
    // The quotients' two roundings and the sums' one, relative to the terms' size.
    const double lo_pad = 4 * kUnitRoundoff * (std::fabs(u_dot_o) + std::fabs(min_s));
    const double hi_pad = 4 * kUnitRoundoff * (std::fabs(u_dot_o) + std::fabs(max_s));
    out_lo[d] = PadDown(lo - PadUp(slack + lo_pad)) + 0.0;
    out_hi[d] = PadUp(hi + PadUp(slack + hi_pad)) + 0.0;
    if (raw.scale_exp != 0) {  // exact, or +-inf on overflow
      out_lo[d] = std::ldexp(out_lo[d], raw.scale_exp);
      out_hi[d] = std::ldexp(out_hi[d], raw.scale_exp);
    }
    // A lower bound that overflowed to +inf (every projection exceeds the
    // double maximum, e.g. (1,1,1)/sqrt(3) . (max, max, max)) would contain
    // nothing: the largest double is still a lower bound. Likewise for hi.
    out_lo[d] = std::min(out_lo[d], std::numeric_limits<double>::max());
    out_hi[d] = std::max(out_hi[d], -std::numeric_limits<double>::max());
  }
}

// The batched finish: the same arithmetic on one object per lane
// (kernels/finish_kernels.cc), or, for target 0, the definition itself object
// by object. Batches finish many small objects, for which the per-object
// cost above (about 30 latency-bound operations per non-axis direction) is
// as large as the pass over their points.
void FinishKdopBatch(const FinishPlan& plan, const KdopRawColumns& raws, double* lo, double* hi, size_t row_stride,
                     int64_t hwy_target) {
  if (raws.count == 0) return;
  if (hwy_target != 0) return kernels::FinishKdopColumns(plan, raws, lo, hi, row_stride, hwy_target);
  const size_t m = plan.directions.size();
  KdopRaw raw;
  raw.min.resize(m);
  raw.max.resize(m);
  for (size_t j = 0; j < raws.count; ++j) {
    if (raws.skip != nullptr && raws.skip[j] != 0) continue;
    for (size_t d = 0; d < m; ++d) {
      raw.min[d] = raws.min[d * raws.stride + j];
      raw.max[d] = raws.max[d * raws.stride + j];
    }
    for (int c = 0; c < 3; ++c) {
      raw.box.lo[c] = raws.box_lo[c][j];
      raw.box.hi[c] = raws.box_hi[c][j];
      raw.origin[c] = raws.origin[c][j];
    }
    const size_t row = raws.object != nullptr ? raws.object[j] : j;
    FinishKdopInto(raw, plan, lo + row * row_stride, hi + row * row_stride);
  }
}

void FinishTreeRows(const FinishPlan& plan, const double origin[3], const float* raw, size_t width, size_t begin,
                    size_t end, float* lo, float* hi, double* scratch, int64_t hwy_target) {
  kernels::FinishTreeRows(plan, origin, raw, width, begin, end, lo, hi, scratch, hwy_target);
}
void FinishTreeRows(const FinishPlan& plan, const double origin[3], const double* raw, size_t width, size_t begin,
                    size_t end, float* lo, float* hi, double* scratch, int64_t hwy_target) {
  kernels::FinishTreeRows(plan, origin, raw, width, begin, end, lo, hi, scratch, hwy_target);
}

}  // namespace bvkit::internal
