// The batch API (include/bvkit/batch.h): one validation, then objects in
// parallel, each through the same single-object passes.
#include "bvkit/batch.h"

#include <limits>
#include <string>

#include "bvkit/errors.h"
#include "core/algorithms.h"
#include "core/batch_objects.h"

namespace bvkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

namespace internal {

void ValidateOffsets(const PointsView& points, const int64_t* offsets, size_t m) {
  if (offsets == nullptr) throw InputError("offsets is null");
  const int64_t n = static_cast<int64_t>(points.size());
  if (offsets[0] < 0 || offsets[0] > n) {
    throw InputError("offsets[0] = " + std::to_string(offsets[0]) + " is out of range for " + std::to_string(n) +
                     " points");
  }
  for (size_t i = 0; i < m; ++i) {
    if (offsets[i + 1] < offsets[i]) {
      throw InputError("offsets must be non-decreasing: offsets[" + std::to_string(i + 1) + "] = " +
                       std::to_string(offsets[i + 1]) + " < offsets[" + std::to_string(i) + "] = " +
                       std::to_string(offsets[i]));
    }
  }
  if (offsets[m] != n) {
    throw InputError("offsets must end at the number of points (" + std::to_string(n) + "), got offsets[" +
                     std::to_string(m) + "] = " + std::to_string(offsets[m]));
  }
}

}  // namespace internal

void ComputeAabbBatch(const PointsView& points, const int64_t* offsets, size_t m, double* lo, double* hi,
                      const Options& options) {
  internal::ForEachObject(
      points, offsets, m, options,
      [&](size_t i, const PointsView& obj, const internal::Exec& exec) {
        const Aabb box = internal::AabbPass(obj, exec);
        for (int c = 0; c < 3; ++c) lo[3 * i + c] = box.lo[c], hi[3 * i + c] = box.hi[c];
      },
      [&](size_t i) {
        for (int c = 0; c < 3; ++c) lo[3 * i + c] = kInf, hi[3 * i + c] = -kInf;
      });
}

void ComputeKdopBatch(const PointsView& points, const int64_t* offsets, size_t m, const NormalSet& normals,
                      double* lo, double* hi, const Options& options) {
  const size_t k = normals.size();
  const internal::FinishPlan plan = internal::MakeFinishPlan(normals, points.type);
  internal::ForEachObject(
      points, offsets, m, options,
      [&](size_t i, const PointsView& obj, const internal::Exec& exec) {
        // The object's own first point is its origin, as in a single call.
        const internal::KdopRaw raw = internal::KdopPass(obj, normals, false, exec);
        if (raw.in_double) {  // the rare wide fallback: its own (double) plan
          internal::FinishKdopInto(raw, normals, points.type, lo + k * i, hi + k * i);
        } else {
          internal::FinishKdopInto(raw, plan, lo + k * i, hi + k * i);
        }
      },
      [&](size_t i) {
        for (size_t d = 0; d < k; ++d) lo[k * i + d] = kInf, hi[k * i + d] = -kInf;
      });
}

void ComputeSphereBatch(const PointsView& points, const int64_t* offsets, size_t m, SphereMethod method,
                        double* centers, double* radii, const Options& options) {
  internal::ForEachObject(
      points, offsets, m, options,
      [&](size_t i, const PointsView& obj, const internal::Exec& exec) {
        const Sphere s = internal::BuildSphere(obj, method, exec);
        for (int c = 0; c < 3; ++c) centers[3 * i + c] = s.center[c];
        radii[i] = s.radius;
      },
      [&](size_t i) {
        for (int c = 0; c < 3; ++c) centers[3 * i + c] = 0.0;
        radii[i] = -1.0;
      });
}

}  // namespace bvkit
