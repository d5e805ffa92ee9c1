// oneTBB tasks over subtrees: the parallelism of the build and the refit.
//
// Every node's work depends on that node alone (or on its finished children),
// so any schedule gives the same bits; the threads only decide who does it.
#pragma once

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>

#include "bvh/bvh_state.h"
#include "parallel/tsan_handoff.h"

namespace bvkit::bvh_internal {

/// Whether work on `n` items goes parallel with Options::threads = threads,
/// `serial_below` the size under which one thread wins (automatic mode only).
inline bool UseThreads(int threads, size_t n, size_t serial_below) {
  if (threads == 1) return false;
  if (threads == 0 && n < serial_below) return false;
  return tbb::this_task_arena::max_concurrency() > 1 || threads > 1;
}

/// Runs f() on at most `threads` threads (0: all).
template <typename F>
void InArena(int threads, F&& f) {
  internal::TsanHandoff handoff;
  handoff.BeforeFork();
  if (threads <= 0 || threads >= tbb::this_task_arena::max_concurrency()) {
    f(handoff);
  } else {
    tbb::task_arena arena(threads);
    arena.execute([&] { f(handoff); });
  }
  handoff.AfterJoin();
}

/// a() and b() as two tasks, annotated for TSan (see parallel/tsan_handoff.h).
template <typename A, typename B>
void Invoke2(internal::TsanHandoff& handoff, A&& a, B&& b) {
  handoff.BeforeFork();
  tbb::parallel_invoke(
      [&] {
        handoff.TaskBegin();
        a();
        handoff.TaskEnd();
      },
      [&] {
        handoff.TaskBegin();
        b();
        handoff.TaskEnd();
      });
  handoff.AfterJoin();
}

/// body(i) for i in [0, n) as tasks of `grain` indices, inside an arena that
/// InArena opened (annotated for TSan, as Invoke2).
template <typename Body>
void ForRangeIn(internal::TsanHandoff& handoff, size_t n, size_t grain, Body&& body) {
  handoff.BeforeFork();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, grain), [&](const tbb::blocked_range<size_t>& r) {
    handoff.TaskBegin();
    for (size_t i = r.begin(); i < r.end(); ++i) body(i);
    handoff.TaskEnd();
  });
  handoff.AfterJoin();
}

/// body(i) for i in [0, n) in blocks of `grain`, in parallel when `parallel`.
template <typename Body>
void ForRange(int threads, bool parallel, size_t n, size_t grain, Body&& body) {
  if (!parallel) {
    for (size_t i = 0; i < n; ++i) body(i);
    return;
  }
  InArena(threads, [&](internal::TsanHandoff& handoff) { ForRangeIn(handoff, n, grain, body); });
}

/// body(c, begin, end) for each chunk c = [begin, end) of [0, n) in chunks of
/// `chunk` items (the last one shorter), in parallel when `parallel`.
template <typename Body>
void ForChunks(int threads, bool parallel, size_t n, size_t chunk, Body&& body) {
  ForRange(threads, parallel, (n + chunk - 1) / chunk, 1,
           [&](size_t c) { body(c, c * chunk, std::min(n, (c + 1) * chunk)); });
}

/// Subtrees of at most this many nodes run serially inside one task.
inline constexpr size_t kSerialSubtreeNodes = 2048;

template <typename Body>
void BottomUpFrom(const Bvh::State& s, size_t i, size_t end, bool parallel, internal::TsanHandoff& handoff,
                  Body& body) {
  if (!parallel || end - i <= kSerialSubtreeNodes) {
    for (size_t j = end; j-- > i;) body(j);
    return;
  }
  const size_t right = s.nodes[i].right;
  Invoke2(
      handoff, [&] { BottomUpFrom(s, i + 1, right, true, handoff, body); },
      [&] { BottomUpFrom(s, right, end, true, handoff, body); });
  body(i);
}

template <typename Body>
void ForEachNodeBottomUp(const Bvh::State& state, int threads, Body&& body) {
  const size_t n = state.nodes.size();
  const bool parallel = UseThreads(threads, n, 8 * kSerialSubtreeNodes);
  if (!parallel) {
    for (size_t j = n; j-- > 0;) body(j);
    return;
  }
  InArena(threads, [&](internal::TsanHandoff& handoff) { BottomUpFrom(state, 0, n, true, handoff, body); });
}

}  // namespace bvkit::bvh_internal
