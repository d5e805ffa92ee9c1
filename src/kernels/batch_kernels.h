// SIMD batch passes: the raw k-DOPs of many objects in one dispatched call.
//
// Each object's raw values equal, as values, the single-object pass's
// (kernels::ComputeKdopRaw with the object's first point as origin): the
// same projection expressions per point, and min/max are exact whatever the
// order (a +-0 difference cannot survive FinishKdopInto, which canonicalises
// zeros and only uses magnitudes of the box). Objects share vectors where
// they are small (one object per lane), so no horizontal reduction and no
// per-object tail is paid for them.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bvkit/points.h"

namespace bvkit::kernels {

/// Per-object status written by BatchKdopRaw.
enum BatchStatus : uint8_t {
  kBatchOk = 0,         ///< min/max rows hold the object's raw values
  kBatchNonFinite = 1,  ///< a coordinate may be NaN or infinite: rows undefined
  kBatchSkipped = 2,    ///< empty, or more than max_points points: rows undefined
};

/// Whether the batch kernels handle this fixed k (6, 14, 18, 26, 98).
bool BatchKdopSupports(int fixed_k);

/// Raw k-DOPs of objects [i0, i1) of a batch (see bvkit/batch.h for offsets)
/// on SIMD `target`, in columns (the layout of internal::KdopRawColumns), one
/// slot per object: slot j holds object i0 + slot_object[j] (a permutation of
/// 0..i1-i0-1: objects that share vectors come last, sorted by size, so that
/// a vector's lanes are consecutive slots), its value of direction d (k/2
/// directions, axes first, so directions 0..2 are the box) at
/// min[d * stride + j] / max[d * stride + j], its first point (the origin of
/// its pass, widened to double) at origin[c * stride + j] unless origin is
/// null, and status[j]. stride >= i1 - i0. Objects with more than max_points
/// points are skipped (status kBatchSkipped). Offsets must be valid.
void BatchKdopRaw(const PointsView& points, const int64_t* offsets, size_t i0, size_t i1, int fixed_k,
                  size_t max_points, int64_t target, double* min, double* max, size_t stride, double* origin,
                  uint32_t* slot_object, uint8_t* status);

}  // namespace bvkit::kernels
