// Tests of SolveMinimumSphere (Welzl 1991 with Gaertner's 1999 pivoting).
//
// Three independent judges:
//  - a brute-force oracle over all 1..4-point subsets, in double for random
//    sets (n <= 40) and in exact integer arithmetic (GMP) for degenerate ones
//    and near-ties (n <= 14);
//  - the optimality certificate: support points on the sphere, the center in
//    their convex hull (barycentric coordinates solved exactly), every point
//    inside. Together these prove the ball is the minimum one (when the
//    center is in the hull of points on the sphere, no smaller ball contains
//    those points), so the check is as strong as an oracle, up to its
//    tolerances, and runs on 1e5-point inputs;
//  - closed-form answers for the degenerate families (lattices, cube corners,
//    exactly co-spherical integer points).

#include "base/min_sphere_solver.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace bvkit::internal {
namespace {

using Points = std::vector<Vec3>;

constexpr double kPi = 3.14159265358979323846;

// Mirrors the solver's MaxPivotRounds: 64 + 4 * ceil(log2(n + 1)).
size_t PivotRoundBound(size_t n) {
  size_t bits = 0;
  while (bits < 64 && (n >> bits) != 0) ++bits;
  return 64 + 4 * bits;
}

// |a - b| without overflow or underflow of the squares, for any magnitude.
double Distance(const Vec3& a, const Vec3& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  const double m = std::max(std::fabs(dx), std::max(std::fabs(dy), std::fabs(dz)));
  if (m == 0.0) return 0.0;
  const double x = dx / m, y = dy / m, z = dz / m;
  return m * std::sqrt(x * x + y * y + z * z);
}

// Diagonal of the bounding box: the scale of a point set.
double Extent(const Points& p) {
  Vec3 lo = p[0], hi = p[0];
  for (const Vec3& q : p) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], q[c]);
      hi[c] = std::max(hi[c], q[c]);
    }
  }
  return Distance(lo, hi);
}

// ---------------------------------------------------------------------------
// Exact arithmetic: rationals for the certificate, integers for the oracle.

struct QVec {
  mpq_class x, y, z;
};

QVec ToQ(const Vec3& v) { return {mpq_class(v.x), mpq_class(v.y), mpq_class(v.z)}; }
QVec Sub(const QVec& a, const QVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
mpq_class QDot(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Solves a x = b (k x k) by Gaussian elimination; false when singular.
bool SolveExact(std::vector<std::vector<mpq_class>> a, std::vector<mpq_class> b, std::vector<mpq_class>* x) {
  const size_t k = b.size();
  for (size_t col = 0; col < k; ++col) {
    size_t pivot = col;
    while (pivot < k && a[pivot][col] == 0) ++pivot;
    if (pivot == k) return false;
    std::swap(a[pivot], a[col]);
    std::swap(b[pivot], b[col]);
    for (size_t row = 0; row < k; ++row) {
      if (row == col || a[row][col] == 0) continue;
      const mpq_class f = a[row][col] / a[col][col];
      for (size_t c = col; c < k; ++c) a[row][c] -= f * a[col][c];
      b[row] -= f * b[col];
    }
  }
  x->resize(k);
  for (size_t i = 0; i < k; ++i) (*x)[i] = b[i] / a[i][i];
  return true;
}

// Exact integer images of the points: p_i = ints[i] * 2^exponent. Integer
// arithmetic (no gcd on every operation) keeps the exact oracle fast.
struct IntPoints {
  std::vector<std::array<mpz_class, 3>> ints;
  int exponent = 0;
};

IntPoints ToIntegers(const Points& p) {
  IntPoints out;
  int min_exponent = std::numeric_limits<int>::max();
  for (const Vec3& v : p) {
    for (int c = 0; c < 3; ++c) {
      if (v[c] == 0.0) continue;
      int e;
      std::frexp(v[c], &e);
      min_exponent = std::min(min_exponent, e - 53);
    }
  }
  if (min_exponent == std::numeric_limits<int>::max()) min_exponent = 0;
  out.exponent = min_exponent;
  for (const Vec3& v : p) {
    std::array<mpz_class, 3> q;
    for (int c = 0; c < 3; ++c) {
      int e = 0;
      const double f = std::frexp(v[c], &e);  // v = f 2^e, |f| in [0.5, 1)
      q[c] = mpz_class(static_cast<long>(std::ldexp(f, 53)));
      if (v[c] != 0.0) mpz_mul_2exp(q[c].get_mpz_t(), q[c].get_mpz_t(), e - 53 - min_exponent);
    }
    out.ints.push_back(q);
  }
  return out;
}

using ZVec = std::array<mpz_class, 3>;

mpz_class ZDot(const ZVec& a, const ZVec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Exact smallest sphere through the integer points q[t[0..k)] (center in their
// affine hull): center = c / d, squared radius = r / d^2, with d != 0. The
// center is q0 + sum mu_i Q_i, Q_i = q_i - q0, where 2 (Q_i . Q_j) mu = Q_i . Q_i
// is solved by Cramer's rule (adjugate over determinant). False if singular.
bool ExactCircumsphere(const IntPoints& ip, const size_t* t, int k, mpz_class* d, ZVec* c, mpz_class* r) {
  const ZVec& q0 = ip.ints[t[0]];
  const int m = k - 1;
  ZVec q[3];
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < 3; ++j) q[i][j] = ip.ints[t[i + 1]][j] - q0[j];
  }
  mpz_class a[3][3], b[3], adj[3][3];
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) a[i][j] = 2 * ZDot(q[i], q[j]);
    b[i] = ZDot(q[i], q[i]);
  }
  if (m == 0) {
    *d = 1;
  } else if (m == 1) {
    *d = a[0][0];
    adj[0][0] = 1;
  } else if (m == 2) {
    *d = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    adj[0][0] = a[1][1], adj[0][1] = -a[0][1], adj[1][0] = -a[1][0], adj[1][1] = a[0][0];
  } else {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        // adj[j][i] is the (i, j) cofactor.
        const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        adj[j][i] = a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1];
      }
    }
    *d = a[0][0] * adj[0][0] + a[0][1] * adj[1][0] + a[0][2] * adj[2][0];
  }
  if (*d == 0) return false;
  for (int j = 0; j < 3; ++j) (*c)[j] = q0[j] * *d;
  for (int i = 0; i < m; ++i) {
    mpz_class mu_times_d = 0;  // (adj b)_i
    for (int j = 0; j < m; ++j) mu_times_d += adj[i][j] * b[j];
    for (int j = 0; j < 3; ++j) (*c)[j] += mu_times_d * q[i][j];
  }
  ZVec diff;
  for (int j = 0; j < 3; ++j) diff[j] = q0[j] * *d - (*c)[j];
  *r = ZDot(diff, diff);
  return true;
}

