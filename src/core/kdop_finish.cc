// From raw projections to a Kdop that contains every point exactly.
//
// For a non-axis direction with stored unit normal u, evaluation vector e
// (as used in the input precision T, unit roundoff uT) and length s:
//   Dot(u, p) = Dot(u, o) + Dot(e, p - o) / s + Dot(u - e / s, p - o).
// The kernel's value f of Dot(e, p - o) errs by at most gamma_4(uT) |e|_1 A,
// with A = max |p_c - o_c| (the subtraction p - o and two additions round),
// and |Dot(u - e/s, p - o)| <= |u - e/s|_1 A. Each bound below is padded once
// more for the double arithmetic that evaluates it.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/kdop_raw.h"
#include "core/rounding.h"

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
  const double limit = (type == ScalarType::kFloat32 ? double(std::numeric_limits<float>::max())
                                                     : std::numeric_limits<double>::max()) / 16;
  for (int c = 0; c < 3; ++c) {
    if (std::fabs(box.lo[c]) > limit || std::fabs(box.hi[c]) > limit) return true;
  }
  return false;
}

void FinishKdopInto(const KdopRaw& raw, const NormalSet& normals, ScalarType type, double* out_lo, double* out_hi) {
  if (raw.in_double) type = ScalarType::kFloat64;
  const double u_t = type == ScalarType::kFloat32 ? kFloatUnitRoundoff : kUnitRoundoff;
  const double gamma4 = 4.5 * u_t;  // > 4u / (1 - 4u)
  double reach = 0.0;               // A, rounded up
  for (int c = 0; c < 3; ++c) {
    reach = std::max(reach, PadUp(std::fabs(raw.box.hi[c] - raw.origin[c])));
    reach = std::max(reach, PadUp(std::fabs(raw.box.lo[c] - raw.origin[c])));
  }
  const size_t m = normals.size();
  for (size_t d = 0; d < m; ++d) {
    const Vec3& u = normals.unit()[d];
    const Vec3 e = EvalInPrecision(normals.eval()[d], type);
    // The kernels decide "axis" on the double vector: (1, 0, 1e-50) is no axis
    // even though it rounds to one in float.
    if (IsAxis(normals.eval()[d])) {  // exact: the projection is a coordinate or its negation
      double lo = raw.min[d], hi = raw.max[d];
      if (raw.scale_exp != 0) {  // from the unscaled box: scaling may have rounded subnormals
        const Vec3& e_axis = normals.eval()[d];
        const int c = e_axis.x != 0 ? 0 : (e_axis.y != 0 ? 1 : 2);
        const bool negative = e_axis[c] < 0;
        lo = negative ? -raw.exact_box.hi[c] : raw.exact_box.lo[c];
        hi = negative ? -raw.exact_box.lo[c] : raw.exact_box.hi[c];
      }
      out_lo[d] = lo + 0.0;  // + 0.0 turns -0 into +0: one canonical result
      out_hi[d] = hi + 0.0;
      continue;
    }
    const double s = normals.eval_length()[d];
    const double e_l1 = std::fabs(e.x) + std::fabs(e.y) + std::fabs(e.z);
    const double drift = std::fabs(u.x - e.x / s) + std::fabs(u.y - e.y / s) + std::fabs(u.z - e.z / s);
    const double u_dot_o = Dot(u, raw.origin);
    const double u_dot_o_err = 4 * kUnitRoundoff *
        (std::fabs(u.x * raw.origin.x) + std::fabs(u.y * raw.origin.y) + std::fabs(u.z * raw.origin.z));
    const double slack = PadUp(PadUp(gamma4 * e_l1 * reach) / s) + PadUp((drift + 8 * kUnitRoundoff) * reach) +
                         PadUp(u_dot_o_err);
    const double lo = u_dot_o + raw.min[d] / s;
    const double hi = u_dot_o + raw.max[d] / s;
    // The two sums above round once each, relative to their terms' size.
    const double lo_pad = 2 * kUnitRoundoff * (std::fabs(u_dot_o) + std::fabs(raw.min[d] / s));
    const double hi_pad = 2 * kUnitRoundoff * (std::fabs(u_dot_o) + std::fabs(raw.max[d] / s));
    out_lo[d] = PadDown(lo - PadUp(slack + lo_pad)) + 0.0;
    out_hi[d] = PadUp(hi + PadUp(slack + hi_pad)) + 0.0;
    if (raw.scale_exp != 0) {  // exact, or +-inf (still containing) on overflow
      out_lo[d] = std::ldexp(out_lo[d], raw.scale_exp);
      out_hi[d] = std::ldexp(out_hi[d], raw.scale_exp);
    }
  }
}

}  // namespace bvkit::internal
