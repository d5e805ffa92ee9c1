// SIMD k-DOP and AABB passes (Google Highway, one source for every target).
//
// Same contract as the scalar references in reference/reference.h, and the
// same results bit for bit: projections are the same float expressions,
// reductions are exact (min/max), and ties resolve to the earliest point.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "core/kdop_raw.h"

namespace bvkit::kernels {

/// Highway target bits compiled into bvkit and supported by this CPU, in
/// order of preference (best last).
std::vector<int64_t> SupportedTargets();
/// "sse4", "avx2", "avx512", "neon", "sve", ... for a Highway target bit.
const char* TargetName(int64_t target);

/// Raw k-DOP (see internal::KdopRaw) on `target`, relative to `origin` (a
/// point of the set). Sets *maybe_nonfinite when a coordinate may be NaN or
/// infinite (callers then run the exact check).
internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes,
                                 int64_t target, const Vec3& origin, bool* maybe_nonfinite);

/// Block pruning of the fixed-set k-DOP passes (see kdop_kernels-inl.h):
/// 0 adaptive, 1 off (always the plain pass), 2 always (no fallback, also on
/// small or incoherent sets: for tests). Results are the same bits in every
/// mode; only the time differs. Off is the default because adaptive pruning
/// measured slower than the plain pass on every shared mesh (idle machine,
/// randomly interleaved: hand 0.134 vs 0.109 ms, horse 0.042 vs 0.031, bunny
/// 0.045 vs 0.028), even where 25-27 % of the blocks survive.
inline constexpr int kDefaultKdopPruning = 1;
inline std::atomic<int>& PruningModeFlag() {
  static std::atomic<int> mode{kDefaultKdopPruning};
  return mode;
}
inline void SetKdopPruning(int mode) { PruningModeFlag().store(mode, std::memory_order_relaxed); }
inline int PruningMode() { return PruningModeFlag().load(std::memory_order_relaxed); }
/// Blocks that pruned chunks checked and skipped, since the start (for
/// tests and benchmarks; updated once per chunk).
struct PruningCounters {
  std::atomic<uint64_t> checked{0}, skipped{0};
};
inline PruningCounters& PruningStats() {
  static PruningCounters c;
  return c;
}

/// Exact AABB on `target`; sets *maybe_nonfinite like ComputeKdopRaw.
Aabb ComputeAabb(const PointsView& points, int64_t target, bool* maybe_nonfinite);

}  // namespace bvkit::kernels