struct OracleBall {
  Vec3 center;
  double radius = -1.0;
};

// Calls visit(indices, k) for every subset of 1..4 of the indices 0..n).
template <typename Visit>
void ForEachSubset(size_t n, Visit visit) {
  size_t t[4];
  for (t[0] = 0; t[0] < n; ++t[0]) {
    visit(t, 1);
    for (t[1] = t[0] + 1; t[1] < n; ++t[1]) {
      visit(t, 2);
      for (t[2] = t[1] + 1; t[2] < n; ++t[2]) {
        visit(t, 3);
        for (t[3] = t[2] + 1; t[3] < n; ++t[3]) visit(t, 4);
      }
    }
  }
}

// Closed-form circumsphere of points p[t[0..k)] in double: the point, the
// midpoint, the cross-product formula for triangles, Cramer's rule for
// tetrahedra (unlike the solver's Gram-Schmidt). False when the points are
// dependent up to `min_sine` (a relative area or volume threshold).
bool DoubleCircumsphere(const Points& p, const size_t* t, int k, double min_sine, Vec3* center, double* r_sq) {
  const Vec3& a = p[t[0]];
  Vec3 off;
  if (k == 1) {
    off = Vec3();
  } else if (k == 2) {
    off = (p[t[1]] - a) * 0.5;
    if (LengthSquared(off) == 0.0) return false;
  } else if (k == 3) {
    const Vec3 u = p[t[1]] - a, w = p[t[2]] - a;
    const Vec3 normal = Cross(u, w);
    const double nn = LengthSquared(normal);
    if (!(nn > min_sine * min_sine * LengthSquared(u) * LengthSquared(w))) return false;
    off = Cross(u * LengthSquared(w) - w * LengthSquared(u), normal) * (-0.5 / nn);
  } else {
    const Vec3 u = p[t[1]] - a, w = p[t[2]] - a, v = p[t[3]] - a;
    const double det = Dot(u, Cross(w, v));
    if (!(std::fabs(det) > min_sine * Length(u) * Length(w) * Length(v))) return false;
    off = (Cross(w, v) * LengthSquared(u) + Cross(v, u) * LengthSquared(w) + Cross(u, w) * LengthSquared(v)) *
          (0.5 / det);
  }
  *center = a + off;
  *r_sq = LengthSquared(off);
  return true;
}

// The exact minimum sphere by brute force: the smallest circumsphere of a
// 1..4-subset that contains every point, decided in integers (no tolerance).
// A double pass first discards the subsets that are clearly too large or
// clearly miss a point; only well-conditioned ones, by a wide margin.
OracleBall ExactOracle(const Points& p) {
  const size_t n = p.size();
  const IntPoints ip = ToIntegers(p);
  bool found = false;
  mpz_class best_d, best_r, best_d_sq;
  ZVec best_c;
  double best_r_sq_double = 0.0;
  ForEachSubset(n, [&](const size_t* t, int k) {
    Vec3 c_double;
    double r_sq_double;
    if (DoubleCircumsphere(p, t, k, 1e-6, &c_double, &r_sq_double)) {
      if (found && r_sq_double > best_r_sq_double * (1.0 + 1e-4)) return;
      for (const Vec3& point : p) {
        if (LengthSquared(point - c_double) > r_sq_double * (1.0 + 1e-4)) return;
      }
    }
    mpz_class d, r;
    ZVec c;
    if (!ExactCircumsphere(ip, t, k, &d, &c, &r)) return;
    const mpz_class d_sq = d * d;
    // r / d^2 >= best_r / best_d^2: not better.
    if (found && r * best_d_sq >= best_r * d_sq) return;
    for (size_t i = 0; i < n; ++i) {
      ZVec diff;
      for (int j = 0; j < 3; ++j) diff[j] = ip.ints[i][j] * d - c[j];
      if (ZDot(diff, diff) > r) return;
    }
    found = true;
    best_d = d, best_r = r, best_d_sq = d_sq, best_c = c;
    best_r_sq_double = std::ldexp(mpq_class(r, d_sq).get_d(), 2 * ip.exponent);
  });
  OracleBall ball;
  if (!found) return ball;
  for (int j = 0; j < 3; ++j) { ball.center[j] = std::ldexp(mpq_class(best_c[j], best_d).get_d(), ip.exponent); }
  ball.radius = std::ldexp(std::sqrt(mpq_class(best_r, best_d_sq).get_d()), ip.exponent);
  return ball;
}

// The same brute force in double, with a tiny relative containment
// tolerance. For general-position sets of n <= 40.
OracleBall DoubleOracle(const Points& p) {
  constexpr double kContain = 1e-12;
  OracleBall best;
  double best_r_sq = std::numeric_limits<double>::infinity();
  ForEachSubset(p.size(), [&](const size_t* t, int k) {
    Vec3 c;
    double r_sq;
    if (!DoubleCircumsphere(p, t, k, 1e-10, &c, &r_sq) || !(r_sq < best_r_sq)) return;
    for (const Vec3& point : p) {
      if (LengthSquared(point - c) > r_sq * (1.0 + kContain)) return;
    }
    best_r_sq = r_sq;
    best.center = c;
  });
  best.radius = std::sqrt(best_r_sq);
  return best;
}

// ---------------------------------------------------------------------------
// The certificate.

