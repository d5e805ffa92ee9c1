// The public compute functions: validate, pick the implementation, finish.
#include "bvkit/compute.h"

#include "bvkit/errors.h"
#include "core/exact_sphere.h"
#include "core/kdop_raw.h"
#include "core/target_select.h"
#include "core/sphere_growth.h"
#include "core/validate.h"
#include "kernels/kdop_kernels.h"
#include "kernels/sphere_kernels.h"
#include "reference/reference.h"


namespace bvkit {
namespace {

struct MethodName {
  SphereMethod method;
  const char* name;
};
constexpr MethodName kMethods[] = {{SphereMethod::kRitter, "ritter"}, {SphereMethod::kEpos6, "epos6"},
                                   {SphereMethod::kEpos14, "epos14"}, {SphereMethod::kEpos26, "epos26"},
                                   {SphereMethod::kEpos98, "epos98"}, {SphereMethod::kExact, "exact"}};

int EposK(SphereMethod m) {
  switch (m) {
    case SphereMethod::kEpos6: return 6;
    case SphereMethod::kEpos14: return 14;
    case SphereMethod::kEpos26: return 26;
    default: return 98;
  }
}

/// Validates and resolves the target. The scalar path checks finiteness up
/// front; SIMD kernels flag non-finite input themselves (see RawKdop).
internal::ResolvedTarget Prepare(const PointsView& points, const Options& options) {
  internal::ValidateStructure(points, options);
  internal::ResolvedTarget target = internal::ResolveTarget(options.target);
  if (target.scalar) internal::ValidateFinite(points);
  return target;
}

internal::KdopRaw RawKdop(const PointsView& points, const NormalSet& normals, bool extremes,
                          const internal::ResolvedTarget& target) {
  if (target.scalar) return reference::ComputeKdopRaw(points, normals, extremes);
  bool maybe_nonfinite = false;
  internal::KdopRaw raw = kernels::ComputeKdopRaw(points, normals, extremes, target.hwy_target, &maybe_nonfinite);
  if (maybe_nonfinite) internal::ValidateFinite(points);  // throws, naming the row, unless a false alarm
  return raw;
}

}  // namespace

SphereMethod ParseSphereMethod(const std::string& name) {
  for (const auto& m : kMethods) {
    if (name == m.name) return m.method;
  }
  throw InputError("unknown sphere method '" + name + "'; use one of ritter, epos6, epos14, epos26, epos98, exact");
}

const char* SphereMethodName(SphereMethod method) {
  for (const auto& m : kMethods) {
    if (m.method == method) return m.name;
  }
  return "?";
}

Aabb ComputeAabb(const PointsView& points, const Options& options) {
  const internal::ResolvedTarget target = Prepare(points, options);
  if (target.scalar) return reference::ComputeAabb(points);
  bool maybe_nonfinite = false;
  const Aabb box = kernels::ComputeAabb(points, target.hwy_target, &maybe_nonfinite);
  if (maybe_nonfinite) internal::ValidateFinite(points);
  return box;
}

Kdop ComputeKdop(const PointsView& points, const NormalSet& normals, const Options& options) {
  const internal::ResolvedTarget target = Prepare(points, options);
  return internal::FinishKdop(RawKdop(points, normals, false, target), normals, points.type);
}

KdopExtremes ComputeKdopExtremes(const PointsView& points, const NormalSet& normals, const Options& options) {
  const internal::ResolvedTarget target = Prepare(points, options);
  internal::KdopRaw raw = RawKdop(points, normals, true, target);
  KdopExtremes out;
  out.kdop = internal::FinishKdop(raw, normals, points.type);
  for (size_t k : raw.argmin) out.argmin.push_back(points.BufferIndex(k));
  for (size_t k : raw.argmax) out.argmax.push_back(points.BufferIndex(k));
  return out;
}

Sphere ComputeSphere(const PointsView& points, SphereMethod method, const Options& options) {
  if (method == SphereMethod::kExact) return ComputeMinimumSphere(points, options).sphere;
  const internal::ResolvedTarget target = Prepare(points, options);
  if (target.scalar) {
    if (method == SphereMethod::kRitter) return reference::ComputeRitter(points);
    return reference::ComputeEpos(points, EposK(method));
  }
  if (method == SphereMethod::kRitter) {
    const internal::KdopRaw raw = RawKdop(points, NormalSet::Fixed(6), true, target);
    Sphere s = internal::RitterInitialSphere(points, raw);
    kernels::GrowthPass(points, s.center, s.radius, target.hwy_target);
    return s;
  }
  const internal::KdopRaw raw = RawKdop(points, NormalSet::Fixed(EposK(method)), true, target);
  Sphere s = internal::EposInitialSphere(points, raw);
  kernels::GrowthPass(points, s.center, s.radius, target.hwy_target);
  return s;
}

MinimumSphere ComputeMinimumSphere(const PointsView& points, const Options& options) {
  const internal::ResolvedTarget target = Prepare(points, options);
  if (target.scalar) return reference::ComputeMinimumSphere(points);
  // The seed pass flags non-finite input like every kernel.
  bool maybe_nonfinite = false;
  (void)kernels::ComputeAabb(points, target.hwy_target, &maybe_nonfinite);
  if (maybe_nonfinite) internal::ValidateFinite(points);
  return internal::CoreSetMinimumSphere(points, target.hwy_target);
}

}  // namespace bvkit
