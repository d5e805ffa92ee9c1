// Partial results (bvkit/partial.h): chunks cut anywhere (empty ones too),
// merged in random orders and groupings, finish to the single call's volume
// bit for bit; the byte format round-trips and rejects every truncation, every
// flipped byte and foreign buffers; merges of unrelated partials are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "bvkit/bvkit.h"
#include "core/partial_bytes.h"
#include "parallel/chunks.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

/// Random cut points of [0, n): chunk i is [cuts[i], cuts[i + 1]), some empty.
std::vector<size_t> RandomCuts(size_t n, Rng& rng) {
  const size_t pieces = 1 + rng.Below(9);
  std::vector<size_t> cuts{0, n};
  for (size_t i = 1; i < pieces; ++i) cuts.push_back(rng.Below(n + 1));
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

/// Merges `parts` in a random order and a random grouping (a random binary tree).
template <class P>
P RandomMerge(std::vector<P> parts, Rng& rng) {
  while (parts.size() > 1) {
    const size_t i = rng.Below(parts.size());
    P a = parts[i];
    parts.erase(parts.begin() + static_cast<ptrdiff_t>(i));
    const size_t j = rng.Below(parts.size());
    if (rng.Below(2) == 0) {
      a.Merge(parts[j]);
      parts[j] = a;
    } else {
      parts[j].Merge(a);
    }
  }
  return parts[0];
}

template <class Make>
auto PartialsOver(const PointsView& view, const std::vector<size_t>& cuts, Make&& make) {
  std::vector<decltype(make(view, size_t{0}))> parts;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    parts.push_back(make(internal::SubView(view, cuts[i], cuts[i + 1]), cuts[i]));
  }
  return parts;
}

Vec3 First(const PointsView& v) {
  const size_t i = v.BufferIndex(0);
  return {v.Coord(i, 0), v.Coord(i, 1), v.Coord(i, 2)};
}

void ExpectSameKdop(const Kdop& a, const Kdop& b, const std::string& what) {
  ASSERT_EQ(a.lo.size(), b.lo.size()) << what;
  for (size_t d = 0; d < a.lo.size(); ++d) {
    EXPECT_EQ(std::memcmp(&a.lo[d], &b.lo[d], 8), 0) << what << " lo[" << d << "] " << a.lo[d] << " " << b.lo[d];
    EXPECT_EQ(std::memcmp(&a.hi[d], &b.hi[d], 8), 0) << what << " hi[" << d << "]";
  }
  EXPECT_EQ(a.normals, b.normals) << what;
}

void ExpectSameSphere(const Sphere& a, const Sphere& b, const std::string& what) {
  EXPECT_EQ(std::memcmp(&a.center, &b.center, sizeof(Vec3)), 0) << what;
  EXPECT_EQ(std::memcmp(&a.radius, &b.radius, 8), 0) << what << " " << a.radius << " " << b.radius;
}

