// The PCA frame: eigenvectors of the points' covariance, as DirectXMath's
// BoundingOrientedBox::CreateFromPoints and Open3D's OrientedBoundingBox do.
//
// One serial pass in double (the same for every target and thread count)
// sums p - o and its outer products, on points scaled by a power of two so
// that squares cannot overflow; then cyclic Jacobi rotations diagonalise the
// 3 x 3 matrix. Cost O(n) plus O(1).
#include <algorithm>
#include <cmath>

#include "base/visit.h"
#include "core/obb_internal.h"

namespace bvkit::internal {
namespace {

/// Eigen-decomposition of the symmetric `a` (destroyed): eigenvalues in w,
/// eigenvectors in the columns of v.
void Jacobi(double a[3][3], double w[3], double v[3][3]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) v[i][j] = i == j ? 1.0 : 0.0;
  }
  for (int sweep = 0; sweep < 64; ++sweep) {
    const double off = std::fabs(a[0][1]) + std::fabs(a[0][2]) + std::fabs(a[1][2]);
    const double diag = std::fabs(a[0][0]) + std::fabs(a[1][1]) + std::fabs(a[2][2]);
    if (!(off > 1e-300) || off <= 1e-18 * diag) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; ++k) {  // a = J^T a J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq, v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  for (int i = 0; i < 3; ++i) w[i] = a[i][i];
}

}  // namespace

Frame EigenFrame(const double matrix[3][3]) {
  const Frame identity{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  double a[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[i][j] = matrix[i][j];
  }
  double w[3], v[3][3];
  Jacobi(a, w, v);
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int i, int j) { return w[i] > w[j]; });
  if (!(w[order[0]] > 0.0)) return identity;
  const Vec3 a0(v[0][order[0]], v[1][order[0]], v[2][order[0]]);
  Vec3 a1(v[0][order[1]], v[1][order[1]], v[2][order[1]]);
  const Vec3 u0 = a0 * (1.0 / Length(a0));
  a1 = a1 - u0 * Dot(a1, u0);  // Jacobi's vectors are orthogonal to rounding; make it tight
  const double l1 = Length(a1);
  if (!(l1 > 0.5)) return identity;
  const Vec3 u1 = a1 * (1.0 / l1);
  return {u0, u1, Cross(u0, u1)};
}

Frame PcaFrame(const PointsView& points, const Vec3& origin, const Aabb& box) {
  const size_t n = points.size();
  double reach = 0.0;  // sets the power-of-two scale
  for (int c = 0; c < 3; ++c) {
    reach = std::fmax(reach, std::fmax(std::fabs(box.lo[c] - origin[c]), std::fabs(box.hi[c] - origin[c])));
  }
  const Frame identity{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  if (!(reach > 0.0) || !std::isfinite(reach)) return identity;
  int e;
  std::frexp(reach, &e);
  e = std::max(e, -1000);                    // 2^-e must stay finite
  const double scale = std::ldexp(1.0, -e);  // a power of two: the products below are exact scalings
  double s[3] = {0, 0, 0}, ss[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  reference::Visit(points, [&](const auto& p) {
    for (size_t k = 0; k < p.size; ++k) {
      double q[3];
      for (int c = 0; c < 3; ++c) q[c] = (double(p.Get(k, c)) - origin[c]) * scale;
      for (int i = 0; i < 3; ++i) {
        s[i] += q[i];
        for (int j = i; j < 3; ++j) ss[i][j] += q[i] * q[j];
      }
    }
  });
  const double inv = 1.0 / static_cast<double>(n);
  double cov[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) cov[i][j] = cov[j][i] = ss[i][j] * inv - (s[i] * inv) * (s[j] * inv);
  }
  return EigenFrame(cov);
}

}  // namespace bvkit::internal
