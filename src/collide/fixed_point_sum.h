// The exact sign of a sum of signed products of doubles, in a wide
// two's-complement fixed-point accumulator: the last resort of the
// orientation predicates, for inputs whose magnitudes span so widely that an
// expansion's error terms would underflow (or its products overflow).
#pragma once

namespace bvkit::internal {

/// One term: factor[0] * factor[1] * factor[2], negated when `negative`.
struct ProductTerm {
  double factor[3];
  bool negative;
};

/// Sign of the exact sum of n terms (n <= 64) of finite doubles. Every double
/// is m 2^q with an integer m < 2^53 and q >= -1126, so each product is an
/// integer below 2^159 shifted by at most 6,300 bits: the accumulator holds
/// them all. Slow (microseconds); only the rare extreme-range calls come here.
int FixedPointSumSign(const ProductTerm* terms, int n);

}  // namespace bvkit::internal