// Checks that `s` is a valid minimum-sphere certificate for p: support of 1..4
// distinct affinely independent points on the sphere, center in their convex
// hull, every point inside, pivot rounds within the bound.
void ExpectCertificate(const Points& p, const SolvedSphere& s, const std::string& what = "") {
  SCOPED_TRACE(what);
  const size_t n = p.size();
  ASSERT_TRUE(std::isfinite(s.radius) && s.radius >= 0.0) << s.radius;
  ASSERT_TRUE(std::isfinite(s.center.x) && std::isfinite(s.center.y) && std::isfinite(s.center.z));
  ASSERT_GE(s.support.size(), 1u);
  ASSERT_LE(s.support.size(), 4u);
  EXPECT_LT(s.pivot_rounds, PivotRoundBound(n));
  std::set<size_t> distinct(s.support.begin(), s.support.end());
  ASSERT_EQ(distinct.size(), s.support.size()) << "duplicate support index";
  for (size_t i : s.support) {
    ASSERT_LT(i, n);
    EXPECT_LE(std::fabs(Distance(p[i], s.center) - s.radius), 1e-12 * s.radius)
        << "support point " << i << " not on the sphere";
  }
  // Barycentric coordinates of the center's projection onto the support's
  // affine hull, exactly: (Q^T Q) mu = Q^T (c - q0), lambda_0 = 1 - sum mu.
  const size_t k = s.support.size() - 1;
  std::vector<QVec> q(k);
  const QVec q0 = ToQ(p[s.support[0]]);
  for (size_t i = 0; i < k; ++i) q[i] = Sub(ToQ(p[s.support[i + 1]]), q0);
  const QVec rhs = Sub(ToQ(s.center), q0);
  std::vector<std::vector<mpq_class>> g(k, std::vector<mpq_class>(k));
  std::vector<mpq_class> b(k), mu;
  for (size_t i = 0; i < k; ++i) {
    for (size_t j = 0; j < k; ++j) g[i][j] = QDot(q[i], q[j]);
    b[i] = QDot(q[i], rhs);
  }
  ASSERT_TRUE(SolveExact(g, b, &mu)) << "support is affinely dependent";
  mpq_class lambda0 = 1;
  for (size_t i = 0; i < k; ++i) {
    EXPECT_GE(mu[i].get_d(), -1e-9) << "center outside the support's hull";
    lambda0 -= mu[i];
  }
  EXPECT_GE(lambda0.get_d(), -1e-9) << "center outside the support's hull";
  double worst = 0.0;
  size_t worst_index = 0;
  for (size_t i = 0; i < n; ++i) {
    const double excess = Distance(p[i], s.center) - s.radius * (1.0 + 1e-12);
    if (excess > worst) worst = excess, worst_index = i;
  }
  EXPECT_EQ(worst, 0.0) << "point " << worst_index << " outside by " << worst;
}

// Solves and checks the certificate.
SolvedSphere SolveAndCheck(const Points& p, const std::string& what = "") {
  SolvedSphere s = SolveMinimumSphere(p.data(), p.size());
  ExpectCertificate(p, s, what);
  return s;
}

void ExpectBall(const SolvedSphere& s, const Vec3& center, double radius, double tolerance,
                const std::string& what = "") {
  SCOPED_TRACE(what);
  EXPECT_NEAR(s.radius, radius, tolerance * radius);
  EXPECT_LE(Distance(s.center, center), tolerance * radius)
      << "center (" << s.center.x << ", " << s.center.y << ", " << s.center.z << ")";
}

// Radius to 1e-12 relative, center to center_tolerance times the extent.
void ExpectMatchesOracle(const Points& p, const SolvedSphere& s, const OracleBall& oracle, const std::string& what,
                         double center_tolerance = 1e-9) {
  SCOPED_TRACE(what);
  ASSERT_GE(oracle.radius, 0.0);
  EXPECT_LE(std::fabs(s.radius - oracle.radius), 1e-12 * oracle.radius)
      << "solver " << s.radius << " oracle " << oracle.radius;
  EXPECT_LE(Distance(s.center, oracle.center), center_tolerance * Extent(p));
}

// The caller's convention: coordinates relative to the first point.
Points TranslatedByFirst(const Points& p) {
  Points q(p.size());
  for (size_t i = 0; i < p.size(); ++i) q[i] = p[i] - p[0];
  return q;
}

// ---------------------------------------------------------------------------
// Point generators (fixed seeds: every run sees the same sets).

// Three draws in a fixed order (the order in which function arguments are
// evaluated is unspecified, and every compiler must see the same sets).
template <typename Distribution>
Vec3 Draw3(Distribution& d, std::mt19937_64& rng) {
  const double x = d(rng);
  const double y = d(rng);
  const double z = d(rng);
  return Vec3(x, y, z);
}

Vec3 RandomInCube(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Draw3(u, rng);
}

Vec3 RandomOnSphere(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (;;) {
    const Vec3 v = Draw3(g, rng);
    const double len = Length(v);
    if (len > 1e-3) return v * (1.0 / len);
  }
}

Vec3 RandomInBall(std::mt19937_64& rng) {
  for (;;) {
    const Vec3 v = RandomInCube(rng);
    if (LengthSquared(v) <= 1.0) return v;
  }
}

// Distributions for the random tests: general position and degenerate ones.
enum class Dist {
  kCube,
  kBall,
  kSphere,
  kGauss,
  kClustered,
  kTinyClusters,
  kSlab,
  kPlanar,
  kCollinear,
  kDuplicated,
  kGrid,
  kCornerClusters,
  kCount
};

const char* DistName(Dist d) {
  static const char* kNames[] = {"cube", "ball",   "sphere",    "gauss",      "clustered", "tiny-clusters",
                                 "slab", "planar", "collinear", "duplicated", "grid",      "corner-clusters"};
  return kNames[static_cast<int>(d)];
}

