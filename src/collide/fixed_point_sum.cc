#include "collide/fixed_point_sum.h"

#include <array>
#include <cmath>
#include <cstdint>

namespace bvkit::internal {
namespace {

using u64 = uint64_t;
using u128 = unsigned __int128;

// 3 factors of exponents in [-1126, 971] spread over 6,291 bits, plus a
// 159-bit product, 6 bits of carries for 64 terms and a sign bit: 6,457 bits.
constexpr int kLimbs = 104;
using Accumulator = std::array<u64, kLimbs>;

/// |v| = mantissa * 2^exponent with an integer mantissa below 2^53.
void Decompose(double v, u64* mantissa, int* exponent) {
  int e = 0;
  const double f = std::frexp(std::fabs(v), &e);  // f in [0.5, 1)
  *mantissa = static_cast<u64>(std::ldexp(f, 53));
  *exponent = e - 53;
}

/// acc += value << shift (or -=), value given as 3 limbs, modulo 2^(64 kLimbs).
void AddShifted(Accumulator& acc, const u64 value[3], int shift, bool subtract) {
  u64 shifted[4] = {0, 0, 0, 0};
  const int bits = shift % 64;
  for (int i = 0; i < 3; ++i) {
    shifted[i] |= value[i] << bits;
    if (bits != 0) shifted[i + 1] |= value[i] >> (64 - bits);
  }
  u64 carry = 0;  // or borrow
  for (int i = 0, limb = shift / 64; limb < kLimbs && (i < 4 || carry != 0); ++i, ++limb) {
    const u64 part = i < 4 ? shifted[i] : 0;
    const u128 old = acc[limb];
    if (!subtract) {
      const u128 sum = old + part + carry;
      acc[limb] = static_cast<u64>(sum);
      carry = static_cast<u64>(sum >> 64);
    } else {
      const u128 need = static_cast<u128>(part) + carry;
      acc[limb] = static_cast<u64>(old - need);
      carry = old < need ? 1 : 0;
    }
  }
}

}  // namespace

int FixedPointSumSign(const ProductTerm* terms, int n) {
  u64 mantissa[64][3];
  int exponent[64];
  bool live[64];
  bool negative[64];
  int base = 0;
  bool any = false;
  for (int t = 0; t < n; ++t) {
    live[t] = true;
    negative[t] = terms[t].negative;
    int q = 0;
    for (int k = 0; k < 3; ++k) {
      const double f = terms[t].factor[k];
      if (f == 0.0) live[t] = false;
      if (f < 0.0) negative[t] = !negative[t];
      int e = 0;
      Decompose(f, &mantissa[t][k], &e);
      q += e;
    }
    exponent[t] = q;
    if (!live[t]) continue;
    if (!any || q < base) base = q;
    any = true;
  }
  if (!any) return 0;
  Accumulator acc{};
  for (int t = 0; t < n; ++t) {
    if (!live[t]) continue;
    const u128 ab = static_cast<u128>(mantissa[t][0]) * mantissa[t][1];
    const u128 lo = static_cast<u128>(static_cast<u64>(ab)) * mantissa[t][2];
    const u128 hi = static_cast<u128>(static_cast<u64>(ab >> 64)) * mantissa[t][2] + (lo >> 64);
    const u64 value[3] = {static_cast<u64>(lo), static_cast<u64>(hi), static_cast<u64>(hi >> 64)};
    AddShifted(acc, value, exponent[t] - base, negative[t]);
  }
  if (acc[kLimbs - 1] >> 63) return -1;
  for (u64 limb : acc) {
    if (limb != 0) return 1;
  }
  return 0;
}

}  // namespace bvkit::internal
