// DiTO's order-free extremal points, and the final pass along the frames'
// axes, on the block kernels of kernels/obb_kernels.h.
//
// The passes measure from an origin that is a function of the point set (0,
// or its box centre), which makes every projection a function of its point
// alone: the extreme values, and the set of rows attaining each one, are then
// the same for any order. Pass 1 (the fixed k-DOP, values only, plus the
// exact box of every block of consecutive points) gives the extreme values;
// the attainment scan then visits only the blocks whose box can reach one and
// takes, per bound, the lexicographically smallest point attaining it (-0
// before +0): a function of the set. The final pass along the frames' axes
// starts from the extremal points' projections (attained values) and visits
// only the blocks whose projected box reaches beyond them. Every step is
// exact, so the result is the same for every target, thread count and order.
//
// Coordinates so large that projections could overflow (NeedsWidePass) take
// a slow path: each bound settled over all points in long double, and the
// engine's custom-normal pass (wide) for the final pass.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "base/sphere_growth.h"
#include "core/obb_internal.h"
#include "core/validate.h"
#include "kernels/obb_kernels.h"
#include "parallel/chunks.h"
#include "parallel/run_chunks.h"

namespace bvkit::internal {
namespace {

// Sizes below which one thread wins: the engine's k-DOP threshold.
constexpr size_t kSerialBelow = 64 * 1024;

int64_t KernelTarget(const Exec& exec) { return exec.target.scalar ? 0 : exec.target.hwy_target; }

/// For the wide case (coordinates near the float or double maximum), bound j
/// settled over all points: the extreme of Dot(e, p - o) in long double (a
/// function of the point alone), the lexicographically smallest on ties.
Vec3 SettleOverAll(const PointsView& points, const Vec3& e, bool is_min, const Vec3& origin) {
  long double best_value = 0;
  Vec3 best;
  for (size_t k = 0; k < points.size(); ++k) {
    const Vec3 p = PointAt(points, k);
    long double f = 0;
    for (int c = 0; c < 3; ++c) f += static_cast<long double>(e[c]) * (static_cast<long double>(p[c]) - origin[c]);
    if (is_min) f = -f;
    if (k == 0 || f > best_value || (f == best_value && kernels::ObbLexLess(p, best))) best_value = f, best = p;
  }
  return best;
}

}  // namespace

Vec3 CanonicalOrigin(const Aabb& box, ScalarType type) {
  double extent = 0.0, offset = 0.0;
  for (int c = 0; c < 3; ++c) {
    extent = std::max(extent, box.hi[c] - box.lo[c]);
    offset = std::max({offset, std::fabs(box.lo[c]), std::fabs(box.hi[c])});
  }
  if (!(offset > 16 * extent)) return Vec3();  // also when extent overflowed to inf
  Vec3 o;
  for (int c = 0; c < 3; ++c) {
    const double mid = 0.5 * box.lo[c] + 0.5 * box.hi[c];  // inside the box, no overflow
    o[c] = type == ScalarType::kFloat32 ? static_cast<double>(static_cast<float>(mid)) : mid;
  }
  return o;
}

ExtremalPoints FindExtremalPoints(const PointsView& points, int k, const Exec& exec) {
  const NormalSet& normals = NormalSet::FixedRef(k);
  const size_t m = normals.size(), n = points.size();
  const int64_t target = KernelTarget(exec);
  ExtremalPoints out;
  out.plan = PlanChunks(n, exec.threads, kSerialBelow);
  out.blocks.resize(out.plan.chunks);
  auto pass1 = [&](const Vec3& origin) {
    std::vector<KdopRaw> parts(out.plan.chunks);
    std::vector<char> flags(out.plan.chunks, 0);
    RunChunks(out.plan, n, [&](size_t c, size_t begin, size_t end) {
      bool flag = false;
      kernels::ObbKdopBlocks(SubView(points, begin, end), k, origin, target, &parts[c], &out.blocks[c], &flag);
      flags[c] = flag;
    });
    if (std::find(flags.begin(), flags.end(), 1) != flags.end()) ValidateFinite(points);
    KdopRaw raw = std::move(parts[0]);
    for (size_t c = 1; c < parts.size(); ++c) {
      raw.box.Merge(parts[c].box);
      for (size_t d = 0; d < m; ++d) {
        raw.min[d] = std::min(raw.min[d], parts[c].min[d]);
        raw.max[d] = std::max(raw.max[d], parts[c].max[d]);
      }
    }
    // min/max may return either zero when -0 and +0 meet; + 0.0 makes one answer.
    for (size_t d = 0; d < m; ++d) raw.min[d] += 0.0, raw.max[d] += 0.0;
    for (int c = 0; c < 3; ++c) raw.box.lo[c] += 0.0, raw.box.hi[c] += 0.0;
    return raw;
  };
  KdopRaw raw = pass1(Vec3());
  out.box = raw.box;
  out.origin = CanonicalOrigin(out.box, points.type);
  out.points.resize(2 * m);
  if (NeedsWidePass(out.box, points.type)) {
    out.blocks.clear();  // the final pass goes wide too
    for (size_t j = 0; j < 2 * m; ++j) {
      out.points[j] = SettleOverAll(points, normals.eval()[j / 2], j % 2 == 0, out.origin);
    }
    return out;
  }
  if (out.origin != Vec3()) raw = pass1(out.origin);
  std::vector<std::vector<Vec3>> best(out.plan.chunks, std::vector<Vec3>(2 * m));
  std::vector<std::vector<char>> found(out.plan.chunks, std::vector<char>(2 * m));
  RunChunks(out.plan, n, [&](size_t c, size_t begin, size_t end) {
    kernels::ObbAttainers(SubView(points, begin, end), k, raw, out.blocks[c], target, best[c].data(), found[c].data());
  });
  for (size_t j = 0; j < 2 * m; ++j) {
    bool any = false;
    for (size_t c = 0; c < out.plan.chunks; ++c) {
      if (found[c][j] && (!any || kernels::ObbLexLess(best[c][j], out.points[j])))
        out.points[j] = best[c][j], any = true;
    }
    if (!any) throw std::logic_error("bvkit: an OBB extreme was attained by no point");  // cannot happen
  }
  return out;
}

void FinalSlabs(const PointsView& points, const NormalSet& set, const Vec3& origin, const ExtremalPoints* blocks,
                const Exec& exec, double* lo, double* hi) {
  if (blocks == nullptr || blocks->blocks.empty()) {  // PCA, and the wide case
    FinishKdopInto(KdopPassAt(points, set, false, origin, exec), set, points.type, lo, hi);
    return;
  }
  const ExtremalPoints& ext = *blocks;
  // Axis directions are the exact box; the rest go to the block pass, from
  // the extremal points' projections.
  KdopRaw raw;
  raw.box = ext.box;
  raw.origin = ext.origin;
  raw.min.resize(set.size()), raw.max.resize(set.size());
  std::vector<Vec3> eval;
  std::vector<size_t> slot;
  std::vector<double> seed_lo, seed_hi;
  for (size_t i = 0; i < set.size(); ++i) {
    const Vec3& e = set.eval()[i];
    if (IsAxis(e)) {
      const int c = e.x != 0 ? 0 : e.y != 0 ? 1 : 2;
      const bool neg = e[c] < 0;
      raw.min[i] = neg ? -ext.box.hi[c] : ext.box.lo[c];
      raw.max[i] = neg ? -ext.box.lo[c] : ext.box.hi[c];
      continue;
    }
    double l = 0, h = 0;
    for (size_t j = 0; j < ext.points.size(); ++j) {
      const double f = kernels::ObbProject(points.type, e, ext.origin, ext.points[j]);
      l = j == 0 ? f : std::min(l, f), h = j == 0 ? f : std::max(h, f);
    }
    eval.push_back(e), slot.push_back(i), seed_lo.push_back(l), seed_hi.push_back(h);
  }
  const size_t count = eval.size();
  std::vector<std::vector<double>> plo(ext.plan.chunks, seed_lo), phi(ext.plan.chunks, seed_hi);
  RunChunks(ext.plan, points.size(), [&](size_t c, size_t begin, size_t end) {
    kernels::ObbAxesPass(SubView(points, begin, end), eval.data(), count, ext.origin, ext.blocks[c], KernelTarget(exec),
                         plo[c].data(), phi[c].data());
  });
  for (size_t q = 0; q < count; ++q) {
    double l = plo[0][q], h = phi[0][q];
    for (size_t c = 1; c < ext.plan.chunks; ++c) l = std::min(l, plo[c][q]), h = std::max(h, phi[c][q]);
    raw.min[slot[q]] = l + 0.0, raw.max[slot[q]] = h + 0.0;  // one zero, as above
  }
  FinishKdopInto(raw, set, points.type, lo, hi);
}

}  // namespace bvkit::internal