Points Generate(Dist dist, size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> small_int(0, 4);
  Points p(n);
  Vec3 centers[4];
  for (Vec3& c : centers) c = RandomInCube(rng) * 10.0;
  const Vec3 axis = RandomOnSphere(rng);
  const Vec3 origin = RandomInCube(rng);
  for (size_t i = 0; i < n; ++i) {
    switch (dist) {
      case Dist::kCube: p[i] = RandomInCube(rng); break;
      case Dist::kBall: p[i] = RandomInBall(rng); break;
      case Dist::kSphere: p[i] = RandomOnSphere(rng) * 3.0; break;
      case Dist::kGauss: p[i] = Draw3(g, rng); break;
      case Dist::kClustered: {
        const Vec3& center = centers[rng() % 4];
        p[i] = center + RandomInBall(rng) * 1e-3;
        break;
      }
      case Dist::kTinyClusters: {
        const Vec3& center = centers[rng() % 2];
        p[i] = center + RandomInBall(rng) * 1e-9;
        break;
      }
      case Dist::kSlab: {
        const Vec3 v = RandomInCube(rng);
        p[i] = Vec3(v.x, v.y, v.z * 1e-6);
        break;
      }
      case Dist::kPlanar: {
        const Vec3 v = RandomInCube(rng);
        p[i] = Vec3(v.x, v.y, 0.5);
        break;
      }
      case Dist::kCollinear: {
        std::uniform_real_distribution<double> t(-2.0, 2.0);
        p[i] = origin + axis * t(rng);
        break;
      }
      case Dist::kDuplicated: p[i] = i < 5 || rng() % 2 ? RandomInCube(rng) : p[rng() % i]; break;
      case Dist::kGrid: p[i] = Draw3(small_int, rng); break;
      case Dist::kCornerClusters: {
        // Cube corners blurred by 1e-9: the support is decided by the blur,
        // and a pivot's excess (~1e-9) moves the center but grows the radius
        // by less than double resolution.
        const unsigned corner = rng() % 8;
        const Vec3 base(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
        p[i] = base + RandomInBall(rng) * 1e-9;
        break;
      }
      case Dist::kCount: break;
    }
  }
  return p;
}

// Integer points with x^2 + y^2 + z^2 = n_sq, all sign and order variants:
// exactly co-spherical in double (coordinates and squares are exact).
Points IntegerSpherePoints(int64_t n_sq) {
  std::vector<std::array<int64_t, 3>> out;
  for (int64_t a = 0; 3 * a * a <= n_sq; ++a) {
    for (int64_t b = a; a * a + 2 * b * b <= n_sq; ++b) {
      const int64_t rest = n_sq - a * a - b * b;
      int64_t c = static_cast<int64_t>(std::sqrt(static_cast<double>(rest)));
      while (c * c > rest) --c;
      while ((c + 1) * (c + 1) <= rest) ++c;
      if (c * c != rest || c < b) continue;
      std::array<int64_t, 3> t{a, b, c};
      do {
        for (int m = 0; m < 8; ++m) {
          out.push_back({m & 1 ? -t[0] : t[0], m & 2 ? -t[1] : t[1], m & 4 ? -t[2] : t[2]});
        }
      } while (std::next_permutation(t.begin(), t.end()));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  Points p;
  for (const auto& t : out) {
    p.push_back(Vec3(static_cast<double>(t[0]), static_cast<double>(t[1]), static_cast<double>(t[2])));
  }
  return p;
}

Points Lattice(int k) {
  Points p;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      for (int l = 0; l < k; ++l) p.push_back(Vec3(i, j, l));
    }
  }
  return p;
}

Points CubeCorners() {
  return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
}

// Points on a Fibonacci lattice of the unit sphere, normalised: |p| = 1 to
// within an ulp or two, as close to co-spherical as doubles allow.
Points FibonacciSphere(size_t n) {
  const double golden_angle = kPi * (3.0 - std::sqrt(5.0));
  Points p(n);
  for (size_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double rho = std::sqrt(1.0 - z * z);
    const double theta = golden_angle * static_cast<double>(i);
    const Vec3 v(rho * std::cos(theta), rho * std::sin(theta), z);
    p[i] = v * (1.0 / Length(v));
  }
  return p;
}

template <typename T>
void Shuffle(std::vector<T>* v, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::shuffle(v->begin(), v->end(), rng);
}

// ---------------------------------------------------------------------------
// 1. Brute-force oracles.

TEST(MinSphereSolverOracle, RandomSetsMatchDoubleBruteForce) {
  const Dist kGeneral[] = {Dist::kCube,      Dist::kBall, Dist::kSphere, Dist::kGauss,
                           Dist::kClustered, Dist::kSlab, Dist::kPlanar};
  for (uint64_t seed = 0; seed < 280; ++seed) {
    const Dist dist = kGeneral[seed % 7];
    const size_t n = 1 + (seed * 7919) % 40;
    const Points p = TranslatedByFirst(Generate(dist, n, seed));
    const std::string what = std::string(DistName(dist)) + " n=" + std::to_string(n) + " seed=" + std::to_string(seed);
    const SolvedSphere s = SolveAndCheck(p, what);
    ExpectMatchesOracle(p, s, DoubleOracle(p), what);
  }
}

TEST(MinSphereSolverOracle, DegenerateSetsMatchExactBruteForce) {
  const Dist kDegenerate[] = {Dist::kGrid,         Dist::kDuplicated, Dist::kCollinear,     Dist::kPlanar,
                              Dist::kTinyClusters, Dist::kSphere,     Dist::kCornerClusters};
  for (uint64_t seed = 0; seed < 140; ++seed) {
    const Dist dist = kDegenerate[seed % 7];
    const size_t n = 1 + (seed * 104729) % 14;
    const Points p = TranslatedByFirst(Generate(dist, n, 1000 + seed));
    const std::string what = std::string(DistName(dist)) + " n=" + std::to_string(n) + " seed=" + std::to_string(seed);
    const SolvedSphere s = SolveAndCheck(p, what);
    ExpectMatchesOracle(p, s, ExactOracle(p), what);
  }
}

TEST(MinSphereSolverOracle, UntranslatedTinySetsKeepRelativeAccuracy) {
  // Tiny clusters around |p| ~ 10, not translated: the solver's own local
  // frame keeps the radius accurate relative to the set's extent; the center
  // can only be as accurate as doubles near 10 are.
  for (uint64_t seed = 0; seed < 40; ++seed) {
    const Points p = Generate(Dist::kTinyClusters, 3 + seed % 20, 2000 + seed);
    const Points local = TranslatedByFirst(p);
    const OracleBall oracle = DoubleOracle(local);
    const SolvedSphere s = SolveMinimumSphere(p.data(), p.size());
    EXPECT_LE(std::fabs(s.radius - oracle.radius), 1e-12 * oracle.radius) << "seed " << seed;
    EXPECT_LE(Distance(s.center, oracle.center + p[0]), 1e-9 * Extent(p) + 4e-16 * Length(p[0])) << "seed " << seed;
  }
}

TEST(MinSphereSolverOracle, TiesMatchExactBruteForce) {
  // Subsets of exactly co-spherical integer points (x^2+y^2+z^2 = 3^2 * 5^2 * 13)
  // and of the 3x3x3 lattice: full of ties and of 5+ co-spherical points.
  const Points sphere = IntegerSpherePoints(3 * 3 * 5 * 5 * 13);
  const Points lattice = Lattice(3);
  ASSERT_GT(sphere.size(), 100u);
  for (uint64_t seed = 0; seed < 60; ++seed) {
    std::mt19937_64 rng(seed);
    const Points& source = seed % 2 ? sphere : lattice;
    const size_t n = 4 + seed % 11;
    Points p(n);
    for (Vec3& q : p) q = source[rng() % source.size()];
    const std::string what = std::string(seed % 2 ? "sphere" : "lattice") + " subset n=" + std::to_string(n) +
                             " seed=" + std::to_string(seed);
    const SolvedSphere s = SolveAndCheck(p, what);
    ExpectMatchesOracle(p, s, ExactOracle(p), what);
  }
}

TEST(MinSphereSolverOracle, NearTiesMatchExactBruteForce) {
  // Points on a sphere with radial noise around the solver's own "outside"
  // tolerance, and nearly coplanar or collinear sets: the rounds where ties
  // are decided by rounding, not geometry.
  std::mt19937_64 rng(50);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double noise : {1e-15, 1e-14, 1e-13, 3e-13, 1e-12, 1e-10, 1e-7}) {
    for (int it = 0; it < 30; ++it) {
      const size_t n = 3 + rng() % 12;
      Points p(n);
      for (Vec3& x : p) {
        switch (it % 3) {
          case 0: {
            const Vec3 direction = RandomOnSphere(rng);
            x = direction * (1.0 + noise * u(rng));
            break;
          }
          case 1:
            x = Draw3(u, rng);
            x.z *= noise;
            break;
          default:
            x = Draw3(u, rng);
            x.y *= noise, x.z *= noise;
            break;
        }
      }
      p = TranslatedByFirst(p);
      const std::string what = "noise " + std::to_string(noise) + " it " + std::to_string(it);
      const SolvedSphere s = SolveAndCheck(p, what);
      ExpectMatchesOracle(p, s, ExactOracle(p), what);
    }
  }
}

