// The batch API (include/bvkit/batch.h): one validation, then ranges of
// objects in parallel.
//
// k-DOPs and boxes on a SIMD target go through the batch kernel
// (kernels/batch_kernels.h): one dispatched call per piece of a range of
// objects gives every object's raw k-DOP in columns, equal to the
// single-object pass's, and the piece is finished at once by
// FinishKdopBatch, bit for bit the single call's FinishKdopInto (the same
// plan) vectorised across objects. Any object the kernel
// does not vouch for (empty, large, maybe non-finite, needing the wide pass)
// and every other case (scalar target, custom normals, spheres) runs the
// single-object passes themselves, so results and errors are those of a
// single call on the object.
#include "bvkit/batch.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "base/sphere_growth.h"
#include "bvkit/errors.h"
#include "core/algorithms.h"
#include "core/batch_objects.h"
#include "kernels/batch_kernels.h"

namespace bvkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A kernel call's output in columns (internal::KdopRawColumns: direction d
/// of slot j at d * stride + j; slot j holds object slot_object[j]), reused
/// by the thread (no allocation once warm).
struct RangeScratch {
  std::vector<double> min, max, origin;
  std::vector<uint32_t> slot_object;
  std::vector<uint8_t> status;
  std::vector<size_t> others;
  size_t stride = 0;
  void Fit(size_t objects, size_t k) {
    stride = objects;
    if (min.size() < objects * k) min.resize(objects * k), max.resize(objects * k);
    if (origin.size() < 3 * objects) origin.resize(3 * objects);
    if (status.size() < objects) status.resize(objects), slot_object.resize(objects);
  }
};

RangeScratch& ThreadScratch() {
  thread_local RangeScratch scratch;
  return scratch;
}

/// Column entries (objects x directions) per kernel call: a range's objects
/// go through the kernel and the finish in pieces whose columns stay in the
/// L1/L2 cache (a range of 4-point objects would otherwise fill 400 kB).
constexpr size_t kColumnEntries = 4096;

/// Runs the batch kernel for fixed `fixed_k` over ranges of objects, in
/// pieces; calls finish(i0, scratch) once per piece (objects i0 +
/// slot_object[j]), which writes the rows of the slots whose status is
/// kBatchOk (finite, at most kSplitObjectsAbove points) and may set others'
/// status to decline them; then RunObject(body, empty) runs every object
/// left without kBatchOk, in order.
template <typename Finish, typename Body, typename Empty>
void KernelBatch(const PointsView& points, const int64_t* offsets, size_t m, int fixed_k, bool origins,
                 const Options& options, const internal::Exec& exec, Finish&& finish, Body&& body, Empty&& empty) {
  const size_t k = static_cast<size_t>(fixed_k / 2);
  const size_t piece = std::max<size_t>(64, kColumnEntries / k);
  internal::ForEachObjectRange(points, offsets, m, options, [&](size_t r0, size_t r1) {
    RangeScratch& s = ThreadScratch();
    for (size_t i0 = r0; i0 < r1; i0 += piece) {
      const size_t i1 = std::min(r1, i0 + piece);
      s.Fit(i1 - i0, k);
      kernels::BatchKdopRaw(points, offsets, i0, i1, fixed_k, internal::kSplitObjectsAbove, exec.target.hwy_target,
                            s.min.data(), s.max.data(), s.stride, origins ? s.origin.data() : nullptr,
                            s.slot_object.data(), s.status.data());
      finish(i0, s);
      s.others.clear();
      for (size_t j = 0; j < i1 - i0; ++j) {
        if (s.status[j] != kernels::kBatchOk) s.others.push_back(i0 + s.slot_object[j]);
      }
      if (s.others.empty()) continue;
      // A copy: a large object runs in parallel inside, and this thread may
      // run another range (reusing the scratch) while it waits.
      std::vector<size_t> others(s.others);
      std::sort(others.begin(), others.end());  // the first bad object throws, as one by one
      for (size_t i : others) internal::RunObject(points, offsets, i, exec, body, empty);
    }
  });
}

