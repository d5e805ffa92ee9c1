// The per-precision k-DOP entry points (kdop_kernels_f32.cc, _f64.cc).
#pragma once

#include <cstdint>

#include "core/kdop_raw.h"

namespace bvkit::kernels {

void KdopRawDispatch_f32(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3& origin,
                         int64_t target, internal::KdopRaw* raw, bool* bad);
void KdopRawDispatch_f64(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3& origin,
                         int64_t target, internal::KdopRaw* raw, bool* bad);

}  // namespace bvkit::kernels