/// Everything a chunked run must reproduce, on one view.
void CheckAllPartials(const PointsView& view, const std::string& name, Rng& rng, int trials) {
  const Vec3 origin = First(view);
  const NormalSet custom = [] {
    const Vec3 dirs[] = {{1, 2, 3}, {-0.3, 0.1, 0.9}, {0, 0, 1}, {1e-3, 1, 0}};
    return NormalSet::Custom(dirs, 4);
  }();
  for (int t = 0; t < trials; ++t) {
    const std::vector<size_t> cuts = RandomCuts(view.size(), rng);
    const std::string what = name + " trial " + std::to_string(t) + " chunks " + std::to_string(cuts.size() - 1);
    // AABB
    const Aabb box =
        RandomMerge(PartialsOver(view, cuts, [&](const PointsView& c, size_t at) { return AabbPartial::Of(c, at); }),
                    rng)
            .Finish();
    EXPECT_EQ(box, ComputeAabb(view)) << what;
    // k-DOPs, with and without extremes
    for (const NormalSet* set : {&NormalSet::FixedRef(6), &NormalSet::FixedRef(14), &NormalSet::FixedRef(26),
                                 &NormalSet::FixedRef(98), &custom}) {
      const KdopPartial merged = RandomMerge(
          PartialsOver(view, cuts,
                       [&](const PointsView& c, size_t at) { return KdopPartial::Of(c, *set, origin, at, true); }),
          rng);
      ASSERT_FALSE(merged.needs_wide()) << what;
      const KdopExtremes got = merged.FinishExtremes();
      const KdopExtremes want = ComputeKdopExtremes(view, *set);
      ExpectSameKdop(got.kdop, want.kdop, what + " k=" + std::to_string(set->k()));
      // positions: sequence positions; the view here is not indexed
      EXPECT_EQ(got.argmin, want.argmin) << what << " k=" << set->k();
      EXPECT_EQ(got.argmax, want.argmax) << what << " k=" << set->k();
      const Kdop plain =
          RandomMerge(
              PartialsOver(view, cuts,
                           [&](const PointsView& c, size_t at) { return KdopPartial::Of(c, *set, origin, at, false); }),
              rng)
              .Finish();
      ExpectSameKdop(plain, ComputeKdop(view, *set), what + " no extremes k=" + std::to_string(set->k()));
    }
    // EPOS and Ritter: the k-DOP pass, the initial sphere, the growth pass.
    for (SphereMethod method :
         {SphereMethod::kRitter, SphereMethod::kEpos6, SphereMethod::kEpos26, SphereMethod::kEpos98}) {
      const int k = method == SphereMethod::kRitter   ? 6
                    : method == SphereMethod::kEpos6  ? 6
                    : method == SphereMethod::kEpos26 ? 26
                                                      : 98;
      const KdopPartial extremes =
          RandomMerge(PartialsOver(view, cuts,
                                   [&](const PointsView& c, size_t at) {
                                     return KdopPartial::Of(c, NormalSet::FixedRef(k), origin, at, true);
                                   }),
                      rng);
      const Sphere initial =
          method == SphereMethod::kRitter ? RitterInitialSphere(extremes) : EposInitialSphere(extremes);
      const Sphere got =
          RandomMerge(
              PartialsOver(view, cuts,
                           [&](const PointsView& c, size_t at) { return SphereGrowthPartial::Of(c, initial, at); }),
              rng)
              .Finish();
      ExpectSameSphere(got, ComputeSphere(view, method), what + " " + SphereMethodName(method));
    }
    // The exact sphere: the core-set loop driven chunk by chunk.
    MinimumSphereSearch search(RandomMerge(PartialsOver(view, cuts,
                                                        [&](const PointsView& c, size_t at) {
                                                          return KdopPartial::Of(c, NormalSet::FixedRef(26), origin, at,
                                                                                 true);
                                                        }),
                                           rng));
    while (!search.done()) {
      ASSERT_LT(search.rounds(), 200) << what;
      search.Advance(RandomMerge(
          PartialsOver(view, cuts, [&](const PointsView& c, size_t at) { return search.Scan(c, at); }), rng));
    }
    const MinimumSphere got = search.Result();
    const MinimumSphere want = ComputeMinimumSphere(view);
    ExpectSameSphere(got.sphere, want.sphere, what + " exact");
    EXPECT_EQ(got.support, want.support) << what << " exact support";
  }
}

TEST(Partials, AnyChunkingAndMergeOrderGivesTheSingleCallsBits) {
  Rng rng(20);
  std::vector<PointSet> sets = AdversarialSets(200);
  for (PointSet& s : RandomSets(1000)) sets.push_back(std::move(s));
  for (const PointSet& set : sets) {
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kStride48F32, Layout::kSoa64}) {
      const LaidOut laid = LayOut(set, layout);
      CheckAllPartials(laid.view(), laid.name(), rng, 3);
    }
  }
}

TEST(Partials, SizesAroundTheVectorWidth) {
  Rng rng(7);
  for (size_t n = 1; n <= 40; ++n) {
    const PointSet set = Gaussian(n, 100 + n);
    const std::vector<float> f = ToFloat32(set.xyz);
    CheckAllPartials(PackedView(f), set.name + "/f32", rng, 4);
  }
}

