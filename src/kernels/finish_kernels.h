// SIMD finishing of many raw k-DOPs at once (core/kdop_finish.cc,
// FinishKdopBatch): the operations of FinishKdopInto, in the same order, on
// one object per lane. Highway's Add/Sub/Mul/Div/Abs are IEEE per lane and
// the project compiles without FMA contraction, so every target gives the
// scalar code's bits.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/kdop_raw.h"

namespace bvkit::kernels {

/// FinishKdopBatch on SIMD target `target` (a HWY_* bit compiled in).
void FinishKdopColumns(const internal::FinishPlan& plan, const internal::KdopRawColumns& raws, double* lo, double* hi,
                       size_t row_stride, int64_t target);

/// internal::FinishTreeRows on SIMD target `target` (a HWY_* bit compiled in).
void FinishTreeRows(const internal::FinishPlan& plan, const double origin[3], const float* raw, size_t width,
                    size_t begin, size_t end, float* lo, float* hi, double* scratch, int64_t target);
void FinishTreeRows(const internal::FinishPlan& plan, const double origin[3], const double* raw, size_t width,
                    size_t begin, size_t end, float* lo, float* hi, double* scratch, int64_t target);

}  // namespace bvkit::kernels
