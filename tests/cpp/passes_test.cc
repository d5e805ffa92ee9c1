// The per-chunk passes (core/passes.h, behind bvkit.dask): chunk results,
// merged the way bvkit.dask merges them, give the in-memory volumes bit for
// bit, for every chunk size, on adversarial and random sets, float32 and
// float64. The Python tests (tests/python/test_dask.py) check the same end to
// end through Dask; this pins the C++ primitives themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "bvkit/bvkit.h"
#include "core/exact_sphere.h"
#include "core/passes.h"
#include "core/target_select.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

using internal::KdopRaw;

struct Chunked {
  PointsView all;
  std::vector<std::pair<size_t, PointsView>> chunks;  // (offset, chunk)
};

Chunked Split(const PointsView& all, size_t rows) {
  Chunked c{all, {}};
  for (size_t begin = 0; begin < all.size(); begin += rows) {
    PointsView v = all;
    const size_t end = std::min(all.size(), begin + rows);
    for (int k = 0; k < 3; ++k) v.base[k] = static_cast<const char*>(all.base[k]) + begin * all.stride;
    v.count = end - begin;
    c.chunks.push_back({begin, v});
  }
  return c;
}

Vec3 At(const PointsView& v, size_t k) { return {v.Coord(k, 0), v.Coord(k, 1), v.Coord(k, 2)}; }

/// Merged raw k-DOP with global extremal positions (ties: lowest position).
KdopRaw MergedRaw(const Chunked& c, const NormalSet& normals, bool extremes, bool wide) {
  const auto target = internal::ResolveTarget("");
  const Vec3 origin = At(c.all, 0);
  KdopRaw acc;
  bool first = true;
  for (const auto& [offset, chunk] : c.chunks) {
    bool flag = false;
    KdopRaw part = wide ? internal::ChunkKdopRawWide(chunk, normals, extremes, origin)
                        : internal::ChunkKdopRaw(chunk, normals, extremes, origin, target, &flag);
    EXPECT_FALSE(flag);
    for (size_t& k : part.argmin) k += offset;
    for (size_t& k : part.argmax) k += offset;
    if (first) {
      acc = part, first = false;
      continue;
    }
    acc.box.Merge(part.box);
    for (size_t d = 0; d < acc.min.size(); ++d) {  // chunks in order: strict wins keep the lowest
      if (part.min[d] < acc.min[d])
        acc.min[d] = part.min[d], extremes ? (void)(acc.argmin[d] = part.argmin[d]) : void();
      if (part.max[d] > acc.max[d])
        acc.max[d] = part.max[d], extremes ? (void)(acc.argmax[d] = part.argmax[d]) : void();
    }
  }
  return acc;
}

KdopRaw KdopPassOf(const Chunked& c, const NormalSet& normals, bool extremes) {
  KdopRaw raw = MergedRaw(c, normals, extremes, false);
  if (!internal::NeedsWidePass(raw.box, c.all.type)) return raw;
  KdopRaw wide = MergedRaw(c, normals, extremes, true);
  wide.exact_box = raw.box;
  return wide;
}

/// Gathers the listed positions into a packed double buffer.
std::vector<double> Gather(const PointsView& v, const std::vector<size_t>& ids) {
  std::vector<double> out;
  for (size_t k : ids) out.insert(out.end(), {v.Coord(k, 0), v.Coord(k, 1), v.Coord(k, 2)});
  return out;
}

Sphere ChunkedGrowth(const Chunked& c, Sphere s) {
  const auto target = internal::ResolveTarget("");
  std::vector<size_t> outside;
  for (const auto& [offset, chunk] : c.chunks) {
    for (size_t k : internal::ChunkGrowthCandidates(chunk, s.center, s.radius, target)) outside.push_back(k + offset);
  }
  const std::vector<double> pts = Gather(c.all, outside);
  internal::GrowthOver(PointsView::Interleaved(pts.data(), outside.size()), s.center, s.radius, target);
  return s;
}

