// The scalar reference algorithms: the paper's "Seq" and the oracle for every
// fast path. Plain loops, compiled without auto-vectorisation.
#pragma once

#include "base/kdop_raw.h"
#include "bvkit/aabb.h"
#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit::reference {

/// Exact box: min/max of every coordinate.
Aabb ComputeAabb(const PointsView& points);

/// Raw k-DOP extents (see KdopRaw) with the {0, +-1, +-2} shortcut for
/// integer normals; with `want_extremes`, the first point attaining each bound.
internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes);
/// The same with an explicit local origin (a point of the set, so exact in the
/// input precision): chunks of one view share the view's origin, which makes
/// their raw results merge into exactly the whole view's.
internal::KdopRaw ComputeKdopRaw(const PointsView& points, const NormalSet& normals, bool want_extremes,
                                 const Vec3& origin);

/// The raw k-DOP evaluated in double on the points scaled by 2^-scale_exp
/// (exact but for subnormals): the fallback when projections could overflow
/// the input precision (coordinates near the float or double maximum). Same
/// for every target, so results stay identical.
internal::KdopRaw ComputeKdopRawWide(const PointsView& points, const NormalSet& normals, bool want_extremes,
                                     const Vec3& origin, int scale_exp);

/// Ritter's sphere, Graphics Gems (1990) variant.
Sphere ComputeRitter(const PointsView& points);

/// Larsson's EPOS-k, k in {6, 14, 26, 98}.
Sphere ComputeEpos(const PointsView& points, int k);

/// Exact minimum enclosing sphere of all points.
MinimumSphere ComputeMinimumSphere(const PointsView& points);

}  // namespace bvkit::reference