TEST(Partials, SharedMeshes) {
  if (!MeshesDirExists()) {
    if (InCi()) FAIL() << "meshes not found under CI: " << MeshesDir();
    GTEST_SKIP() << "meshes not found: " << MeshesDir() << " (set BVKIT_MESHES)";
  }
  Rng rng(3);
  for (const std::string& name : {std::string("frog"), std::string("chair"), std::string("bunny")}) {
    const Mesh& mesh = LoadMesh(name);
    CheckAllPartials(PackedView(mesh.xyz32), name, rng, 2);
  }
}

TEST(Partials, IndexedViewsNamePositionsInTheView) {
  const PointSet set = UniformBall(500);
  const LaidOut laid = LayOut(set, Layout::kIndexU32F32);
  const PointsView view = laid.view();
  Rng rng(5);
  const std::vector<size_t> cuts = RandomCuts(view.size(), rng);
  const KdopPartial merged =
      RandomMerge(PartialsOver(view, cuts,
                               [&](const PointsView& c, size_t at) {
                                 return KdopPartial::Of(c, NormalSet::FixedRef(26), First(view), at, true);
                               }),
                  rng);
  const KdopExtremes want = ComputeKdopExtremes(view, NormalSet::FixedRef(26));
  ExpectSameKdop(merged.Finish(), want.kdop, "indexed");
  for (size_t d = 0; d < want.argmin.size(); ++d) {
    EXPECT_EQ(view.BufferIndex(merged.argmin()[d]), want.argmin[d]);  // positions, mapped by the caller
    EXPECT_EQ(view.BufferIndex(merged.argmax()[d]), want.argmax[d]);
  }
}

template <class T>
void CheckWidePass(double scale) {
  std::vector<T> xyz;
  Rng rng(11);
  for (int i = 0; i < 300; ++i) {
    for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<T>(rng.Uniform(-1, 1) * scale));
  }
  const PointsView view = PackedView(xyz);
  const std::vector<size_t> cuts = {0, 100, 100, 250, 300};
  const auto make = [&](bool wide) {
    return RandomMerge(PartialsOver(view, cuts,
                                    [&](const PointsView& c, size_t at) {
                                      return KdopPartial::Of(c, NormalSet::FixedRef(26), First(view), at, true, wide);
                                    }),
                       rng);
  };
  const KdopPartial narrow = make(false);
  EXPECT_TRUE(narrow.needs_wide());
  EXPECT_THROW((void)narrow.Finish(), InputError);
  const KdopPartial wide = make(true);
  EXPECT_FALSE(wide.needs_wide());
  ExpectSameKdop(wide.Finish(), ComputeKdop(view, NormalSet::FixedRef(26)), "wide");
  KdopPartial mixed = narrow;
  EXPECT_THROW(mixed.Merge(wide), InputError);
  EXPECT_EQ(mixed, narrow);  // a failed merge leaves the partial as it was
  // The exact sphere of huge points through the wide partials.
  MinimumSphereSearch search(wide);
  while (!search.done()) search.Advance(search.Scan(view, 0));
  ExpectSameSphere(search.Result().sphere, ComputeMinimumSphere(view).sphere, "wide exact");
  EXPECT_THROW(MinimumSphereSearch{narrow}, InputError);
}

TEST(Partials, HugeCoordinatesNeedTheWidePass) {
  CheckWidePass<float>(3e38);
  CheckWidePass<double>(1.5e308);  // the wide pass scales float64 by 2^-8, its origin too
}

// A chunk wholly inside the initial sphere leaves nothing to grow by (found
// by fuzz_partials: Finish then made a view of an empty buffer, UBSan's
// null-pointer offset); the result is the initial sphere itself.
TEST(Partials, GrowthWithNoPointOutsideIsTheInitialSphere) {
  const PointSet set = Gaussian(50);
  const Sphere big{{0, 0, 0}, 1e3};
  const SphereGrowthPartial g = SphereGrowthPartial::Of(PackedView(set.xyz), big, 0);
  EXPECT_EQ(g.size(), 0u);
  const Sphere s = g.Finish();
  EXPECT_EQ(s.center, big.center);
  EXPECT_EQ(s.radius, big.radius);
  const std::vector<uint8_t> bytes = g.ToBytes();
  EXPECT_EQ(SphereGrowthPartial::FromBytes(bytes.data(), bytes.size()).Finish().radius, big.radius);
}

