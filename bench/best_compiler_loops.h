// "The best a compiler makes from plain code": plain scalar loops compiled
// with -O3 -march=native -ffast-math -mprefer-vector-width=512 (see
// bench/CMakeLists.txt). Baselines for bvkit_bench, not bounding volumes with
// a guarantee: no validation, no local origin, no outward rounding.
#pragma once

#include <cstddef>

namespace bvkit_bench {

/// Box of packed float xyz: out = {min x, min y, min z, max x, max y, max z}.
void BestCompilerAabb(const float* xyz, size_t n, float out[6]);

/// 26-DOP of packed float xyz: min and max of the 13 projections x, y, z,
/// x+y+z, x+y-z, x-y+z, x-y-z, x+y, x-y, x+z, x-z, y+z, y-z.
void BestCompilerKdop26(const float* xyz, size_t n, float lo[13], float hi[13]);

}  // namespace bvkit_bench
