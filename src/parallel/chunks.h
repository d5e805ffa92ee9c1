// Splitting one view into chunks for oneTBB, and the serial threshold.
//
// Chunks of a view share its local origin and report sequence positions
// relative to the chunk; every merge below is exact (min, max, earliest
// position), so the result is the same for any number of chunks or threads.
#pragma once

#include <cstddef>

#include "bvkit/points.h"

namespace bvkit::internal {

/// The sub-view of sequence positions [begin, end).
inline PointsView SubView(const PointsView& v, size_t begin, size_t end) {
  PointsView s = v;
  if (v.indexed()) {
    const size_t width = v.index_type == IndexType::kUint32 ? 4 : 8;
    s.indices = static_cast<const char*>(v.indices) + begin * width;
    s.index_count = end - begin;
  } else {
    for (int c = 0; c < 3; ++c)
      s.base[c] = static_cast<const char*>(v.base[c]) + static_cast<ptrdiff_t>(begin) * v.stride;
    s.count = end - begin;
  }
  return s;
}

/// How a call is split: `chunks` pieces of `chunk_size` positions (the last
/// shorter), run on at most `threads` threads. chunks == 1 means serial.
struct ChunkPlan {
  size_t chunks = 1, chunk_size = 0;
  int threads = 1;
};

/// Work per point differs by algorithm; `serial_below` is the size under which
/// one thread wins (docs/parallel.md, from bench/). threads == 0 is
/// automatic (serial below the threshold, else every core); 1 is serial; N > 1
/// caps the threads and splits any view of at least 2 * kMinChunk points.
ChunkPlan PlanChunks(size_t n, int threads, size_t serial_below);

inline constexpr size_t kMinChunk = 256;

}  // namespace bvkit::internal