TEST(Partials, MergesOfUnrelatedPartialsAreRefused) {
  const PointSet set = Gaussian(100);
  const std::vector<float> f = ToFloat32(set.xyz);
  const PointsView v64 = PackedView(set.xyz), v32 = PackedView(f);
  const Vec3 o = First(v32);
  const KdopPartial base = KdopPartial::Of(v64, NormalSet::FixedRef(26), o, 0, true);
  const std::vector<KdopPartial> others = {
      KdopPartial::Of(v64, NormalSet::FixedRef(14), o, 0, true),
      KdopPartial::Of(v32, NormalSet::FixedRef(26), o, 0, true),
      KdopPartial::Of(v64, NormalSet::FixedRef(26), o + Vec3(1, 0, 0), 0, true),
      KdopPartial::Of(v64, NormalSet::FixedRef(26), o, 0, false),
      KdopPartial::Of(v64, NormalSet::FixedRef(26), o, 0, true, true),
  };
  for (const KdopPartial& other : others) {
    KdopPartial p = base;
    EXPECT_THROW(p.Merge(other), InputError);
    EXPECT_EQ(p, base);
  }
  const Sphere s1{{0, 0, 0}, 0.5}, s2{{0, 0, 0}, 0.25};
  SphereGrowthPartial g = SphereGrowthPartial::Of(v64, s1, 0);
  EXPECT_THROW(g.Merge(SphereGrowthPartial::Of(v64, s2, 1000)), InputError);
  EXPECT_THROW(g.Merge(SphereGrowthPartial::Of(v64, s1, 0)), InputError);  // the same rows twice
  FarPointsPartial far = MinimumSphereSearch::ScanRound(v64, s1, 16, 0);
  EXPECT_THROW(far.Merge(MinimumSphereSearch::ScanRound(v64, s2, 16, 0)), InputError);
  EXPECT_THROW(far.Merge(MinimumSphereSearch::ScanRound(v64, s1, 8, 0)), InputError);
  // A float32 chunk needs a float32 origin.
  EXPECT_THROW((void)KdopPartial::Of(v32, NormalSet::FixedRef(26), Vec3(0.1, 0, 0), 0, false), InputError);
  EXPECT_THROW((void)AabbPartial().Finish(), InputError);
  EXPECT_THROW((void)KdopPartial().Finish(), InputError);
}

TEST(Partials, NonFiniteRowsAreNamedInTheWholeSet) {
  std::vector<double> xyz = Gaussian(50).xyz;
  xyz[3 * 7 + 1] = std::numeric_limits<double>::quiet_NaN();
  const PointsView v = PackedView(xyz);
  for (const std::string& target : {std::string("scalar"), std::string("")}) {
    Options options;
    options.target = target;
    const auto expect_row = [&](const std::function<void()>& call) {
      try {
        call();
        ADD_FAILURE() << "no error";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("points[1007]"), std::string::npos) << e.what();
      }
    };
    expect_row([&] { (void)AabbPartial::Of(v, 1000, options); });
    expect_row([&] { (void)KdopPartial::Of(v, NormalSet::FixedRef(26), First(v), 1000, true, false, options); });
    expect_row([&] { (void)SphereGrowthPartial::Of(v, Sphere{{0, 0, 0}, 0.5}, 1000, options); });
  }
}

// ---- bytes ----

template <class P>
void CheckBytes(const P& p, const std::string& what) {
  const std::vector<uint8_t> bytes = p.ToBytes();
  EXPECT_EQ(P::FromBytes(bytes.data(), bytes.size()), p) << what;
  EXPECT_EQ(P::FromBytes(bytes.data(), bytes.size()).ToBytes(), bytes) << what;
  for (size_t n = 0; n < bytes.size(); ++n) {  // every truncation
    EXPECT_THROW((void)P::FromBytes(bytes.data(), n), InputError) << what << " truncated to " << n;
  }
  std::vector<uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_THROW((void)P::FromBytes(longer.data(), longer.size()), InputError) << what;
  for (size_t i = 0; i < bytes.size(); ++i) {  // every flipped byte
    std::vector<uint8_t> bad = bytes;
    bad[i] ^= 0x5a;
    EXPECT_THROW((void)P::FromBytes(bad.data(), bad.size()), InputError) << what << " byte " << i;
  }
}

