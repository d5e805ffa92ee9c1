#include "testing/exact_geometry.h"

#include <gmpxx.h>

#include <vector>

namespace bvkit::testing {
namespace {

mpq_class Q(double v) { return mpq_class(v); }  // mpq_set_d: exact

int Sign(const mpq_class& v) { return sgn(v); }

constexpr int kRows = 5, kCols = 6;
using Matrix = std::vector<std::vector<mpq_class>>;  // kRows x (columns + 1), last = b

/// Row-reduces m in place (Gauss-Jordan over the first `cols` columns);
/// returns the rank and the pivot column of each pivot row.
int Reduce(Matrix& m, int cols, std::vector<int>* pivot_cols) {
  int rank = 0;
  for (int c = 0; c < cols && rank < kRows; ++c) {
    int r = rank;
    while (r < kRows && m[r][c] == 0) ++r;
    if (r == kRows) continue;
    std::swap(m[r], m[rank]);
    const mpq_class inv = 1 / m[rank][c];
    for (auto& v : m[rank]) v *= inv;
    for (int o = 0; o < kRows; ++o) {
      if (o == rank || m[o][c] == 0) continue;
      const mpq_class f = m[o][c];
      for (size_t k = 0; k < m[o].size(); ++k) m[o][k] -= f * m[rank][k];
    }
    if (pivot_cols) pivot_cols->push_back(c);
    ++rank;
  }
  return rank;
}

}  // namespace

int RationalOrient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const mpq_class ux = Q(b.x) - Q(a.x), uy = Q(b.y) - Q(a.y), uz = Q(b.z) - Q(a.z);
  const mpq_class vx = Q(c.x) - Q(a.x), vy = Q(c.y) - Q(a.y), vz = Q(c.z) - Q(a.z);
  const mpq_class wx = Q(d.x) - Q(a.x), wy = Q(d.y) - Q(a.y), wz = Q(d.z) - Q(a.z);
  const mpq_class det = wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx);
  return Sign(det);
}

int RationalOrient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const mpq_class det = (Q(bx) - Q(ax)) * (Q(cy) - Q(ay)) - (Q(by) - Q(ay)) * (Q(cx) - Q(ax));
  return Sign(det);
}

bool RationalTrianglesIntersect(const Vec3 p[3], const Vec3 q[3]) {
  // Columns l0..l2 = (p_i, 1, 0), m0..m2 = (-q_j, 0, 1); right side (0, 0, 0, 1, 1).
  mpq_class a[kRows][kCols];
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      a[k][i] = Q(p[i][k]);
      a[k][3 + i] = -Q(q[i][k]);
    }
    a[3][i] = 1;
    a[4][i] = 0;
    a[3][3 + i] = 0;
    a[4][3 + i] = 1;
  }
  const mpq_class rhs[kRows] = {0, 0, 0, 1, 1};
  Matrix full(kRows, std::vector<mpq_class>(kCols + 1));
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) full[r][c] = a[r][c];
    full[r][kCols] = rhs[r];
  }
  const int rank = Reduce(full, kCols, nullptr);
  // Every basis: `rank` independent columns; solve, check consistency and x >= 0.
  for (int mask = 1; mask < (1 << kCols); ++mask) {
    if (__builtin_popcount(mask) != rank) continue;
    std::vector<int> cols;
    for (int c = 0; c < kCols; ++c) {
      if (mask >> c & 1) cols.push_back(c);
    }
    Matrix m(kRows, std::vector<mpq_class>(cols.size() + 1));
    for (int r = 0; r < kRows; ++r) {
      for (size_t k = 0; k < cols.size(); ++k) m[r][k] = a[r][cols[k]];
      m[r][cols.size()] = rhs[r];
    }
    std::vector<int> pivots;
    if (Reduce(m, static_cast<int>(cols.size()), &pivots) != rank) continue;  // not a basis
    bool ok = true;
    for (int r = rank; r < kRows && ok; ++r) ok = m[r][cols.size()] == 0;  // consistent
    for (int r = 0; r < rank && ok; ++r) ok = m[r][cols.size()] >= 0;      // x >= 0
    if (ok) return true;
  }
  return false;
}

}  // namespace bvkit::testing
