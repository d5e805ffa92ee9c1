// Per-target batched k-DOP finish (finish_kernels.h), compiled once per target.
//
// Mirrors FinishKdopInto (core/kdop_finish.cc) operation by operation: each
// expression below is the scalar one with the same operands in the same
// order (Mul and Add are commutative bit for bit; association is kept), and
// std::max / std::min are emulated exactly (a < b ? b : a and b < a ? b : a),
// so even signed zeros and NaNs would come out as in the scalar code.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/finish_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <cstring>
#include <limits>

#include "base/kdop_raw.h"
#include "base/rounding.h"
#include "hwy/highway.h"
#include "kernels/finish_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D, class V = hn::Vec<D>>
HWY_INLINE V FinPadUp(D d, V x) {  // PadUp: x + |x| 2^-50 + 4 kTiny
  return hn::Add(hn::Add(x, hn::Mul(hn::Abs(x), hn::Set(d, 0x1p-50))), hn::Set(d, 4 * internal::kTiny));
}
template <class D, class V = hn::Vec<D>>
HWY_INLINE V FinPadDown(D d, V x) {  // PadDown: x - |x| 2^-50 - 4 kTiny
  return hn::Sub(hn::Sub(x, hn::Mul(hn::Abs(x), hn::Set(d, 0x1p-50))), hn::Set(d, 4 * internal::kTiny));
}
template <class V>
HWY_INLINE V StdMax(V a, V b) {  // std::max(a, b): a < b ? b : a
  return hn::IfThenElse(hn::Lt(a, b), b, a);
}
template <class V>
HWY_INLINE V StdMin(V a, V b) {  // std::min(a, b): b < a ? b : a
  return hn::IfThenElse(hn::Lt(b, a), b, a);
}

/// Lanes [j0, j0 + n) of column p; lanes past n repeat lane j0 (n >= 1).
template <class D>
HWY_INLINE hn::Vec<D> LoadColumn(D d, const double* p, size_t n, double* buf) {
  const size_t N = hn::Lanes(d);
  if (n == N) return hn::LoadU(d, p);
  for (size_t j = 0; j < N; ++j) buf[j] = p[j < n ? j : 0];
  return hn::Load(d, buf);
}

/// FinishKdopInto's bounds along one non-axis direction, per lane: the raw
/// extents mn, mx scaled by inv_s = RN(1 / s) and moved by u_dot_o = u . o,
/// each widened by the slack and the sums' own rounding, then clamped to the
/// finite doubles. Both kernels below take this one expression.
template <class D, class V = hn::Vec<D>>
HWY_INLINE void NonAxisBounds(D d, V mn, V mx, V slack, V inv_s, V u_dot_o, V& lo, V& hi) {
  const V zero = hn::Zero(d);
  const V abs_u_dot_o = hn::Abs(u_dot_o);
  const V four_u = hn::Set(d, 4 * internal::kUnitRoundoff);
  const V mn_s = hn::Mul(mn, inv_s), mx_s = hn::Mul(mx, inv_s);
  const V lo_pad = hn::Mul(four_u, hn::Add(abs_u_dot_o, hn::Abs(mn_s)));
  const V hi_pad = hn::Mul(four_u, hn::Add(abs_u_dot_o, hn::Abs(mx_s)));
  lo = hn::Add(FinPadDown(d, hn::Sub(hn::Add(u_dot_o, mn_s), FinPadUp(d, hn::Add(slack, lo_pad)))), zero);
  hi = hn::Add(FinPadUp(d, hn::Add(hn::Add(u_dot_o, mx_s), FinPadUp(d, hn::Add(slack, hi_pad)))), zero);
  lo = StdMin(lo, hn::Set(d, std::numeric_limits<double>::max()));
  hi = StdMax(hi, hn::Set(d, -std::numeric_limits<double>::max()));
}

