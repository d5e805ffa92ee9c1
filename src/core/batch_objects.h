// The per-object driver of the batch functions (batch.cc, obb.cc): one
// validation of the whole batch, then every object through the single-object
// passes, in parallel across objects (and inside large ones).
#pragma once

#include <algorithm>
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

/// Validates the whole batch once (offsets, structure; finiteness up front
/// for the scalar target) and returns how objects run. Requires m > 0.
inline Exec PrepareBatch(const PointsView& points, const int64_t* offsets, const Options& options) {
  ValidateStructure(points, options);
  const Exec exec{ResolveTarget(options.target), options.threads};
  // The scalar path checks finiteness up front (points outside every object
  // do not count); SIMD kernels flag bad objects on the fly.
  if (exec.target.scalar) ValidateFinite(points, static_cast<size_t>(offsets[0]), points.size());
  return exec;
}

/// Object i through body(i, object_view, exec) (empty(i) when it has no
/// points): one thread unless it is large. An InputError names the row in
/// the caller's numbering.
template <typename Body, typename Empty>
void RunObject(const PointsView& points, const int64_t* offsets, size_t i, const Exec& exec, Body& body, Empty& empty) {
  const size_t begin = static_cast<size_t>(offsets[i]), end = static_cast<size_t>(offsets[i + 1]);
  if (begin == end) return empty(i);
  Exec single = exec;
  single.threads = 1;
  try {
    body(i, SubView(points, begin, end), end - begin > kSplitObjectsAbove ? exec : single);
  } catch (const InputError&) {
    // The object's own view numbers rows from its start: name the row in
    // the caller's numbering instead.
    ValidateFinite(points, begin, end);
    throw;
  }
}

// Points per task of a parallel batch: enough to hide a task's start-up
// (about a microsecond), few enough for work stealing to balance, and small
// enough that a range's scratch rows stay in the L2 cache.
inline constexpr size_t kBatchRangePoints = 8 * 1024;

/// Calls range(i0, i1) for consecutive object ranges covering [0, m): range r
/// holds the objects starting within points [r, r + 1) x kBatchRangePoints of
/// the batch (an object is never split across ranges; a large one splits
/// inside, RunObject), in parallel on oneTBB (work stealing) unless `options` asks for
/// one thread or the batch is small.
template <typename Range>
void ForEachObjectRange(const PointsView& points, const int64_t* offsets, size_t m, const Options& options,
                        Range&& range) {
  const int64_t first = offsets[0];
  const size_t total = points.size() - static_cast<size_t>(first);
  const size_t ranges = std::max<size_t>(1, (total + kBatchRangePoints - 1) / kBatchRangePoints);
  // Range r starts at the first object starting at or after its share of points.
  auto bound = [&](size_t r) -> size_t {
    if (r == 0) return 0;
    if (r >= ranges) return m;
    const int64_t at = first + static_cast<int64_t>(r * kBatchRangePoints);
    return static_cast<size_t>(std::lower_bound(offsets, offsets + m, at) - offsets);
  };
  auto run = [&](size_t r) {
    const size_t i0 = bound(r), i1 = bound(r + 1);
    if (i0 < i1) range(i0, i1);
  };
  if (options.threads == 1 || (options.threads == 0 && total < kSerialBatchBelow) || ranges == 1) {
    for (size_t r = 0; r < ranges; ++r) run(r);
    return;
  }
  TsanHandoff handoff;
  auto loop = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, ranges), [&](const tbb::blocked_range<size_t>& rs) {
      handoff.TaskBegin();
      for (size_t r = rs.begin(); r < rs.end(); ++r) run(r);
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

/// Validates once, then calls body(i, object_view, exec) for every non-empty
/// object and empty(i) for the others, in parallel.
template <typename Body, typename Empty>
void ForEachObject(const PointsView& points, const int64_t* offsets, size_t m, const Options& options, Body&& body,
                   Empty&& empty) {
  ValidateOffsets(points, offsets, m);
  if (m == 0) return;
  const Exec exec = PrepareBatch(points, offsets, options);
  ForEachObjectRange(points, offsets, m, options, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) RunObject(points, offsets, i, exec, body, empty);
  });
}

}  // namespace bvkit::internal
