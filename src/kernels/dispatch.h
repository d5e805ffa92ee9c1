// Calling a chosen target's entry in a HWY_EXPORT table: BVKIT_DISPATCH, the
// one wrapper around Highway's dispatch that every kernel family uses.
//
// HWY_DYNAMIC_DISPATCH always calls the best target; tests and per-ISA
// benchmarks need any compiled one. The table index of a target is the
// position of its bit in Highway's ChosenTarget mask format, which this file
// computes with the same macro in every translation unit that dispatches.
//
// The convention of a family x (Highway's skeleton): x.h is the plain API (no
// vector types); x-inl.h holds the per-target code, with one XImpl per entry
// that takes the plain arguments and itself chooses the input precision; x.cc
// sets HWY_TARGET_INCLUDE, includes foreach_target.h and x-inl.h, and under
// HWY_ONCE exports each XImpl and defines the public function as one
// BVKIT_DISPATCH(XImpl, target) call. The k-DOP pass compiles its two
// precisions as two files (kdop_kernels_f32.cc, _f64.cc) instead, so there
// ComputeKdopRaw chooses the precision and each file's entry has one
// (kdop_entry-inl.h). The compiled targets are listed in target_list.h.
#pragma once

#include <cstdint>

#include "hwy/highway.h"
#include "hwy/targets.h"

namespace bvkit::kernels {

/// The dispatch-table index of a single target bit compiled in this TU.
inline size_t TableIndex(int64_t target) {
  return hwy::Num0BitsBelowLS1Bit_Nonzero64(static_cast<uint64_t>(HWY_CHOSEN_TARGET_SHIFT(target)));
}

}  // namespace bvkit::kernels

#if HWY_IDE || ((HWY_TARGETS & (HWY_TARGETS - 1)) == 0)
#define BVKIT_DISPATCH(FUNC, target) HWY_STATIC_DISPATCH(FUNC)
#else
#define BVKIT_DISPATCH(FUNC, target)                                                       \
  (*(HWY_DISPATCH_TABLE(                                                                   \
      FUNC)[(target) == HWY_EMU128 || (target) == HWY_SCALAR ? HWY_MAX_DYNAMIC_TARGETS + 1 \
                                                             : ::bvkit::kernels::TableIndex(target)]))
#endif