void FinishColumnsImpl(const internal::FinishPlan& plan, const internal::KdopRawColumns& raws, double* out_lo,
                       double* out_hi, size_t row_stride) {
  const hn::ScalableTag<double> d;
  using V = hn::Vec<decltype(d)>;
  const size_t N = hn::Lanes(d);
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);
  HWY_ALIGN double buf[kMaxLanes];
  HWY_ALIGN double lane_lo[kMaxLanes];
  HWY_ALIGN double lane_hi[kMaxLanes];
  const double tiny =
      plan.type == ScalarType::kFloat32 ? double(std::numeric_limits<float>::denorm_min()) : internal::kTiny;
  const V zero = hn::Zero(d);
  const V four_u = hn::Set(d, 4 * internal::kUnitRoundoff);
  const V eight_tiny = hn::Set(d, 8 * tiny);
  const size_t m = plan.directions.size();
  for (size_t j0 = 0; j0 < raws.count; j0 += N) {
    const size_t n = std::min(N, raws.count - j0);
    // The rows this block writes (as offsets), skipped objects compacted out.
    size_t row[kMaxLanes];
    size_t lane[kMaxLanes];
    size_t n_out = 0;
    for (size_t j = 0; j < n; ++j) {
      if (raws.skip != nullptr && raws.skip[j0 + j] != 0) continue;
      lane[n_out] = j;
      row[n_out++] = (raws.object != nullptr ? raws.object[j0 + j] : j0 + j) * row_stride;
    }
    if (n_out == 0) continue;
    V o[3], blo[3], bhi[3];
    for (int c = 0; c < 3; ++c) {
      o[c] = LoadColumn(d, raws.origin[c] + j0, n, buf);
      blo[c] = LoadColumn(d, raws.box_lo[c] + j0, n, buf);
      bhi[c] = LoadColumn(d, raws.box_hi[c] + j0, n, buf);
    }
    V reach = zero;
    for (int c = 0; c < 3; ++c) {
      reach = StdMax(reach, FinPadUp(d, hn::Abs(hn::Sub(bhi[c], o[c]))));
      reach = StdMax(reach, FinPadUp(d, hn::Abs(hn::Sub(blo[c], o[c]))));
    }
    const auto one_point = hn::And(hn::And(hn::And(hn::Eq(blo[0], o[0]), hn::Eq(blo[1], o[1])),
                                           hn::And(hn::Eq(blo[2], o[2]), hn::Eq(bhi[0], o[0]))),
                                   hn::And(hn::Eq(bhi[1], o[1]), hn::Eq(bhi[2], o[2])));
    const V tiny8 = hn::IfThenZeroElse(one_point, eight_tiny);  // 8 * tiny_t
    for (size_t dir_i = 0; dir_i < m; ++dir_i) {
      const internal::FinishPlan::Direction& dir = plan.directions[dir_i];
      const V mn = LoadColumn(d, raws.min + dir_i * raws.stride + j0, n, buf);
      const V mx = LoadColumn(d, raws.max + dir_i * raws.stride + j0, n, buf);
      V lo, hi;
      if (dir.axis) {
        lo = hn::Add(mn, zero);
        hi = hn::Add(mx, zero);
      } else {
        const V ux = hn::Set(d, dir.unit.x), uy = hn::Set(d, dir.unit.y), uz = hn::Set(d, dir.unit.z);
        const V inv_s = hn::Set(d, dir.inverse_length);
        const V px = hn::Mul(ux, o[0]), py = hn::Mul(uy, o[1]), pz = hn::Mul(uz, o[2]);
        const V u_dot_o = hn::Add(hn::Add(px, py), pz);
        const V u_dot_o_err = hn::Mul(four_u, hn::Add(hn::Add(hn::Abs(px), hn::Abs(py)), hn::Abs(pz)));
        const V slack = hn::Add(
            hn::Add(FinPadUp(d, hn::Mul(hn::Set(d, dir.slack_per_reach), reach)), FinPadUp(d, u_dot_o_err)), tiny8);
        NonAxisBounds(d, mn, mx, slack, inv_s, u_dot_o, lo, hi);
      }
      hn::Store(lo, d, lane_lo);
      hn::Store(hi, d, lane_hi);
      for (size_t j = 0; j < n_out; ++j) {
        out_lo[row[j] + dir_i] = lane_lo[lane[j]];
        out_hi[row[j] + dir_i] = lane_hi[lane[j]];
      }
    }
  }
}

/// dst[i] = float(src[i]) for i < n in the current rounding mode (the
/// caller sets it): a separate function so that no conversion moves across
/// the mode change.
HWY_NOINLINE void DemoteInCurrentMode(const double* src, size_t n, float* dst) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<float, decltype(d)> df;
  const size_t N = hn::Lanes(d);
  size_t i = 0;
  for (; i + N <= n; i += N) hn::StoreU(hn::DemoteTo(df, hn::LoadU(d, src + i)), df, dst + i);
  for (; i < n; ++i) dst[i] = static_cast<float>(src[i]);
}

