// The compute functions: every bounding volume bvkit builds.
//
// All take a PointsView (never copied) and Options. Every returned volume
// contains every input point exactly (as real numbers, from the stored
// values): bounds that need arithmetic are rounded outward by a proven error
// bound (docs/guarantees.md). Input is validated: no points, a NaN or infinite
// coordinate (the message names the row), an unknown target or method throw
// bvkit::InputError. Results are deterministic: the same for every target.
#pragma once

#include <string>

#include "bvkit/aabb.h"
#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit {

struct Options {
  /// "" picks the best compiled target; "scalar" is the reference (the paper's Seq).
  std::string target;
  /// 0: automatic; 1: one thread; N: at most N threads.
  int threads = 0;
};

enum class SphereMethod { kRitter, kEpos6, kEpos14, kEpos26, kEpos98, kExact };

/// Parses "ritter", "epos6", "epos14", "epos26", "epos98", "exact"; throws InputError.
SphereMethod ParseSphereMethod(const std::string& name);
const char* SphereMethodName(SphereMethod method);

/// Axis-aligned box. One pass, min/max only: exact. Cost O(n).
[[nodiscard]] Aabb ComputeAabb(const PointsView& points, const Options& options = {});

/// k-DOP over `normals` (NormalSet::Fixed(k) or Custom). One pass; projections
/// in the input precision on coordinates relative to the first point, bounds
/// rounded outward by the error bound. Cost O(n k).
[[nodiscard]] Kdop ComputeKdop(const PointsView& points, const NormalSet& normals, const Options& options = {});

/// As ComputeKdop, also returning the points that realise each bound.
[[nodiscard]] KdopExtremes ComputeKdopExtremes(const PointsView& points, const NormalSet& normals,
                                               const Options& options = {});

/// A bounding sphere. kRitter: Ritter (Graphics Gems 1990); kEposK: Larsson's
/// EPOS-k; both O(n), two passes. kExact: the minimum enclosing sphere (as
/// ComputeMinimumSphere), expected O(n).
[[nodiscard]] Sphere ComputeSphere(const PointsView& points, SphereMethod method, const Options& options = {});

/// The exact minimum enclosing sphere and its support points. A core-set loop
/// seeded by EPOS-26 (usually 1 to 3 passes over the points) around an exact
/// solver for small sets (Welzl's move-to-front with Gaertner's pivoting, in
/// double, in a local frame). Always terminates (bounded rounds, then the
/// solver over all points); correct on duplicates, collinear, coplanar and
/// co-spherical input. The radius is the true one rounded outward so that
/// every point is contained exactly. Expected O(n).
[[nodiscard]] MinimumSphere ComputeMinimumSphere(const PointsView& points, const Options& options = {});

}  // namespace bvkit
