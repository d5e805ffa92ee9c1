// The public compute functions: validate, pick target and threads, run the
// passes (core/engine.h), finish.
#include "bvkit/compute.h"

#include "base/kdop_raw.h"
#include "bvkit/errors.h"
#include "core/algorithms.h"
#include "core/engine.h"
#include "core/exact_sphere.h"
#include "core/validate.h"

namespace bvkit {
namespace {

struct MethodName {
  SphereMethod method;
  const char* name;
};
constexpr MethodName kMethods[] = {{SphereMethod::kRitter, "ritter"}, {SphereMethod::kEpos6, "epos6"},
                                   {SphereMethod::kEpos14, "epos14"}, {SphereMethod::kEpos26, "epos26"},
                                   {SphereMethod::kEpos98, "epos98"}, {SphereMethod::kExact, "exact"}};

using internal::Prepare;

int EposK(SphereMethod m) {
  switch (m) {
    case SphereMethod::kEpos6: return 6;
    case SphereMethod::kEpos14: return 14;
    case SphereMethod::kEpos26: return 26;
    default: return 98;
  }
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
  return internal::AabbPass(points, Prepare(points, options));
}

Kdop ComputeKdop(const PointsView& points, const NormalSet& normals, const Options& options) {
  const internal::Exec exec = Prepare(points, options);
  return internal::FinishKdop(internal::KdopPass(points, normals, false, exec), normals, points.type);
}

KdopExtremes ComputeKdopExtremes(const PointsView& points, const NormalSet& normals, const Options& options) {
  const internal::Exec exec = Prepare(points, options);
  const internal::KdopRaw raw = internal::KdopPass(points, normals, true, exec);
  KdopExtremes out;
  out.kdop = internal::FinishKdop(raw, normals, points.type);
  for (size_t k : raw.argmin) out.argmin.push_back(points.BufferIndex(k));
  for (size_t k : raw.argmax) out.argmax.push_back(points.BufferIndex(k));
  return out;
}

namespace internal {

Sphere BuildSphere(const PointsView& points, SphereMethod method, const Exec& exec) {
  if (method == SphereMethod::kExact) return CoreSetMinimumSphere(points, exec).sphere;
  const bool ritter = method == SphereMethod::kRitter;
  const KdopRaw raw = internal::KdopPass(points, NormalSet::FixedRef(ritter ? 6 : EposK(method)), true, exec);
  Sphere s = ritter ? internal::RitterInitialSphere(points, raw) : internal::EposInitialSphere(points, raw);
  internal::GrowthPassExec(points, s.center, s.radius, exec, raw.lane_boxes);
  return s;
}

internal::Exec Prepare(const PointsView& points, const Options& options) {
  ValidateStructure(points, options);
  Exec exec{ResolveTarget(options.target), options.threads};
  if (exec.target.scalar) ValidateFinite(points);
  return exec;
}

}  // namespace internal

Sphere ComputeSphere(const PointsView& points, SphereMethod method, const Options& options) {
  return internal::BuildSphere(points, method, Prepare(points, options));
}

MinimumSphere ComputeMinimumSphere(const PointsView& points, const Options& options) {
  return internal::CoreSetMinimumSphere(points, Prepare(points, options));
}

}  // namespace bvkit