Sphere ChunkedEpos(const Chunked& c, int k) {
  const KdopRaw raw = KdopPassOf(c, NormalSet::Fixed(k), true);
  std::vector<size_t> ids(raw.argmin);
  ids.insert(ids.end(), raw.argmax.begin(), raw.argmax.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const std::vector<double> pts = Gather(c.all, ids);
  return ChunkedGrowth(c, internal::EposInitialFromPoints(PointsView::Interleaved(pts.data(), ids.size())));
}

MinimumSphere ChunkedExact(const Chunked& c) {
  const auto target = internal::ResolveTarget("");
  const KdopRaw raw = KdopPassOf(c, NormalSet::Fixed(26), true);
  std::vector<size_t> ids(raw.argmin);
  ids.insert(ids.end(), raw.argmax.begin(), raw.argmax.end());
  for (int round = 0; round < internal::kMaxCoreSetRounds; ++round) {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    const std::vector<double> pts = Gather(c.all, ids);
    const internal::CandidateSphere cand = internal::SolveCandidates(PointsView::Interleaved(pts.data(), ids.size()));
    size_t count = 0;
    double upper = 0.0;
    std::vector<std::pair<double, size_t>> far;  // (-distance, position): the merge order
    for (const auto& [offset, chunk] : c.chunks) {
      const kernels::FarPoints f =
          internal::ChunkFarPoints(chunk, cand.sphere.center, cand.sphere.radius, internal::kCoreSetTolerance,
                                   internal::kCoreSetAddPerRound, target);
      count += f.violator_count;
      upper = std::max(upper, f.max_upper_distance);
      for (size_t i = 0; i < f.violators.size(); ++i)
        far.push_back({-f.violator_distances[i], f.violators[i] + offset});
    }
    if (count == 0) {
      MinimumSphere out;
      out.sphere = cand.sphere;
      out.sphere.radius = std::max(cand.sphere.radius, upper);
      for (size_t s : cand.support) out.support.push_back(ids[s]);
      return out;
    }
    std::sort(far.begin(), far.end());
    far.resize(std::min(far.size(), internal::kCoreSetAddPerRound));
    for (const auto& f : far) ids.push_back(f.second);
  }
  ADD_FAILURE() << "core-set rounds exhausted";
  return {};
}

void ExpectSameAsInMemory(const PointsView& view, const std::string& what) {
  for (size_t rows : {size_t{1}, size_t{7}, size_t{100}, view.size()}) {
    const Chunked c = Split(view, rows);
    const std::string where = what + ", chunks of " + std::to_string(rows);
    for (int k : {6, 14, 18, 26, 98}) {
      const NormalSet normals = NormalSet::Fixed(k);
      const Kdop got = internal::FinishKdop(KdopPassOf(c, normals, false), normals, view.type);
      const Kdop want = ComputeKdop(view, normals);
      EXPECT_EQ(got.lo, want.lo) << where << " k=" << k;
      EXPECT_EQ(got.hi, want.hi) << where << " k=" << k;
    }
    for (auto [k, method] : {std::pair{6, SphereMethod::kEpos6}, std::pair{26, SphereMethod::kEpos26},
                             std::pair{98, SphereMethod::kEpos98}}) {
      const Sphere got = ChunkedEpos(c, k), want = ComputeSphere(view, method);
      EXPECT_TRUE(got.center == want.center && got.radius == want.radius) << where << " epos" << k;
    }
    const MinimumSphere got = ChunkedExact(c), want = ComputeMinimumSphere(view);
    EXPECT_TRUE(got.sphere.center == want.sphere.center && got.sphere.radius == want.sphere.radius) << where;
    EXPECT_EQ(got.support, want.support) << where;
  }
}

TEST(Passes, ChunkedMergesEqualInMemory) {
  std::vector<PointSet> sets = AdversarialSets(300);
  for (PointSet& s : RandomSets(600)) sets.push_back(std::move(s));
  for (const PointSet& set : sets) {
    ExpectSameAsInMemory(PointsView::Interleaved(set.xyz.data(), set.size()), set.name + " float64");
    const std::vector<float> f = ToFloat32(set.xyz);
    ExpectSameAsInMemory(PointsView::Interleaved(f.data(), set.size()), set.name + " float32");
  }
}

}  // namespace
}  // namespace bvkit::testing
