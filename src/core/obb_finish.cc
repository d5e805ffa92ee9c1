// From a frame to an Obb that contains every point exactly.
//
// The final pass measures the frames' axes (3 per frame, up to 3 frames
// competing) on all points, exactly as the engine's custom-normal k-DOP pass
// would (FinalSlabs, obb_pass.cc: for DiTO the block kernel of
// kernels/obb_kernels.h, for PCA the engine's pass), and its bounds are
// rounded outward by kdop_finish.cc's proven bound. So the slab form
// lo_i <= Dot(a_i, p) <= hi_i holds exactly for the stored axes a_i.
//
// The frame form. With A the matrix of the stored rows a_i, G = A A^T is
// I + E, |E_ij| <= eps (the axes are unit and orthogonal only to rounding).
// A point p = c + A^T t has s = A (p - c) = G t, so t = s - E t and
// |t|_inf <= |s|_inf / (1 - 3 eps). With |s_i| <= r_i (the slab bounds
// measured from Dot(a_i, c), error-bounded) and R = max r_i:
//   |t_i| <= r_i + 3 eps R / (1 - 3 eps) =: h_i.
// So the parallelepiped c + sum t_i a_i, |t_i| <= h_i, holds every point
// exactly. For float64 axes eps ~ 1e-16, so the padding is ~1e-16 R. Each
// of these bounds is rounded outward by its own error only (obb_rounding.h),
// so a frame of exact coordinate axes (eps = 0, exact dot products) keeps the
// slabs' half-widths unpadded.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/obb_internal.h"
#include "core/obb_rounding.h"

namespace bvkit::internal {
namespace {

void Negate(Obb& obb, int i) {
  obb.axes[i] = obb.axes[i] * -1.0;  // exact, and Dot(-a, p) = -Dot(a, p) exactly
  const double lo = obb.lo[i];
  obb.lo[i] = -obb.hi[i] + 0.0, obb.hi[i] = -lo + 0.0;
}

/// The documented axis rule (bvkit/obb.h): decreasing extent (stable, so the
/// frame's order settles ties), the first two with their largest-magnitude
/// component positive, the third signed for a right-handed frame.
void ApplyAxisRule(Obb& obb) {
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int a, int b) { return obb.hi[a] - obb.lo[a] > obb.hi[b] - obb.lo[b]; });
  const Obb in = obb;
  for (int i = 0; i < 3; ++i) {
    obb.axes[i] = in.axes[order[i]], obb.lo[i] = in.lo[order[i]], obb.hi[i] = in.hi[order[i]];
  }
  for (int i = 0; i < 2; ++i) {
    const Vec3& a = obb.axes[i];
    int c = 0;
    for (int j = 1; j < 3; ++j) {
      if (std::fabs(a[j]) > std::fabs(a[c])) c = j;
    }
    if (a[c] < 0) Negate(obb, i);
  }
  if (Dot(Cross(obb.axes[0], obb.axes[1]), obb.axes[2]) < 0) Negate(obb, 2);
}

}  // namespace

void FrameFormFromSlabs(Obb& obb) {
  const auto& a = obb.axes;
  double mid[3];
  for (int i = 0; i < 3; ++i) mid[i] = 0.5 * obb.lo[i] + 0.5 * obb.hi[i];
  obb.center = a[0] * mid[0] + a[1] * mid[1] + a[2] * mid[2];  // any point will do
  // Every bound below is rounded outward by the operation's own error
  // (obb_rounding.h): an exact step adds nothing, an inexact one an ulp.
  double r[3], big = 0.0;
  for (int i = 0; i < 3; ++i) {
    double ac_lo, ac_hi;
    DotBounds(a[i], obb.center, ac_lo, ac_hi);
    r[i] = std::fmax(SubUp(obb.hi[i], ac_lo), SubUp(ac_hi, obb.lo[i]));
    big = std::fmax(big, r[i]);
  }
  double eps = 0.0;  // bounds |Dot(a_i, a_j) - delta_ij|
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double g_lo, g_hi;
      DotBounds(a[i], a[j], g_lo, g_hi);
      const double dev = i == j ? std::fmax(SubUp(g_hi, 1.0), SubUp(1.0, g_lo)) : std::fmax(g_hi, -g_lo);
      eps = std::fmax(eps, dev);
    }
  }
  // 1 / (1 - 3 eps) <= 1 + 4 eps for eps <= 1/12; beyond that the axes are no frame.
  double pad = 0.0;
  if (eps > 1.0 / 12 || !(eps == eps)) {
    pad = std::numeric_limits<double>::infinity();
  } else if (eps > 0.0) {
    pad = MulUp(MulUp(MulUp(3.0, eps), big), AddUp(1.0, MulUp(4.0, eps)));
  }
  for (int i = 0; i < 3; ++i) obb.half_extents[i] = pad > 0.0 ? AddUp(r[i], pad) : r[i];
}

Obb FinishObb(const PointsView& points, const std::vector<Frame>& frames, const Vec3& origin, const Exec& exec,
              const ExtremalPoints* ext) {
  std::vector<Vec3> directions;
  for (const Frame& f : frames) directions.insert(directions.end(), f.begin(), f.end());
  const NormalSet set = NormalSet::Custom(directions.data(), directions.size());
  std::vector<double> lo(set.size()), hi(set.size());
  FinalSlabs(points, set, origin, ext, exec, lo.data(), hi.data());
  size_t best = 0;
  double best_volume = 0.0;
  for (size_t f = 0; f < frames.size(); ++f) {
    double volume = 1.0;
    for (size_t i = 3 * f; i < 3 * f + 3; ++i) volume *= hi[i] - lo[i];
    if (f == 0 || volume < best_volume) best = f, best_volume = volume;
  }
  Obb obb;
  for (int i = 0; i < 3; ++i) {
    obb.axes[i] = set.unit()[3 * best + i], obb.lo[i] = lo[3 * best + i], obb.hi[i] = hi[3 * best + i];
  }
  ApplyAxisRule(obb);
  FrameFormFromSlabs(obb);
  return obb;
}

Obb ObbFromAabb(const Aabb& box) {
  Obb obb;
  for (int i = 0; i < 3; ++i) obb.lo[i] = box.lo[i], obb.hi[i] = box.hi[i];
  ApplyAxisRule(obb);
  FrameFormFromSlabs(obb);
  return obb;
}

}  // namespace bvkit::internal

namespace bvkit {

bool Obb::Contains(const Vec3& p) const {
  for (int i = 0; i < 3; ++i) {
    const double t = Dot(axes[i], p);
    if (t < lo[i] || t > hi[i]) return false;
  }
  return true;
}

std::array<Vec3, 8> Obb::Corners() const {
  std::array<Vec3, 8> out;
  for (int j = 0; j < 8; ++j) {
    Vec3 c = center;
    for (int i = 0; i < 3; ++i) c = c + axes[i] * ((j >> i & 1) ? half_extents[i] : -half_extents[i]);
    out[j] = c;
  }
  return out;
}

}  // namespace bvkit
