// The streaming-read floor for bvkit_bench: the sum of a buffer, one Highway
// implementation per SIMD target, chosen by name at run time.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace bvkit_bench {

/// SIMD targets compiled into stream_kernels.cc and supported by this CPU, by
/// bvkit's names ("sse4", "avx2", "avx512", others as Highway names them).
std::vector<std::string> StreamTargets();

using SumF32 = float (*)(const float* p, size_t n);
using SumF64 = double (*)(const double* p, size_t n);

/// The named target's sum of p[0..n) (eight accumulators, unaligned loads,
/// scalar tail); nullptr for a name not in StreamTargets().
SumF32 StreamSumF32(const std::string& target);
SumF64 StreamSumF64(const std::string& target);

}  // namespace bvkit_bench