/// N directions of a raw row, widened to double.
template <class D, typename T>
HWY_INLINE hn::Vec<D> LoadRaw(D d, const T* p) {
  if constexpr (sizeof(T) == 4) {
    return hn::PromoteTo(d, hn::LoadU(hn::Rebind<float, D>(), p));
  } else {
    return hn::LoadU(d, p);
  }
}

/// FinishTreeRows: FinishColumnsImpl's operations with one direction per
/// lane instead of one object, for the nodes of one tree, which share its
/// origin (so the origin's terms are computed once per direction), into
/// `scratch`; then converted to float rounding down (lo) and up (hi), which
/// is RoundDown / RoundUp (bvh_state.h) of each value. Leading axis
/// directions (the fixed sets') are exact and are copied one by one; the
/// vectors start after them.
template <typename T>
void FinishTreeRowsImpl(const internal::FinishPlan& plan, const double* origin, const T* raw, size_t width,
                        size_t begin, size_t end, float* out_lo, float* out_hi, double* scratch) {
  const hn::ScalableTag<double> d;
  using V = hn::Vec<decltype(d)>;
  const size_t N = hn::Lanes(d);
  const size_t m = plan.directions.size();
  size_t first = 0;  // leading axis directions
  while (first < m && plan.directions[first].axis) ++first;
  for (size_t i = first; i < m; ++i) {
    if (plan.directions[i].axis) first = 0;  // axes elsewhere too: every lane handles both kinds
  }
  const size_t vectors = (m - first + N - 1) / N;
  constexpr size_t kMax = internal::kTreeRowsMaxDirections;
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);
  // Per lane, from direction `first` (padding lanes: axis lanes of zeros, computed and not stored).
  HWY_ALIGN double inv_s[kMax + kMaxLanes] = {}, slack_per_reach[kMax + kMaxLanes] = {};
  HWY_ALIGN double u_dot_o[kMax + kMaxLanes] = {};
  HWY_ALIGN double u_dot_o_pad[kMax + kMaxLanes] = {}, axis[kMax + kMaxLanes];
  std::fill(axis, axis + kMax + kMaxLanes, 1.0);
  bool any_axis_lane = false;
  for (size_t i = first; i < m; ++i) {
    const internal::FinishPlan::Direction& dir = plan.directions[i];
    const size_t lane = i - first;
    any_axis_lane |= dir.axis;
    if (dir.axis) continue;
    axis[lane] = 0.0;
    const double px = dir.unit.x * origin[0], py = dir.unit.y * origin[1], pz = dir.unit.z * origin[2];
    u_dot_o[lane] = (px + py) + pz;
    u_dot_o_pad[lane] = internal::PadUp(4 * internal::kUnitRoundoff * ((std::abs(px) + std::abs(py)) + std::abs(pz)));
    inv_s[lane] = dir.inverse_length;
    slack_per_reach[lane] = dir.slack_per_reach;
  }
  const double tiny =
      plan.type == ScalarType::kFloat32 ? double(std::numeric_limits<float>::denorm_min()) : internal::kTiny;
  const V zero = hn::Zero(d);
  // Rows shorter than the vectors read (a wide target, few directions) are copied first.
  const bool direct = first + vectors * N <= width;
  HWY_ALIGN T row_copy[2 * (kMax + kMaxLanes)] = {};
  const size_t count = (end - begin) * m;
  double* scratch_lo = scratch;
  double* scratch_hi = scratch + count + kMaxLanes;
  for (size_t j = begin; j < end; ++j) {
    const T* mn_row = raw + 2 * width * j;
    const T* mx_row = mn_row + width;
    // Node j's values; a vector's lanes past m land in the next node's values, written after it.
    double* lo_row = scratch_lo + (j - begin) * m;
    double* hi_row = scratch_hi + (j - begin) * m;
    double reach = 0.0;  // as FinishKdopInto: std::max in the same order
    bool one_point = true;
    for (int c = 0; c < 3; ++c) {
      const double box_lo = double(mn_row[m + c]), box_hi = double(mx_row[m + c]);
      reach = std::max(reach, internal::PadUp(std::abs(box_hi - origin[c])));
      reach = std::max(reach, internal::PadUp(std::abs(box_lo - origin[c])));
      one_point = one_point && box_lo == origin[c] && box_hi == origin[c];
    }
    for (size_t i = 0; i < first; ++i) lo_row[i] = double(mn_row[i]) + 0.0, hi_row[i] = double(mx_row[i]) + 0.0;
    const T* mn_lanes = mn_row + first;
    const T* mx_lanes = mx_row + first;
    if (!direct) {
      std::copy(mn_lanes, mn_row + m, row_copy);
      std::copy(mx_lanes, mx_row + m, row_copy + kMax + kMaxLanes);
      mn_lanes = row_copy, mx_lanes = row_copy + kMax + kMaxLanes;
    }
    const V reach_v = hn::Set(d, reach);
    const V tiny8 = hn::Set(d, one_point ? 0.0 : 8 * tiny);
    for (size_t k = 0; k < vectors; ++k) {
      const size_t i = k * N;
      const V mn = LoadRaw(d, mn_lanes + i), mx = LoadRaw(d, mx_lanes + i);
      const V slack = hn::Add(
          hn::Add(FinPadUp(d, hn::Mul(hn::Load(d, slack_per_reach + i), reach_v)), hn::Load(d, u_dot_o_pad + i)),
          tiny8);
      V lo, hi;
      NonAxisBounds(d, mn, mx, slack, hn::Load(d, inv_s + i), hn::Load(d, u_dot_o + i), lo, hi);
      if (any_axis_lane) {
        const auto is_axis = hn::Ne(hn::Load(d, axis + i), zero);
        lo = hn::IfThenElse(is_axis, hn::Add(mn, zero), lo);
        hi = hn::IfThenElse(is_axis, hn::Add(mx, zero), hi);
      }
      hn::StoreU(lo, d, lo_row + first + i);
      hn::StoreU(hi, d, hi_row + first + i);
    }
  }
  // The tree's stores, RoundDown(lo + 0.0) and RoundUp(hi + 0.0) (the values already are x + 0.0).
  const int mode = std::fegetround();
  std::fesetround(FE_DOWNWARD);
  DemoteInCurrentMode(scratch_lo, count, out_lo + begin * m);
  std::fesetround(FE_UPWARD);
  DemoteInCurrentMode(scratch_hi, count, out_hi + begin * m);
  std::fesetround(mode);
}