TEST(MinSphereSolverOracle, RoundingDecidedCasesMatchExactBruteForce) {
  // Nearly co-circular points (unit circle, z noise ~1e-6): found by a random
  // search as inputs where move-to-front rejects an affinely dependent push,
  // or where its round result fails the certificate and the subset search
  // takes over. Kept verbatim as regressions for those two paths.
  //
  // The center is ill-conditioned here: shifting it by dz along the slab's
  // normal changes the distances by only ~1e-6 dz, so the solver's relative
  // tolerance on "outside" (1e-13 on r^2) leaves the center free to ~1e-7
  // while the radius stays exact to 1e-13. The center is checked to 1e-6.
  const std::vector<Points> cases = {
      {
          // rejected push
          {0.97191142601299962, -0.2353469353643205, -2.0901175491566146e-07},
          {-0.60838656584466422, 0.79364084225784148, -9.7896027222285305e-07},
          {-0.98217539452909042, 0.18796673743411493, 8.937691183053087e-07},
          {0.11773948684618314, -0.99304451724844511, -4.0806002052813069e-07},
          {-0.99315103877884692, 0.11683755463247812, -3.6643503602235559e-08},
          {0.76043537737858613, 0.64941360998295017, -4.8555603159815827e-07},
          {0.12046612595632429, 0.99271743839678517, 1.945755763454764e-07},
          {-0.59584915165149077, -0.8030963755840258, -6.1242388023295086e-07},
          {0.9394713784483425, 0.34262739101883144, -4.4525773587572571e-07},
          {-0.061935649193078653, 0.99808014475743978, -2.998175646937833e-07},
          {-0.94235239311881369, 0.33462212596187479, -7.0039304119722988e-07},
          {-0.99965303519240267, 0.026340258742404817, 9.5767108425073413e-07},
      },
      {
          // certificate fallback
          {0.8976074249827688, -0.44079576973446916, -9.8565728033818741e-07},
          {-0.97908770000552359, -0.20343862882425717, 7.1175881382274332e-07},
          {-0.48754551833113319, 0.87309757046691328, 7.1512601281299902e-07},
          {0.91826493389224584, -0.39596655311259471, -5.8084336465521046e-07},
          {-0.84108427176147915, 0.54090410221726204, -2.5925791365139693e-07},
          {-0.64298628743498043, -0.76587768877972984, -8.0244532410818402e-07},
          {0.45138234725124843, 0.89233064308582022, 7.9470972802260225e-07},
      },
      {
          // certificate fallback
          {0.91346688749223492, -0.4069130686709983, 9.6737845144557079e-07},
          {-0.95704207442082434, -0.28994907792280583, 9.6335297079691574e-07},
          {-0.91547357855788747, 0.402378089565542, -8.9527196096029815e-07},
          {0.0090266426617126357, 0.99995925903121563, 3.8604671209422281e-07},
          {-0.53639615814707275, 0.8439663272459752, -1.7939699845307067e-07},
          {-0.68108899342528517, -0.73220064397331142, 8.5963447144276254e-07},
          {0.99998451191794246, 0.0055656018753064392, -9.4594696109851608e-07},
          {0.34826721040040276, -0.9373953009056113, 1.3150672482720017e-07},
          {-0.96206924575342168, 0.27280536353862667, 3.1922019843182258e-07},
          {0.13244995810785803, 0.99118969354873065, 5.4862767550416052e-07},
          {-0.43145126238653891, 0.90213624701874273, 7.320185032297754e-07},
          {0.427718931874702, -0.90391178514054349, -6.3885822780800656e-07},
          {-0.89566007468146913, -0.44473928387492956, -2.5678893651790502e-07},
      },
      {
          // certificate fallback
          {-0.58013886878461174, -0.81451758294423027, 6.0842207353700893e-07},
          {-0.79803493910588785, -0.60261118141490022, -8.3191154121761988e-07},
          {0.35072059861845362, 0.93648014485343656, 1.8754377296356117e-07},
          {0.95136376477693974, -0.3080697762998631, 3.7077538198524306e-07},
          {0.91220147527108564, 0.40974195356743121, 6.2365450750115127e-07},
          {-0.72029799044916498, 0.69366476410071065, 1.4993553277330029e-07},
          {0.85371922338361994, -0.52073360523905965, -4.4256054983102164e-07},
          {0.65589300992143251, -0.75485386634513818, -4.9418471712011775e-07},
          {0.19277673205920368, -0.98124264663566985, 9.5486121979243129e-07},
          {0.9999993800555379, 0.0011135028244099582, -4.7611658407152023e-07},
      },
      {
          // rejected push
          {-0.99944895172113846, 0.03319326593629144, 8.3152148910669907e-08},
          {0.99710534793889494, 0.076032395146116663, 5.7016534627075168e-07},
          {0.82303640327024774, 0.56798862567130171, -6.4059451628743043e-07},
          {0.69167882718991558, 0.72220523400013026, 2.5523024985582853e-07},
          {0.22463145307554497, -0.97444379534643721, 6.1753756567925543e-07},
          {-0.7687178726831172, 0.63958801756876504, -9.3042751108145225e-07},
          {-0.73857471886769166, 0.67417162848158352, 8.0323967345193426e-08},
          {-0.32796169948485898, -0.94469102021295992, 8.8074784969345267e-07},
          {0.56275837735521084, 0.82662144220709044, 3.5888404983962572e-07},
          {0.8835121598522131, 0.46840822302055868, -8.0073991912549204e-07},
          {0.99833741722039038, -0.057640275656177367, -2.8169671563616535e-07},
          {0.97754303796321595, 0.21073587480456818, -8.7135611089478651e-07},
          {-0.2416603140260164, 0.97036090843811673, 2.7309084597722256e-07},
      },
      {
          // rejected push
          {-0.30477747345311673, 0.95242358836577268, 8.4076190034252279e-07},
          {-0.82006788173814249, 0.57226625738507064, -2.7295511978359156e-07},
          {0.92288989857442905, -0.38506393639145192, -6.4150630942014648e-07},
          {0.80140453334540929, 0.59812270809042756, 4.952755133686146e-07},
          {0.18020791447216422, -0.98362854145332379, 6.6489092302908116e-07},
          {-0.79530044266862843, 0.60621547810253384, -2.0010540358083882e-07},
          {0.98717131753427201, -0.15966461673661325, -3.7131410342919309e-07},
          {-0.014866273057195218, 0.99988949085655909, 9.9372716198763223e-07},
          {-0.58224157175912183, 0.81301583755512863, 1.8911097579968028e-07},
          {0.40564170636356994, -0.91403216905011131, 7.2862193640147472e-07},
          {0.15427723750750003, 0.98802759778614202, -5.4954807519254075e-07},
          {0.14177449930402031, 0.98989898037481294, 3.6362108277170988e-07},
          {0.41293482893181338, -0.91076057614229988, 1.9166332483455427e-07},
      },
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const Points p = TranslatedByFirst(cases[i]);
    const std::string what = "case " + std::to_string(i);
    const SolvedSphere s = SolveAndCheck(p, what);
    ExpectMatchesOracle(p, s, ExactOracle(p), what, 1e-6);
  }
}