TEST(PartialBytes, RoundTripAndRejectTruncatedCorruptedAndForeignBuffers) {
  const PointSet set = UniformCube(300);
  const PointsView v = PackedView(set.xyz);
  const Vec3 o = First(v);
  const Vec3 dirs[] = {{1, 2, 3}, {0, 1, 0}};
  const KdopPartial kdop = KdopPartial::Of(v, NormalSet::FixedRef(14), o, 5, true);
  CheckBytes(AabbPartial::Of(v, 0), "aabb");
  CheckBytes(AabbPartial(), "empty aabb");
  CheckBytes(kdop, "kdop14 extremes");
  CheckBytes(KdopPartial::Of(v, NormalSet::Custom(dirs, 2), o, 0, false), "custom kdop");
  CheckBytes(KdopPartial::Of(internal::SubView(v, 0, 0), NormalSet::FixedRef(26), o, 0, true), "empty kdop");
  const Sphere s = EposInitialSphere(kdop);
  CheckBytes(SphereGrowthPartial::Of(v, s, 0), "growth");
  CheckBytes(MinimumSphereSearch::ScanRound(v, Sphere{{0.5, 0.5, 0.5}, 0.5}, 16, 0), "far points");
  // A custom set restored from bytes keeps its normals bit for bit.
  const KdopPartial custom = KdopPartial::Of(v, NormalSet::Custom(dirs, 2), o, 0, false);
  const std::vector<uint8_t> cb = custom.ToBytes();
  ExpectSameKdop(KdopPartial::FromBytes(cb.data(), cb.size()).Finish(), custom.Finish(), "custom restored");
  // Foreign buffers: another kind, random bytes, nothing.
  const std::vector<uint8_t> aabb_bytes = AabbPartial::Of(v, 0).ToBytes();
  EXPECT_THROW((void)KdopPartial::FromBytes(aabb_bytes.data(), aabb_bytes.size()), InputError);
  Rng rng(9);
  for (int t = 0; t < 200; ++t) {
    std::vector<uint8_t> junk(rng.Below(300));
    for (uint8_t& b : junk) b = static_cast<uint8_t>(rng.Next());
    EXPECT_THROW((void)KdopPartial::FromBytes(junk.data(), junk.size()), InputError);
  }
  EXPECT_THROW((void)AabbPartial::FromBytes(nullptr, 0), InputError);
}

// A payload edited and wrapped again with a valid header and checksum (what
// the flipped bytes above cannot reach: the checksum refuses them first).
std::vector<uint8_t> Rewrapped(const std::vector<uint8_t>& bytes, internal::PartialKind kind,
                               const std::function<void(std::vector<uint8_t>&)>& edit) {
  const size_t header = internal::ByteWriter(kind).Finish().size();
  std::vector<uint8_t> payload(bytes.begin() + static_cast<ptrdiff_t>(header), bytes.end());
  edit(payload);
  internal::ByteWriter w(kind);
  w.Raw(payload.data(), payload.size());
  return w.Finish();
}

TEST(PartialBytes, AFixedSetIsNamedByItsWholeK) {
  // k is stored in 64 bits after the precision byte; 2^32 + 26 is no fixed
  // set although its low 32 bits read 26 (the fuzzer found such a k,
  // accepted as the 6-DOP and written back as 6).
  const PointSet set = UniformCube(40);
  const PointsView v = PackedView(set.xyz);
  const std::vector<uint8_t> bytes = KdopPartial::Of(v, NormalSet::FixedRef(26), First(v), 0, false).ToBytes();
  const std::vector<uint8_t> same = Rewrapped(bytes, internal::PartialKind::kKdop, [](std::vector<uint8_t>&) {});
  EXPECT_EQ(KdopPartial::FromBytes(same.data(), same.size()).ToBytes(), bytes);
  for (int byte = 4; byte < 8; ++byte) {
    const std::vector<uint8_t> forged =
        Rewrapped(bytes, internal::PartialKind::kKdop, [byte](std::vector<uint8_t>& p) { p[1 + byte] = 1; });
    EXPECT_THROW((void)KdopPartial::FromBytes(forged.data(), forged.size()), InputError) << "k's byte " << byte;
  }
}

}  // namespace
}  // namespace bvkit::testing