void FinishTreeRowsF32Impl(const internal::FinishPlan& plan, const double* origin, const float* raw, size_t width,
                           size_t begin, size_t end, float* lo, float* hi, double* scratch) {
  FinishTreeRowsImpl(plan, origin, raw, width, begin, end, lo, hi, scratch);
}
void FinishTreeRowsF64Impl(const internal::FinishPlan& plan, const double* origin, const double* raw, size_t width,
                           size_t begin, size_t end, float* lo, float* hi, double* scratch) {
  FinishTreeRowsImpl(plan, origin, raw, width, begin, end, lo, hi, scratch);
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/dispatch.h"

namespace bvkit::kernels {

HWY_EXPORT(FinishColumnsImpl);

void FinishKdopColumns(const internal::FinishPlan& plan, const internal::KdopRawColumns& raws, double* lo, double* hi,
                       size_t row_stride, int64_t target) {
  BVKIT_DISPATCH(FinishColumnsImpl, target)(plan, raws, lo, hi, row_stride);
}

HWY_EXPORT(FinishTreeRowsF32Impl);
HWY_EXPORT(FinishTreeRowsF64Impl);

void FinishTreeRows(const internal::FinishPlan& plan, const double origin[3], const float* raw, size_t width,
                    size_t begin, size_t end, float* lo, float* hi, double* scratch, int64_t target) {
  BVKIT_DISPATCH(FinishTreeRowsF32Impl, target)(plan, origin, raw, width, begin, end, lo, hi, scratch);
}
void FinishTreeRows(const internal::FinishPlan& plan, const double origin[3], const double* raw, size_t width,
                    size_t begin, size_t end, float* lo, float* hi, double* scratch, int64_t target) {
  BVKIT_DISPATCH(FinishTreeRowsF64Impl, target)(plan, origin, raw, width, begin, end, lo, hi, scratch);
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
