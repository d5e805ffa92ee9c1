// The filters' error bounds (u = 2^-53, the unit roundoff; docs/collide.md
// has the derivation). Model: a product rounds to xy(1 + d) + h with |d| <= u
// and |h| <= 2^-1075 (h only on underflow); a sum or difference rounds to
// (x + y)(1 + d) and is exact on underflow.
//
// Orient3d, rows u = b - a, v = c - a, w = d - a: every monomial of the
// computed determinant carries at most 8 rounding factors (3 differences, the
// 2x2 minor's product and difference, the row product, two row sums), so
// |D~ - D| <= gamma_8 P + E with P the exact permanent (the sum of the
// monomials' magnitudes) and E <= (2 |w|_1 + 3) 2^-1075 (1 + 5u) the
// underflow terms, |w|_1 = |wx| + |wy| + |wz|. The computed permanent P~ goes
// through the same operations, so P <= (P~ + E) / (1 - u)^8. Hence
//   |D~ - D| <= 8u (1 + 17u) P~ + 1.0001 (2 |w|_1 + 3) 2^-1075,
// and the bound evaluated below, kFactor P~ + (|w|_1 + 2) 2^-1070
// with kFactor = 8u (1 + 64u) (Orient3dPlane, predicates.h), stays above it after its own three
// roundings. Overflow makes P~ infinite (it dominates every intermediate of
// D~), so the comparison fails and the exact path decides.
//
// Orient2d: 3 rounding factors per monomial (difference, product,
// difference) give |D~ - D| <= 3u (1 + 7u) P~ + 4 2^-1075; evaluated as
// kOrient2dFactor P~ + 2^-1070 with kOrient2dFactor = 3u (1 + 64u).
#include "collide/predicates.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include "collide/expansion.h"
#include "collide/fixed_point_sum.h"

