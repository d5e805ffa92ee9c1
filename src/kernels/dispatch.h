// Calling a chosen target's entry in a HWY_EXPORT table.
//
// HWY_DYNAMIC_DISPATCH always calls the best target; tests and per-ISA
// benchmarks need any compiled one. The table index of a target is the
// position of its bit in Highway's ChosenTarget mask format, which this file
// computes with the same macro in every translation unit that dispatches.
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
#define BVKIT_DISPATCH(FUNC, target)                                                                \
  (*(HWY_DISPATCH_TABLE(FUNC)[(target) == HWY_EMU128 || (target) == HWY_SCALAR                       \
                                  ? HWY_MAX_DYNAMIC_TARGETS + 1                                       \
                                  : ::bvkit::kernels::TableIndex(target)]))
#endif
