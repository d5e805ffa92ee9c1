#include "parallel/chunks.h"

#include <algorithm>
#include <thread>

#include <tbb/info.h>

namespace bvkit::internal {

ChunkPlan PlanChunks(size_t n, int threads, size_t serial_below) {
  ChunkPlan plan;
  plan.chunk_size = n;
  if (threads == 1) return plan;
  const int cores = std::max(1, tbb::info::default_concurrency());
  int use = threads == 0 ? cores : threads;
  if (threads == 0 && n < serial_below) use = 1;
  const size_t max_chunks = n / kMinChunk;
  if (use <= 1 || max_chunks < 2) return plan;
  // A few chunks per thread let work stealing even out uneven cores.
  plan.chunks = std::min<size_t>(max_chunks, static_cast<size_t>(use) * 4);
  plan.chunk_size = (n + plan.chunks - 1) / plan.chunks;
  plan.chunk_size = (plan.chunk_size + 63) / 64 * 64;  // whole vectors for every width
  plan.chunks = (n + plan.chunk_size - 1) / plan.chunk_size;
  plan.threads = use;
  return plan;
}

}  // namespace bvkit::internal