namespace bvkit::internal {
namespace {

constexpr double kU = 0x1p-53;
static_assert(Orient3dPlane::kFactor == 8 * kU * (1 + 64 * kU), "the bound derived above");
constexpr double kOrient2dFactor = 3 * kU * (1 + 64 * kU);
constexpr double kUnderflowSlack = 0x1p-1070;

thread_local PredicateFallbacks tls_fallbacks;

/// The determinants as signed sums of products of the raw coordinates (no
/// differences, so every term is a product of input doubles):
/// orient3d = det(b,c,d) - det(a,c,d) + det(a,b,d) - det(a,b,c), each det
/// the 6 terms of u . (v x w).
constexpr int kOrient3dTerms = 24;
constexpr int kOrient2dTerms = 6;

void Det3Terms(const Vec3& u, const Vec3& v, const Vec3& w, bool negate, ProductTerm* out) {
  out[0] = {{u.x, v.y, w.z}, negate};
  out[1] = {{u.x, v.z, w.y}, !negate};
  out[2] = {{u.y, v.z, w.x}, negate};
  out[3] = {{u.y, v.x, w.z}, !negate};
  out[4] = {{u.z, v.x, w.y}, negate};
  out[5] = {{u.z, v.y, w.x}, !negate};
}

void Orient3dTerms(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, ProductTerm* out) {
  Det3Terms(b, c, d, false, out);
  Det3Terms(a, c, d, true, out + 6);
  Det3Terms(a, b, d, false, out + 12);
  Det3Terms(a, b, c, true, out + 18);
}

/// orient2d = det(b,c) + det(a,b) - det(a,c), det(u,v) = ux vy - uy vx.
void Orient2dTerms(double ax, double ay, double bx, double by, double cx, double cy, ProductTerm* out) {
  out[0] = {{bx, cy, 1.0}, false};
  out[1] = {{by, cx, 1.0}, true};
  out[2] = {{ax, by, 1.0}, false};
  out[3] = {{ay, bx, 1.0}, true};
  out[4] = {{ax, cy, 1.0}, true};
  out[5] = {{ay, cx, 1.0}, false};
}

/// The power of two that scales coords[0..n) so their largest magnitude is
/// below 2^(top + 1), if after it every nonzero one has its lowest bit at or
/// above 2^floor (so that products of `factors` of them have exact error
/// terms); false when the magnitudes span too widely for that.
bool ExpansionScale(const double* coords, int n, int top, int floor, int* scale) {
  int max_exp = INT32_MIN;
  for (int i = 0; i < n; ++i) {
    if (coords[i] != 0.0) max_exp = std::max(max_exp, std::ilogb(coords[i]));
  }
  if (max_exp == INT32_MIN) {
    *scale = 0;
    return true;
  }
  *scale = top - max_exp;
  // A double's lowest bit is at or above 2^(ilogb - 52) (its ulp; subnormals'
  // ulp is larger still).
  for (int i = 0; i < n; ++i) {
    if (coords[i] != 0.0 && std::ilogb(coords[i]) - 52 + *scale < floor) return false;
  }
  return true;
}

/// *out = p - q when that difference is exact in every coordinate (TwoSum's
/// error terms zero).
bool ExactDifference(const Vec3& p, const Vec3& q, Vec3* out) {
  double err[3];
  for (int k = 0; k < 3; ++k) TwoSum(p[k], -q[k], &(*out)[k], &err[k]);
  return err[0] == 0.0 && err[1] == 0.0 && err[2] == 0.0;
}

/// Sign of the exact sum of the terms, each scaled by 2^scale per factor
/// (exact: ExpansionScale checked the range), by expansion arithmetic.
int ExpansionSign(const ProductTerm* terms, int n, int factors, int scale) {
  double parts[kOrient3dTerms * 4];
  double scratch[2 * (kOrient3dTerms * 4 + 1)];
  int m = 0;
  for (int t = 0; t < n; ++t) {
    const double x = std::ldexp(terms[t].negative ? -terms[t].factor[0] : terms[t].factor[0], scale);
    const double y = std::ldexp(terms[t].factor[1], scale);
    double p, e;
    TwoProduct(x, y, &p, &e);
    if (factors == 2) {
      parts[m++] = e;
      parts[m++] = p;
      continue;
    }
    const double z = std::ldexp(terms[t].factor[2], scale);
    double pz, pz_err, ez, ez_err;
    TwoProduct(p, z, &pz, &pz_err);
    TwoProduct(e, z, &ez, &ez_err);
    parts[m++] = ez_err;
    parts[m++] = ez;
    parts[m++] = pz_err;
    parts[m++] = pz;
  }
  return ExactSumSign(parts, m, scratch);
}

}  // namespace

PredicateFallbacks& ThreadPredicateFallbacks() { return tls_fallbacks; }

// Orient3d's expansion path: scaled so the largest coordinate is below 2^331,
// 24 products of three stay below 2^1022 (no partial sum overflows); error
// terms of triple products need every lowest bit at or above 2^-358.
bool Orient3dExpansion(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int* sign) {
  const double coords[12] = {a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z};
  int scale = 0;
  if (!ExpansionScale(coords, 12, 330, -358, &scale)) return false;
  // Mesh coordinates usually differ exactly (nearby values): then the 6
  // triple products of the differences (24 components) replace the 24 of
  // the raw coordinates (96). The differences' lowest bits are no lower
  // than the coordinates', and their magnitudes at most twice as large.
  Vec3 u, v, w;
  if (ExactDifference(b, a, &u) && ExactDifference(c, a, &v) && ExactDifference(d, a, &w)) {
    ProductTerm terms[6];
    Det3Terms(w, u, v, false, terms);
    *sign = ExpansionSign(terms, 6, 3, scale);
    return true;
  }
  ProductTerm terms[kOrient3dTerms];
  Orient3dTerms(a, b, c, d, terms);
  *sign = ExpansionSign(terms, kOrient3dTerms, 3, scale);
  return true;
}

// Orient2d's: largest below 2^501 (6 products below 2^1005), lowest bits at
// or above 2^-537.
bool Orient2dExpansion(double ax, double ay, double bx, double by, double cx, double cy, int* sign) {
  const double coords[6] = {ax, ay, bx, by, cx, cy};
  int scale = 0;
  if (!ExpansionScale(coords, 6, 500, -537, &scale)) return false;
  ProductTerm terms[kOrient2dTerms];
  Orient2dTerms(ax, ay, bx, by, cx, cy, terms);
  *sign = ExpansionSign(terms, kOrient2dTerms, 2, scale);
  return true;
}

int Orient3dFixedPoint(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  ProductTerm terms[kOrient3dTerms];
  Orient3dTerms(a, b, c, d, terms);
  return FixedPointSumSign(terms, kOrient3dTerms);
}

int Orient2dFixedPoint(double ax, double ay, double bx, double by, double cx, double cy) {
  ProductTerm terms[kOrient2dTerms];
  Orient2dTerms(ax, ay, bx, by, cx, cy, terms);
  return FixedPointSumSign(terms, kOrient2dTerms);
}

int Orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // A repeated point (adjacent mesh triangles share vertices) makes the
  // determinant exactly zero, without the exact paths.
  if (d == a || d == b || d == c || a == b || a == c || b == c) return 0;
  int sign = 0;
  if (Orient3dExpansion(a, b, c, d, &sign)) {
    ++tls_fallbacks.expansion;
    return sign;
  }
  ++tls_fallbacks.fixed_point;
  return Orient3dFixedPoint(a, b, c, d);
}

int Orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double ux = bx - ax, uy = by - ay;
  const double vx = cx - ax, vy = cy - ay;
  const double l = ux * vy, r = uy * vx;
  const double det = l - r;
  const double bound = kOrient2dFactor * (std::fabs(l) + std::fabs(r)) + kUnderflowSlack;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  if ((ax == bx && ay == by) || (ax == cx && ay == cy) || (bx == cx && by == cy)) return 0;
  int sign = 0;
  if (Orient2dExpansion(ax, ay, bx, by, cx, cy, &sign)) {
    ++tls_fallbacks.expansion;
    return sign;
  }
  ++tls_fallbacks.fixed_point;
  return Orient2dFixedPoint(ax, ay, bx, by, cx, cy);
}

}  // namespace bvkit::internal