// ---------------------------------------------------------------------------
// 2-3. Degenerate inputs, one family per test.

TEST(MinSphereSolverDegenerate, SinglePoint) {
  const Points p = {{0.25, -3.0, 1e-7}};
  const SolvedSphere s = SolveAndCheck(p);
  EXPECT_EQ(s.radius, 0.0);
  EXPECT_EQ(s.center, p[0]);
  EXPECT_EQ(s.support, std::vector<size_t>{0});
  EXPECT_EQ(s.pivot_rounds, 0u);
}

TEST(MinSphereSolverDegenerate, AllPointsEqual) {
  for (const Vec3 v : {Vec3(0, 0, 0), Vec3(0.3, -2.0, 7.0), Vec3(1e-300, 1e300, -5)}) {
    const Points p(10000, v);
    const SolvedSphere s = SolveAndCheck(p);
    EXPECT_EQ(s.radius, 0.0);
    EXPECT_EQ(s.center, v);
    EXPECT_EQ(s.support.size(), 1u);
  }
}

TEST(MinSphereSolverDegenerate, TwoDistinctPointsRepeated) {
  const Vec3 a(1.0, 2.0, 3.0), b(-4.0, 0.5, 9.0);
  Points p;
  for (int i = 0; i < 5000; ++i) p.push_back(i % 3 ? a : b);
  Shuffle(&p, 3);
  const SolvedSphere s = SolveAndCheck(p);
  ExpectBall(s, (a + b) * 0.5, 0.5 * Length(a - b), 1e-15);
  ASSERT_EQ(s.support.size(), 2u);
  EXPECT_NE(p[s.support[0]], p[s.support[1]]);
  // And with the first point far from both (all inside the diametral ball).
  p.insert(p.begin(), (a + b) * 0.5);
  ExpectBall(SolveAndCheck(p), (a + b) * 0.5, 0.5 * Length(a - b), 1e-15);
}

TEST(MinSphereSolverDegenerate, Collinear) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> t(-1.0, 2.0);
  const Vec3 origin(0.5, -1.0, 2.0), dir(0.3, 0.4, -1.2);
  Points p;
  for (int i = 0; i < 2000; ++i) p.push_back(origin + dir * t(rng));
  const Vec3 lo = origin + dir * -1.5, hi = origin + dir * 2.5;
  p.push_back(lo);
  p.push_back(hi);
  Shuffle(&p, 5);
  const SolvedSphere s = SolveAndCheck(p);
  ExpectBall(s, (lo + hi) * 0.5, 0.5 * Length(hi - lo), 1e-12);
  // Axis-aligned (exactly collinear, many duplicates).
  Points q;
  for (int i = 0; i < 1000; ++i) q.push_back(Vec3(i % 17, 0, 0));
  ExpectBall(SolveAndCheck(q), Vec3(8, 0, 0), 8.0, 1e-15);
}

