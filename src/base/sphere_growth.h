// Growing a sphere to contain a point, rigorously: the invariant "the sphere
// contains every point seen so far, exactly" survives each rounded update.
// Shared by Ritter's and EPOS's growth passes, in every implementation.
#pragma once

#include <algorithm>
#include <limits>
#include <vector>

#include "base/rounding.h"
#include "base/visit.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit::internal {

/// If p is not certainly inside (c, r), moves the center toward p and grows r
/// as Ritter's update does ((r + d) / 2), then sets the radius to a proven
/// upper bound of what the new ball needs to contain both the old ball and p.
/// Returns whether the sphere changed.
inline bool GrowToContain(Vec3& c, double& r, const Vec3& p) {
  double d = UpperDistance(p, c);
  if (d <= r) return false;
  if (r < 0.0) {  // empty sphere: becomes the point
    c = p, r = 0.0;
    return true;
  }
  if (d == std::numeric_limits<double>::infinity()) {
    // |p - c| exceeds the double range (points near +-max): only an infinite
    // ball contains both; moving the center would compute inf / inf = NaN.
    r = d;
    return true;
  }
  double t = 0.5 * ((d - r) / d);  // = (d - r) / (2d) exactly, without 2d overflowing
  // (p/2 - c/2) * 2t is (p - c) * t bit for bit, without overflowing near the
  // double maximum (halving and doubling are exact).
  // Between c and p up to rounding, which near +-max can step past the range.
  Vec3 moved = ClampFinite(c + (p * 0.5 - c * 0.5) * (2.0 * t));
  double new_r = std::max(PadUp(UpperDistance(moved, c) + r), UpperDistance(p, moved));
  c = moved, r = new_r;
  return true;
}

/// The smallest radius about `c` that certainly contains the given points.
inline double EnclosingRadius(const Vec3& c, const Vec3* pts, size_t n, double r) {
  for (size_t i = 0; i < n; ++i) r = std::max(r, UpperDistance(pts[i], c));
  return r;
}

/// Point k of a view as a double Vec3.
inline Vec3 PointAt(const PointsView& v, size_t k) {
  size_t i = v.BufferIndex(k);
  return {v.Coord(i, 0), v.Coord(i, 1), v.Coord(i, 2)};
}

/// A squared-distance threshold below which a point is certainly inside a
/// ball of radius r: r^2 shrunk by 2^-48, far more than the < 8u error of a
/// squared distance. Outside the normal range of squares it returns -1, so
/// every point takes the rigorous UpperDistance path.
inline double CertainlyInsideSquared(double r) {
  double r2 = r * r;
  return (r2 >= 0x1p-900 && r2 <= 0x1p900) ? r2 * (1.0 - 0x1p-48) : -1.0;
}

/// The squared distance beyond which a parallel growth pass collects a point
/// for the sequential growth over the collected points (-1: collect all).
/// Margin 2^-40: a point left out lies inside the initial sphere by more than
/// the test margin above (2^-48) for any later radius up to 128 times the
/// initial one (growth passes stay under 5 times), so the sequential pass
/// would not have moved the sphere for it.
inline double GrowthCollectSquared(double r) {
  const double inside2 = CertainlyInsideSquared(r);
  return inside2 < 0.0 ? -1.0 : inside2 * (1.0 - 0x1p-40);
}

/// The growth pass over every point of the view, in order (paper Figure 3):
/// a cheap squared-distance test per point, the rigorous update on violators.
inline void GrowthPass(const PointsView& v, Vec3& c, double& r) {
  reference::Visit(v, [&](const auto& pts) {
    double inside2 = CertainlyInsideSquared(r);
    for (size_t k = 0; k < pts.size; ++k) {
      const Vec3 p(pts.Get(k, 0), pts.Get(k, 1), pts.Get(k, 2));
      const Vec3 d = p - c;
      if (d.x * d.x + d.y * d.y + d.z * d.z <= inside2) continue;
      if (GrowToContain(c, r, p)) inside2 = CertainlyInsideSquared(r);
    }
    return 0;
  });
}

}  // namespace bvkit::internal
