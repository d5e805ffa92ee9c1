// The batch API (include/bvkit/batch.h): one validation, then objects in
// parallel, each through the same single-object passes.
#include "bvkit/batch.h"

#include <limits>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "bvkit/errors.h"
#include "core/algorithms.h"
#include "core/validate.h"
#include "parallel/chunks.h"

namespace bvkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Objects this large also split internally; smaller ones run on one thread.
constexpr size_t kSplitObjectsAbove = 64 * 1024;
// Below this many points in total the whole batch stays on the caller's thread.
constexpr size_t kSerialBatchBelow = 16 * 1024;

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

/// Validates once, then calls body(i, object_view, exec) for every non-empty
/// object and empty(i) for the others, in parallel.
template <typename Body, typename Empty>
void ForEachObject(const PointsView& points, const int64_t* offsets, size_t m, const Options& options, Body&& body,
                   Empty&& empty) {
  ValidateOffsets(points, offsets, m);
  if (m == 0) return;
  internal::ValidateStructure(points, options);
  const internal::Exec exec{internal::ResolveTarget(options.target), options.threads};
  const size_t first = static_cast<size_t>(offsets[0]);
  // The scalar path checks finiteness up front (points outside every object
  // do not count); SIMD kernels flag bad objects on the fly.
  if (exec.target.scalar) internal::ValidateFinite(points, first, points.size());
  internal::Exec single = exec;
  single.threads = 1;
  auto one = [&](size_t i) {
    const size_t begin = static_cast<size_t>(offsets[i]), end = static_cast<size_t>(offsets[i + 1]);
    if (begin == end) return empty(i);
    try {
      body(i, internal::SubView(points, begin, end), end - begin > kSplitObjectsAbove ? exec : single);
    } catch (const InputError&) {
      // The object's own view numbers rows from its start: name the row in
      // the caller's numbering instead.
      internal::ValidateFinite(points, begin, end);
      throw;
    }
  };
  const size_t total = points.size() - first;
  if (options.threads == 1 || (options.threads == 0 && total < kSerialBatchBelow)) {
    for (size_t i = 0; i < m; ++i) one(i);
    return;
  }
  auto loop = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, m), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i < r.end(); ++i) one(i);
    });
  };
  if (options.threads > 1 && options.threads < tbb::this_task_arena::max_concurrency()) {
    tbb::task_arena arena(options.threads);
    arena.execute(loop);
  } else {
    loop();
  }
}

}  // namespace

void ComputeAabbBatch(const PointsView& points, const int64_t* offsets, size_t m, double* lo, double* hi,
                      const Options& options) {
  ForEachObject(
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
  ForEachObject(
      points, offsets, m, options,
      [&](size_t i, const PointsView& obj, const internal::Exec& exec) {
        // The object's own first point is its origin, as in a single call.
        const internal::KdopRaw raw = internal::KdopPass(obj, normals, false, exec);
        internal::FinishKdopInto(raw, normals, points.type, lo + k * i, hi + k * i);
      },
      [&](size_t i) {
        for (size_t d = 0; d < k; ++d) lo[k * i + d] = kInf, hi[k * i + d] = -kInf;
      });
}

void ComputeSphereBatch(const PointsView& points, const int64_t* offsets, size_t m, SphereMethod method,
                        double* centers, double* radii, const Options& options) {
  ForEachObject(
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
