// Running a ChunkPlan on oneTBB, capped at the plan's thread count.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "parallel/chunks.h"
#include "parallel/tsan_handoff.h"

namespace bvkit::internal {

/// Calls body(chunk_index, begin, end) for every chunk, in parallel when the
/// plan says so. Bodies write to their own slot; callers merge in chunk order.
template <typename Body>
void RunChunks(const ChunkPlan& plan, size_t n, Body&& body) {
  if (plan.chunks <= 1) {
    body(size_t{0}, size_t{0}, n);
    return;
  }
  TsanHandoff handoff;
  auto loop = [&] {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, plan.chunks, 1),
        [&](const tbb::blocked_range<size_t>& r) {
          handoff.TaskBegin();
          for (size_t c = r.begin(); c < r.end(); ++c) {
            const size_t begin = c * plan.chunk_size, end = std::min(n, begin + plan.chunk_size);
            body(c, begin, end);
          }
          handoff.TaskEnd();
        },
        tbb::simple_partitioner());
  };
  handoff.BeforeFork();
  if (plan.threads >= tbb::this_task_arena::max_concurrency()) {
    loop();
  } else {
    tbb::task_arena arena(plan.threads);
    arena.execute(loop);
  }
  handoff.AfterJoin();
}

}  // namespace bvkit::internal