TEST(MinSphereSolverDegenerate, Coplanar) {
  std::mt19937_64 rng(12);
  Points p;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 v = RandomInBall(rng);
    p.push_back(Vec3(v.x, v.y, 0.0) * 0.99);
  }
  // An acute triangle on the unit circle: the answer is that circle.
  for (double angle : {0.3, 2.4, 4.4}) p.push_back(Vec3(std::cos(angle), std::sin(angle), 0.0));
  Shuffle(&p, 6);
  ExpectBall(SolveAndCheck(p), Vec3(0, 0, 0), 1.0, 1e-12);
  // Exactly coplanar integer points in a tilted plane x + y + z = 6.
  Points q;
  for (int i = 0; i <= 6; ++i) {
    for (int j = 0; i + j <= 6; ++j) q.push_back(Vec3(i, j, 6 - i - j));
  }
  // The MEB of the triangle (6,0,0), (0,6,0), (0,0,6): its circumcircle.
  ExpectBall(SolveAndCheck(q), Vec3(2, 2, 2), std::sqrt(24.0), 1e-12);
}

TEST(MinSphereSolverDegenerate, CoCircular) {
  // 1000 points on a circle tilted in 3D (rounded to doubles).
  Points p;
  const Vec3 u = Vec3(1, 2, 2) * (1.0 / 3.0), w = Vec3(2, 1, -2) * (1.0 / 3.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = 2.0 * kPi * i / 1000.0;
    p.push_back(Vec3(1, 1, 1) + u * (5.0 * std::cos(a)) + w * (5.0 * std::sin(a)));
  }
  Shuffle(&p, 7);
  ExpectBall(SolveAndCheck(p), Vec3(1, 1, 1), 5.0, 1e-12);
  // Exactly co-circular integer points: x^2 + y^2 = 1105^2 (500 of them).
  Points q;
  const int64_t r = 1105;
  for (int64_t x = -r; x <= r; ++x) {
    const int64_t rest = r * r - x * x;
    const int64_t y = static_cast<int64_t>(std::llround(std::sqrt(static_cast<double>(rest))));
    if (y * y != rest) continue;
    q.push_back(Vec3(x, y, 0));
    if (y != 0) q.push_back(Vec3(x, -y, 0));
  }
  ASSERT_GT(q.size(), 100u);
  Shuffle(&q, 8);
  ExpectBall(SolveAndCheck(q), Vec3(0, 0, 0), 1105.0, 1e-13);
}

TEST(MinSphereSolverDegenerate, CoSpherical10k) {
  std::mt19937_64 rng(13);
  Points p;
  for (int i = 0; i < 10000; ++i) p.push_back(RandomOnSphere(rng) * 2.0 + Vec3(1, -1, 3));
  ExpectBall(SolveAndCheck(p), Vec3(1, -1, 3), 2.0, 1e-12);
}

TEST(MinSphereSolverDegenerate, CubeCorners) {
  Points p = CubeCorners();
  // Every order of the 8 corners: move-to-front meets the ties differently.
  std::vector<int> order = {0, 1, 2, 3, 4, 5, 6, 7};
  int count = 0;
  do {
    if (count++ % 7 != 0) continue;  // a spread-out sample of the 40320 orders
    Points q;
    for (int i : order) q.push_back(p[i]);
    ExpectBall(SolveAndCheck(q), Vec3(0.5, 0.5, 0.5), std::sqrt(3.0) / 2.0, 1e-15);
  } while (std::next_permutation(order.begin(), order.end()));
  // Scaled, shifted, repeated.
  Points r;
  for (int i = 0; i < 100; ++i) {
    for (const Vec3& c : p) r.push_back(c * 3.0 + Vec3(-7, 2, 0.5));
  }
  Shuffle(&r, 9);
  ExpectBall(SolveAndCheck(r), Vec3(-5.5, 3.5, 2.0), 1.5 * std::sqrt(3.0), 1e-15);
}

TEST(MinSphereSolverDegenerate, Lattice10) {
  Points p = Lattice(10);
  ExpectBall(SolveAndCheck(p), Vec3(4.5, 4.5, 4.5), std::sqrt(3.0) * 4.5, 1e-15);
  Shuffle(&p, 10);
  ExpectBall(SolveAndCheck(p), Vec3(4.5, 4.5, 4.5), std::sqrt(3.0) * 4.5, 1e-15);
}

TEST(MinSphereSolverDegenerate, NearDuplicatesWithinOneUlp) {
  // The 8 points {0, ulp}^3 around 1.0, translated by the first point as the
  // caller does: a cube of side 2^-52.
  const double ulp = std::nextafter(1.0, 2.0) - 1.0;
  Points p;
  for (int i = 0; i < 8; ++i) p.push_back(Vec3(i & 1 ? ulp : 0, i & 2 ? ulp : 0, i & 4 ? ulp : 0));
  ExpectBall(SolveAndCheck(p), Vec3(ulp / 2, ulp / 2, ulp / 2), std::sqrt(3.0) * ulp / 2, 1e-15);
  // A random cloud where every point also appears perturbed by one ulp in
  // each coordinate direction (each support point has near-twins).
  std::mt19937_64 rng(14);
  Points q;
  for (int i = 0; i < 10; ++i) {
    const Vec3 v = RandomInCube(rng);
    q.push_back(v);
    q.push_back(Vec3(std::nextafter(v.x, 2.0), v.y, v.z));
    q.push_back(Vec3(v.x, std::nextafter(v.y, -2.0), v.z));
    q.push_back(Vec3(v.x, v.y, std::nextafter(v.z, 2.0)));
  }
  const SolvedSphere s = SolveAndCheck(q);
  ExpectMatchesOracle(q, s, DoubleOracle(q), "near-twins");
  // Large set of near-duplicates around a tiny sphere.
  Points r;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 v = RandomOnSphere(rng);
    r.push_back(v);
    r.push_back(Vec3(std::nextafter(v.x, 0.0), std::nextafter(v.y, 0.0), std::nextafter(v.z, 0.0)));
  }
  ExpectBall(SolveAndCheck(r), Vec3(0, 0, 0), 1.0, 1e-12);
}

