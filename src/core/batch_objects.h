// The per-object driver of the batch functions (batch.cc, obb.cc): one
// validation of the whole batch, then every object through the single-object
// passes, in parallel across objects (and inside large ones).
#pragma once

#include <cstddef>
#include <cstdint>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "bvkit/compute.h"
#include "bvkit/errors.h"
#include "bvkit/points.h"
#include "core/engine.h"
#include "core/target_select.h"
#include "core/validate.h"
#include "parallel/chunks.h"
#include "parallel/tsan_handoff.h"

namespace bvkit::internal {

/// The offsets rules of bvkit/batch.h (m + 1 entries, non-decreasing, from
/// within [0, n] to exactly n); throws InputError naming the offending entry.
void ValidateOffsets(const PointsView& points, const int64_t* offsets, size_t m);

// Objects this large also split internally; smaller ones run on one thread.
inline constexpr size_t kSplitObjectsAbove = 64 * 1024;
// Below this many points in total the whole batch stays on the caller's thread.
inline constexpr size_t kSerialBatchBelow = 16 * 1024;

/// Validates once, then calls body(i, object_view, exec) for every non-empty
/// object and empty(i) for the others, in parallel.
template <typename Body, typename Empty>
void ForEachObject(const PointsView& points, const int64_t* offsets, size_t m, const Options& options, Body&& body,
                   Empty&& empty) {
  ValidateOffsets(points, offsets, m);
  if (m == 0) return;
  ValidateStructure(points, options);
  const Exec exec{ResolveTarget(options.target), options.threads};
  const size_t first = static_cast<size_t>(offsets[0]);
  // The scalar path checks finiteness up front (points outside every object
  // do not count); SIMD kernels flag bad objects on the fly.
  if (exec.target.scalar) ValidateFinite(points, first, points.size());
  Exec single = exec;
  single.threads = 1;
  auto one = [&](size_t i) {
    const size_t begin = static_cast<size_t>(offsets[i]), end = static_cast<size_t>(offsets[i + 1]);
    if (begin == end) return empty(i);
    try {
      body(i, SubView(points, begin, end), end - begin > kSplitObjectsAbove ? exec : single);
    } catch (const InputError&) {
      // The object's own view numbers rows from its start: name the row in
      // the caller's numbering instead.
      ValidateFinite(points, begin, end);
      throw;
    }
  };
  const size_t total = points.size() - first;
  if (options.threads == 1 || (options.threads == 0 && total < kSerialBatchBelow)) {
    for (size_t i = 0; i < m; ++i) one(i);
    return;
  }
  TsanHandoff handoff;
  auto loop = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, m), [&](const tbb::blocked_range<size_t>& r) {
      handoff.TaskBegin();
      for (size_t i = r.begin(); i < r.end(); ++i) one(i);
      handoff.TaskEnd();
    });
  };
  handoff.BeforeFork();
  if (options.threads > 1 && options.threads < tbb::this_task_arena::max_concurrency()) {
    tbb::task_arena arena(options.threads);
    arena.execute(loop);
  } else {
    loop();
  }
  handoff.AfterJoin();
}

}  // namespace bvkit::internal
