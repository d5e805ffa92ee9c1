#include "core/engine.h"

#include <algorithm>

#include "base/sphere_growth.h"
#include "core/kdop_merge.h"
#include "core/validate.h"
#include "kernels/kdop_kernels.h"
#include "parallel/chunks.h"
#include "parallel/run_chunks.h"
#include "reference/reference.h"

namespace bvkit::internal {
namespace {

// Sizes below which one thread wins, per pass, from bench/ (threads_* rows,
// docs/performance.md): waking oneTBB's workers costs tens of microseconds on
// this kind of VM, so only passes of at least ~100 us go parallel.
constexpr size_t kSerialBelowKdop = 64 * 1024;
constexpr size_t kSerialBelowAabb = 256 * 1024;
constexpr size_t kSerialBelowSphere = 128 * 1024;

KdopRaw KdopChunk(const PointsView& v, const NormalSet& normals, bool extremes, const Vec3& origin,
                  const ResolvedTarget& target, bool* maybe_nonfinite) {
  if (target.scalar) return reference::ComputeKdopRaw(v, normals, extremes, origin);
  return kernels::ComputeKdopRaw(v, normals, extremes, target.hwy_target, origin, maybe_nonfinite);
}

template <class Ref, class Raw>
Ref BoundsOf(Raw& raw) {
  Ref ref{raw.min.data(), raw.max.data()};
  if (!raw.argmin.empty()) ref.argmin = raw.argmin.data(), ref.argmax = raw.argmax.data();
  return ref;
}

/// Folds chunk `part` (whose positions start at `offset`) into `acc`, by the
/// merge KdopPartial uses (ties to the lower position).
void MergeRaw(KdopRaw& acc, KdopRaw& part, size_t offset) {
  acc.box.Merge(part.box);
  for (const LaneBoxes& boxes : part.lane_boxes) {
    acc.lane_boxes.push_back(boxes);
    acc.lane_boxes.back().begin += offset;
  }
  for (size_t& k : part.argmin) k += offset;
  for (size_t& k : part.argmax) k += offset;
  MergeBounds(BoundsOf<BoundsRef>(acc), BoundsOf<ConstBoundsRef>(part), acc.min.size());
}

/// Redoes the pass wide when its projections could have overflowed the
/// input precision (NeedsWidePass): float32 in double, float64 in double on
/// points scaled by 2^-8.
KdopRaw WideIfNeeded(KdopRaw raw, const PointsView& points, const NormalSet& normals, bool extremes,
                     const Vec3& origin) {
  if (!NeedsWidePass(raw.box, points.type)) return raw;
  KdopRaw wide =
      reference::ComputeKdopRawWide(points, normals, extremes, origin, points.type == ScalarType::kFloat64 ? 8 : 0);
  wide.exact_box = raw.box;
  return wide;
}

/// Whether `boxes` cover [0, n) in order, part c starting at c * chunk_size
/// when chunk_size is not 0.
bool BoxesCover(const std::vector<LaneBoxes>& boxes, size_t n, size_t chunk_size) {
  size_t at = 0;
  for (size_t c = 0; c < boxes.size(); ++c) {
    if (boxes[c].begin != at || (chunk_size != 0 && at != c * chunk_size)) return false;
    at += boxes[c].points;
  }
  return !boxes.empty() && at == n;
}

}  // namespace

KdopRaw KdopPass(const PointsView& points, const NormalSet& normals, bool extremes, const Exec& exec) {
  return KdopPassAt(points, normals, extremes, PointAt(points, 0), exec);
}

KdopRaw KdopPassAt(const PointsView& points, const NormalSet& normals, bool extremes, const Vec3& origin,
                   const Exec& exec) {
  return WideIfNeeded(KdopPassNarrow(points, normals, extremes, origin, exec), points, normals, extremes, origin);
}

KdopRaw KdopPassNarrow(const PointsView& points, const NormalSet& normals, bool extremes, const Vec3& origin,
                       const Exec& exec) {
  const size_t n = points.size();
  const ChunkPlan plan = PlanChunks(n, exec.threads, kSerialBelowKdop);
  if (plan.chunks == 1) {  // no per-chunk bookkeeping: small objects of a batch come here
    bool flag = false;
    KdopRaw raw = KdopChunk(points, normals, extremes, origin, exec.target, &flag);
    if (flag) ValidateFinite(points);
    return raw;
  }
  std::vector<KdopRaw> parts(plan.chunks);
  std::vector<char> flags(plan.chunks, 0);
  RunChunks(plan, n, [&](size_t c, size_t begin, size_t end) {
    bool flag = false;
    parts[c] = KdopChunk(SubView(points, begin, end), normals, extremes, origin, exec.target, &flag);
    flags[c] = flag;
  });
  if (std::find(flags.begin(), flags.end(), 1) != flags.end()) ValidateFinite(points);
  KdopRaw raw = std::move(parts[0]);
  for (size_t c = 1; c < plan.chunks; ++c) MergeRaw(raw, parts[c], c * plan.chunk_size);
  return raw;
}

Aabb AabbPass(const PointsView& points, const Exec& exec) {
  const size_t n = points.size();
  const ChunkPlan plan = PlanChunks(n, exec.threads, kSerialBelowAabb);
  std::vector<Aabb> parts(plan.chunks);
  std::vector<char> flags(plan.chunks, 0);
  RunChunks(plan, n, [&](size_t c, size_t begin, size_t end) {
    const PointsView sub = SubView(points, begin, end);
    bool flag = false;
    parts[c] =
        exec.target.scalar ? reference::ComputeAabb(sub) : kernels::ComputeAabb(sub, exec.target.hwy_target, &flag);
    flags[c] = flag;
  });
  if (std::find(flags.begin(), flags.end(), 1) != flags.end()) ValidateFinite(points);
  Aabb box;
  for (const Aabb& part : parts) box.Merge(part);
  // min/max may return either zero when -0 and +0 meet; + 0.0 makes one answer.
  for (int c = 0; c < 3; ++c) box.lo[c] += 0.0, box.hi[c] += 0.0;
  return box;
}

void GrowthPassExec(const PointsView& points, Vec3& center, double& radius, const Exec& exec,
                    const std::vector<LaneBoxes>& boxes) {
  const size_t n = points.size();
  const ChunkPlan plan = PlanChunks(n, exec.threads, kSerialBelowSphere);
  if (plan.chunks <= 1) {
    if (exec.target.scalar) return GrowthPass(points, center, radius);
    if (!BoxesCover(boxes, n, 0)) return kernels::GrowthPass(points, center, radius, exec.target.hwy_target);
    // The parts in order: the same updates as one pass over all points.
    for (const LaneBoxes& part : boxes) {
      kernels::GrowthPass(SubView(points, part.begin, part.begin + part.points), center, radius, exec.target.hwy_target,
                          &part);
    }
    return;
  }
  const bool chunk_boxes = boxes.size() == plan.chunks && BoxesCover(boxes, n, plan.chunk_size);
  const double inside2 = CertainlyInsideSquared(radius);
  const double threshold2 = GrowthCollectSquared(radius);
  std::vector<std::vector<size_t>> outside(plan.chunks);
  const Vec3 c0 = center;
  RunChunks(plan, n, [&](size_t c, size_t begin, size_t end) {
    const PointsView sub = SubView(points, begin, end);
    outside[c] = exec.target.scalar ? kernels::CollectOutsideScalar(sub, c0, threshold2)
                                    : kernels::CollectOutside(sub, c0, threshold2, exec.target.hwy_target,
                                                              chunk_boxes ? &boxes[c] : nullptr);
    for (size_t& k : outside[c]) k += begin;
  });
  double inside2_now = inside2;
  for (const auto& list : outside) {
    for (size_t k : list) {
      const Vec3 p = PointAt(points, k);
      const Vec3 d = p - center;
      if (d.x * d.x + d.y * d.y + d.z * d.z <= inside2_now) continue;
      if (GrowToContain(center, radius, p)) inside2_now = CertainlyInsideSquared(radius);
    }
  }
}

kernels::FarPoints FarPointsPass(const PointsView& points, const Vec3& center, double r, double tolerance, size_t keep,
                                 const Exec& exec, const std::vector<LaneBoxes>& boxes) {
  const size_t n = points.size();
  const ChunkPlan plan = PlanChunks(n, exec.threads, kSerialBelowSphere);
  const auto find = [&](size_t begin, size_t end, const LaneBoxes* part_boxes) {
    const PointsView sub = SubView(points, begin, end);
    kernels::FarPoints found = exec.target.scalar ? kernels::FindFarPointsScalar(sub, center, r, tolerance, keep)
                                                  : kernels::FindFarPoints(sub, center, r, tolerance, keep,
                                                                           exec.target.hwy_target, part_boxes);
    for (size_t& k : found.violators) k += begin;
    return found;
  };
  std::vector<kernels::FarPoints> parts;
  if (plan.chunks <= 1 && !exec.target.scalar && BoxesCover(boxes, n, 0)) {
    for (const LaneBoxes& part : boxes) parts.push_back(find(part.begin, part.begin + part.points, &part));
  } else {
    const bool chunk_boxes = boxes.size() == plan.chunks && BoxesCover(boxes, n, plan.chunk_size);
    parts.resize(plan.chunks);
    RunChunks(plan, n, [&](size_t c, size_t begin, size_t end) {
      parts[c] = find(begin, end, chunk_boxes ? &boxes[c] : nullptr);
    });
  }
  if (parts.size() == 1) return std::move(parts[0]);
  kernels::FarPoints out;
  struct Entry {
    double dist;
    size_t k;
  };
  std::vector<Entry> all;
  for (const auto& part : parts) {
    out.violator_count += part.violator_count;
    out.max_upper_distance = std::max(out.max_upper_distance, part.max_upper_distance);
    for (size_t i = 0; i < part.violators.size(); ++i) all.push_back({part.violator_distances[i], part.violators[i]});
  }
  // The same total order as one pass keeps: farthest first, earlier on ties.
  std::sort(all.begin(), all.end(),
            [](const Entry& a, const Entry& b) { return a.dist > b.dist || (a.dist == b.dist && a.k < b.k); });
  if (all.size() > keep) all.resize(keep);
  for (const auto& e : all) out.violators.push_back(e.k), out.violator_distances.push_back(e.dist);
  return out;
}

}  // namespace bvkit::internal