TEST(MinSphereSolverDegenerate, TinyAndHugeExtents) {
  const Points base = Generate(Dist::kCube, 5000, 15);
  const SolvedSphere reference = SolveAndCheck(base, "unit");
  // 8e307: differences of coordinates overflow double (the solver halves first).
  for (double scale : {1e-150, 1e-300, 1e150, 1e300, 8e307}) {
    Points p(base.size());
    for (size_t i = 0; i < p.size(); ++i) p[i] = base[i] * scale;
    const SolvedSphere s = SolveAndCheck(p, "scale " + std::to_string(std::log10(scale)));
    EXPECT_NEAR(s.radius / scale, reference.radius, 1e-12 * reference.radius);
    EXPECT_LE(Distance(s.center * (1.0 / scale), reference.center), 1e-12 * reference.radius);
  }
  // Degenerate families at the extremes: cube corners and a co-circle.
  for (double scale : {1e-150, 1e150}) {
    Points corners = CubeCorners();
    for (Vec3& c : corners) c = c * scale;
    ExpectBall(SolveAndCheck(corners), Vec3(0.5, 0.5, 0.5) * scale, std::sqrt(3.0) / 2 * scale, 1e-14);
  }
}

TEST(MinSphereSolverDegenerate, TranslatedCopies) {
  // Each set, offset by 1e6 (rounded), then translated by its first point as
  // the caller does, must give the set's sphere to 1e-9 of its extent.
  std::vector<std::pair<std::string, Points>> sets = {
      {"cube corners", CubeCorners()},
      {"lattice", Lattice(6)},
      {"random", Generate(Dist::kCube, 2000, 16)},
      {"sphere", Generate(Dist::kSphere, 2000, 17)},
      {"planar", Generate(Dist::kPlanar, 500, 18)},
      {"collinear", Generate(Dist::kCollinear, 500, 19)},
      {"grid", Generate(Dist::kGrid, 500, 20)},
  };
  for (const auto& [name, base] : sets) {
    const SolvedSphere reference = SolveAndCheck(base, name);
    Points shifted(base.size());
    for (size_t i = 0; i < base.size(); ++i) shifted[i] = base[i] + Vec3(1e6, 1e6, 1e6);
    const Points local = TranslatedByFirst(shifted);
    const SolvedSphere s = SolveAndCheck(local, name + " translated");
    const double extent = Extent(base);
    const Vec3 center = s.center + shifted[0] - Vec3(1e6, 1e6, 1e6);
    EXPECT_NEAR(s.radius, reference.radius, 1e-9 * extent) << name;
    EXPECT_LE(Distance(center, reference.center), 1e-9 * extent) << name;
  }
}

// ---------------------------------------------------------------------------
// 4. Termination and time on the hardest ties.

TEST(MinSphereSolverTermination, FibonacciSphere100k) {
  Points p = FibonacciSphere(100000);
  for (int pass = 0; pass < 2; ++pass) {
    const SolvedSphere s = SolveAndCheck(p);
    ExpectBall(s, Vec3(0, 0, 0), 1.0, 1e-12);
    EXPECT_LT(s.pivot_rounds, PivotRoundBound(p.size()));
    Shuffle(&p, 21);
  }
}

TEST(MinSphereSolverTermination, ExactlyCoSphericalIntegerPoints) {
  // 122880 integer points with x^2 + y^2 + z^2 = 223092870 = 2*3*5*...*23.
  const int64_t n_sq = 223092870;
  Points p = IntegerSpherePoints(n_sq);
  ASSERT_GE(p.size(), 100000u);
  Shuffle(&p, 22);
  const double radius = std::sqrt(static_cast<double>(n_sq));
  const SolvedSphere s = SolveAndCheck(p);
  ExpectBall(s, Vec3(0, 0, 0), radius, 1e-12);
  // As the caller would pass them: relative to the first point (exact here).
  const Points local = TranslatedByFirst(p);
  const SolvedSphere t = SolveAndCheck(local, "translated");
  ExpectBall(t, p[0] * -1.0, radius, 1e-12, "translated");
}

TEST(MinSphereSolverTermination, Lattice50) {
  Points p = Lattice(50);
  const double radius = std::sqrt(3.0) * 49.0 / 2.0;
  for (int pass = 0; pass < 3; ++pass) {
    const SolvedSphere s = SolveAndCheck(p);
    ExpectBall(s, Vec3(24.5, 24.5, 24.5), radius, 1e-15);
    EXPECT_LT(s.pivot_rounds, PivotRoundBound(p.size()));
    Shuffle(&p, 23 + pass);
  }
  // Translated so that the first point (a random one) is the origin.
  const Points local = TranslatedByFirst(p);
  ExpectBall(SolveAndCheck(local), Vec3(24.5, 24.5, 24.5) - p[0], radius, 1e-15);
}

// ---------------------------------------------------------------------------
// 5. Large random inputs, judged by the certificate.

TEST(MinSphereSolverRandom, LargeInputsHaveValidCertificates) {
  for (int d = 0; d < static_cast<int>(Dist::kCount); ++d) {
    for (uint64_t seed : {100u, 101u}) {
      const Dist dist = static_cast<Dist>(d);
      const Points p = Generate(dist, 100000, seed * 31 + d);
      const SolvedSphere s = SolveAndCheck(p, std::string(DistName(dist)) + " 1e5");
      EXPECT_LT(s.pivot_rounds, 40u) << DistName(dist);
    }
  }
}

TEST(MinSphereSolverRandom, SupportOfOptimumAgreesAcrossOrders) {
  // The minimum sphere does not depend on the input order.
  Points p = Generate(Dist::kGauss, 20000, 30);
  const SolvedSphere first = SolveAndCheck(p);
  for (uint64_t seed = 0; seed < 5; ++seed) {
    Shuffle(&p, 40 + seed);
    const SolvedSphere s = SolveAndCheck(p);
    EXPECT_NEAR(s.radius, first.radius, 1e-13 * first.radius);
    EXPECT_LE(Distance(s.center, first.center), 1e-12 * first.radius);
  }
}

}  // namespace
}  // namespace bvkit::internal
