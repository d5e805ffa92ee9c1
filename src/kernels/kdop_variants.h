// The per-precision k-DOP entries: kdop_kernels_f32.cc and kdop_kernels_f64.cc
// each compile kdop_entry-inl.h for one point type; ComputeKdopRaw
// (kdop_kernels.cc) picks one, the only place the k-DOP switches precision.
#pragma once

#include <cstdint>

#include "base/kdop_raw.h"
#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "bvkit/vec3.h"

namespace bvkit::kernels {

/// ComputeKdopRaw for points of type T (float, double) on `target`, into *raw.
template <typename T>
void KdopRawDispatch(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3& origin, int64_t target,
                     internal::KdopRaw* raw, bool* bad);
template <>
void KdopRawDispatch<float>(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3& origin,
                            int64_t target, internal::KdopRaw* raw, bool* bad);
template <>
void KdopRawDispatch<double>(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3& origin,
                             int64_t target, internal::KdopRaw* raw, bool* bad);

}  // namespace bvkit::kernels