bool UseKernel(const internal::Exec& exec, int fixed_k) {
  return !exec.target.scalar && kernels::BatchKdopSupports(fixed_k);
}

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
      throw InputError("offsets must be non-decreasing: offsets[" + std::to_string(i + 1) +
                       "] = " + std::to_string(offsets[i + 1]) + " < offsets[" + std::to_string(i) +
                       "] = " + std::to_string(offsets[i]));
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
  auto body = [&](size_t i, const PointsView& obj, const internal::Exec& exec) {
    const Aabb box = internal::AabbPass(obj, exec);
    for (int c = 0; c < 3; ++c) lo[3 * i + c] = box.lo[c], hi[3 * i + c] = box.hi[c];
  };
  auto empty = [&](size_t i) {
    for (int c = 0; c < 3; ++c) lo[3 * i + c] = kInf, hi[3 * i + c] = -kInf;
  };
  internal::ValidateOffsets(points, offsets, m);
  if (m == 0) return;
  const internal::Exec exec = internal::PrepareBatch(points, offsets, options);
  if (!UseKernel(exec, 6)) {
    internal::ForEachObjectRange(points, offsets, m, options, [&](size_t i0, size_t i1) {
      for (size_t i = i0; i < i1; ++i) internal::RunObject(points, offsets, i, exec, body, empty);
    });
    return;
  }
  // The 6-DOP's raw bounds are the exact box (axis projections are the
  // coordinates); + 0.0 makes the zeros canonical, as AabbPass does.
  KernelBatch(
      points, offsets, m, 6, false, options, exec,
      [&](size_t i0, const RangeScratch& s) {
        for (size_t j = 0; j < s.stride; ++j) {
          if (s.status[j] != kernels::kBatchOk) continue;
          const size_t i = i0 + s.slot_object[j];
          for (int c = 0; c < 3; ++c) {
            lo[3 * i + c] = s.min[c * s.stride + j] + 0.0, hi[3 * i + c] = s.max[c * s.stride + j] + 0.0;
          }
        }
      },
      body, empty);
}

void ComputeKdopBatch(const PointsView& points, const int64_t* offsets, size_t m, const NormalSet& normals, double* lo,
                      double* hi, const Options& options) {
  const size_t k = normals.size();
  const internal::FinishPlan plan = internal::MakeFinishPlan(normals, points.type);
  auto body = [&](size_t i, const PointsView& obj, const internal::Exec& exec) {
    // The object's own first point is its origin, as in a single call.
    const internal::KdopRaw raw = internal::KdopPass(obj, normals, false, exec);
    if (raw.in_double) {  // the rare wide fallback: its own (double) plan
      internal::FinishKdopInto(raw, normals, points.type, lo + k * i, hi + k * i);
    } else {
      internal::FinishKdopInto(raw, plan, lo + k * i, hi + k * i);
    }
  };
  auto empty = [&](size_t i) {
    for (size_t d = 0; d < k; ++d) lo[k * i + d] = kInf, hi[k * i + d] = -kInf;
  };
  internal::ValidateOffsets(points, offsets, m);
  if (m == 0) return;
  const internal::Exec exec = internal::PrepareBatch(points, offsets, options);
  if (!normals.is_fixed() || !UseKernel(exec, normals.fixed_k())) {
    internal::ForEachObjectRange(points, offsets, m, options, [&](size_t i0, size_t i1) {
      for (size_t i = i0; i < i1; ++i) internal::RunObject(points, offsets, i, exec, body, empty);
    });
    return;
  }
  // Each object's columns are the KdopRaw a single call's pass gives
  // (KdopPass on the object): origin its first point, box its axis bounds
  // (directions 0..2). FinishKdopBatch finishes the range's objects together,
  // bit for bit as FinishKdopInto would one by one.
  KernelBatch(
      points, offsets, m, normals.fixed_k(), true, options, exec,
      [&](size_t i0, RangeScratch& s) {
        const size_t count = s.stride;
        internal::KdopRawColumns raws;
        raws.count = count;
        raws.min = s.min.data();
        raws.max = s.max.data();
        raws.stride = s.stride;
        for (int c = 0; c < 3; ++c) {
          raws.box_lo[c] = s.min.data() + c * s.stride;
          raws.box_hi[c] = s.max.data() + c * s.stride;
          raws.origin[c] = s.origin.data() + c * s.stride;
        }
        // Objects that need the wide pass go to the single-object path, which
        // redoes them wide (NeedsWidePass on the box, as a single call).
        for (size_t j = 0; j < count; ++j) {
          if (s.status[j] != kernels::kBatchOk) continue;
          Aabb box;
          for (int c = 0; c < 3; ++c) box.lo[c] = raws.box_lo[c][j], box.hi[c] = raws.box_hi[c][j];
          if (internal::NeedsWidePass(box, points.type)) s.status[j] = kernels::kBatchSkipped;
        }
        raws.skip = s.status.data();  // kBatchOk == 0: written
        raws.object = s.slot_object.data();
        internal::FinishKdopBatch(plan, raws, lo + k * i0, hi + k * i0, k, exec.target.hwy_target);
      },
      body, empty);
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
