// Error-free transformations and the sign of an exact sum of doubles
// (expansion arithmetic after Priest and Shewchuk, written from the
// technique): a sum or product of doubles is held exactly as a list of
// non-overlapping doubles whose largest component carries the sign.
#pragma once

#include <cmath>

namespace bvkit::internal {

/// s + e == a + b exactly, s = fl(a + b) (Knuth's branch-free TwoSum; exact
/// for all finite doubles whose sum does not overflow).
inline void TwoSum(double a, double b, double* s, double* e) {
  const double sum = a + b;
  const double b_virtual = sum - a;
  const double a_virtual = sum - b_virtual;
  *e = (a - a_virtual) + (b - b_virtual);
  *s = sum;
}

/// p + e == a * b exactly, p = fl(a * b), provided the error term does not
/// underflow (the product's lowest bit at least 2^-1074) and p does not
/// overflow. fma rounds once, so a*b - p is computed exactly.
inline void TwoProduct(double a, double b, double* p, double* e) {
  const double product = a * b;
  *e = std::fma(a, b, -product);
  *p = product;
}

/// Adds b to the non-overlapping expansion e[0..n) (increasing magnitude),
/// writing the result to out (which may not alias e) without zero
/// components; returns its length (at most n + 1). Shewchuk's Grow-Expansion.
inline int GrowExpansion(const double* e, int n, double b, double* out) {
  double q = b;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    double sum, err;
    TwoSum(q, e[i], &sum, &err);
    if (err != 0.0) out[m++] = err;
    q = sum;
  }
  if (q != 0.0) out[m++] = q;
  return m;
}

/// The sign of the exact sum of terms[0..n), by growing an expansion one
/// term at a time. Exact when no partial sum overflows. `scratch` holds
/// 2 (n + 1) doubles.
inline int ExactSumSign(const double* terms, int n, double* scratch) {
  double* cur = scratch;
  double* next = scratch + n + 1;
  int len = 0;
  for (int i = 0; i < n; ++i) {
    if (terms[i] == 0.0) continue;
    len = GrowExpansion(cur, len, terms[i], next);
    double* t = cur;
    cur = next;
    next = t;
  }
  if (len == 0) return 0;
  return cur[len - 1] > 0.0 ? 1 : -1;
}

}  // namespace bvkit::internal
