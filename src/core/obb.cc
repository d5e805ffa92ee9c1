// The public OBB functions (include/bvkit/obb.h): method names, the method
// dispatch, and the batch.
#include <limits>
#include <string>

#include "base/sphere_growth.h"
#include "bvkit/errors.h"
#include "core/algorithms.h"
#include "core/batch_objects.h"
#include "core/obb_internal.h"

namespace bvkit {
namespace {

struct MethodName {
  ObbMethod method;
  const char* name;
};
constexpr MethodName kMethods[] = {{ObbMethod::kDito14, "dito14"},
                                   {ObbMethod::kDito26, "dito26"},
                                   {ObbMethod::kPca, "pca"},
                                   {ObbMethod::kAabb, "aabb"},
                                   {ObbMethod::kMinimal, "minimal"}};

}  // namespace

ObbMethod ParseObbMethod(const std::string& name) {
  for (const auto& m : kMethods) {
    if (name == m.name) return m.method;
  }
  throw InputError("unknown obb method '" + name + "'; use one of dito14, dito26, pca, aabb, minimal");
}

const char* ObbMethodName(ObbMethod method) {
  for (const auto& m : kMethods) {
    if (m.method == method) return m.name;
  }
  return "?";
}

namespace internal {

Obb BuildObb(const PointsView& points, ObbMethod method, const Exec& exec) {
  switch (method) {
    case ObbMethod::kAabb: return ObbFromAabb(AabbPass(points, exec));
    case ObbMethod::kPca:
    case ObbMethod::kMinimal: {
      const Aabb box = AabbPass(points, exec);  // validates, and scales the covariance
      Vec3 origin;
      for (int c = 0; c < 3; ++c) {
        const double mid = 0.5 * box.lo[c] + 0.5 * box.hi[c];
        origin[c] = points.type == ScalarType::kFloat32 ? double(float(mid)) : mid;
      }
      if (method == ObbMethod::kPca) return FinishObb(points, {PcaFrame(points, origin, box)}, origin, exec);
      std::vector<Vec3> all(points.size());
      for (size_t k = 0; k < points.size(); ++k) all[k] = PointAt(points, k);
      // The axis-aligned box competes as a finished box (its slabs exact, no
      // padding): on flat and collinear sets the search's frame and the axes
      // tie before padding. Not the PCA frame: its sums depend on the order.
      const Obb found = FinishObb(points, MinimalFrames(std::move(all)), origin, exec);
      const Obb axis_aligned = ObbFromAabb(box);
      return axis_aligned.Volume() < found.Volume() ? axis_aligned : found;
    }
    default: {
      const ExtremalPoints ext = FindExtremalPoints(points, method == ObbMethod::kDito14 ? 14 : 26, exec);
      return FinishObb(points, DitoFrames(ext.points), ext.origin, exec, &ext);
    }
  }
}

}  // namespace internal

Obb ComputeObb(const PointsView& points, ObbMethod method, const Options& options) {
  return internal::BuildObb(points, method, internal::Prepare(points, options));
}

void ComputeObbBatch(const PointsView& points, const int64_t* offsets, size_t m, ObbMethod method, double* centers,
                     double* axes, double* half_extents, const Options& options) {
  auto store = [&](size_t i, const Obb& obb) {
    for (int c = 0; c < 3; ++c) {
      centers[3 * i + c] = obb.center[c];
      half_extents[3 * i + c] = obb.half_extents[c];
      for (int r = 0; r < 3; ++r) axes[9 * i + 3 * r + c] = obb.axes[r][c];
    }
  };
  internal::ForEachObject(
      points, offsets, m, options,
      [&](size_t i, const PointsView& obj, const internal::Exec& exec) {
        store(i, internal::BuildObb(obj, method, exec));
      },
      [&](size_t i) { store(i, Obb()); });  // empty: center 0, identity axes, half-extents -1
}

}  // namespace bvkit
