// Plain loops as a user writes them, built with every compiler flag that
// helps (bench/CMakeLists.txt: -O3 -march=native -ffast-math
// -mprefer-vector-width=512). With -ffast-math GCC turns std::min/std::max
// reductions into vminps/vmaxps on zmm registers; without it, it does not.
#include "best_compiler_loops.h"

#include <algorithm>
#include <limits>

namespace bvkit_bench {

void BestCompilerAabb(const float* xyz, size_t n, float out[6]) {
  float lx = std::numeric_limits<float>::infinity(), ly = lx, lz = lx;
  float hx = -lx, hy = -lx, hz = -lx;
  for (size_t i = 0; i < n; ++i) {
    const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    lx = std::min(lx, x), ly = std::min(ly, y), lz = std::min(lz, z);
    hx = std::max(hx, x), hy = std::max(hy, y), hz = std::max(hz, z);
  }
  out[0] = lx, out[1] = ly, out[2] = lz, out[3] = hx, out[4] = hy, out[5] = hz;
}

void BestCompilerKdop26(const float* xyz, size_t n, float lo[13], float hi[13]) {
  float l[13], h[13];
  for (int j = 0; j < 13; ++j) {
    l[j] = std::numeric_limits<float>::infinity();
    h[j] = -std::numeric_limits<float>::infinity();
  }
  for (size_t i = 0; i < n; ++i) {
    const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    const float p[13] = {x, y, z, x + y + z, x + y - z, x - y + z, x - y - z, x + y, x - y, x + z, x - z, y + z, y - z};
    for (int j = 0; j < 13; ++j) {
      l[j] = std::min(l[j], p[j]);
      h[j] = std::max(h[j], p[j]);
    }
  }
  for (int j = 0; j < 13; ++j) lo[j] = l[j], hi[j] = h[j];
}

}  // namespace bvkit_bench
