// The batch API equals the single-object functions, object by object, bit for
// bit, for every target and thread count; bad offsets are rejected.
#include <gtest/gtest.h>

#include <cstring>

#include "bvkit/bvkit.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Sequence positions [begin, end) of view as a view of their own: the same
/// buffer, offset (built here, not by the library's SubView, so that the
/// single-object calls the batch is checked against share no slicing code
/// with it).
PointsView ObjectView(const PointsView& view, size_t begin, size_t end) {
  PointsView obj = view;
  if (view.indexed()) {
    obj.indices = static_cast<const char*>(view.indices) + begin * (view.index_type == IndexType::kUint32 ? 4 : 8);
    obj.index_count = end - begin;
  } else {
    for (int c = 0; c < 3; ++c) obj.base[c] = static_cast<const char*>(view.base[c]) + begin * view.stride;
    obj.count = end - begin;
  }
  return obj;
}

/// Offsets of objects with sizes cycling through `sizes` (0 included: empty objects).
std::vector<int64_t> Offsets(size_t total, const std::vector<size_t>& sizes) {
  std::vector<int64_t> off = {0};
  for (size_t i = 0; static_cast<size_t>(off.back()) < total; ++i) {
    off.push_back(std::min<int64_t>(total, off.back() + sizes[i % sizes.size()]));
  }
  return off;
}

void ExpectBatchEqualsSingle(const PointsView& view, const std::vector<int64_t>& off, const Options& o,
                             const std::string& what) {
  const size_t m = off.size() - 1;
  std::vector<double> lo(3 * m), hi(3 * m);
  ComputeAabbBatch(view, off.data(), m, lo.data(), hi.data(), o);
  const NormalSet n26 = NormalSet::Fixed(26);
  std::vector<double> klo(13 * m), khi(13 * m);
  ComputeKdopBatch(view, off.data(), m, n26, klo.data(), khi.data(), o);
  std::vector<double> centers(3 * m), radii(m), ecenters(3 * m), eradii(m);
  ComputeSphereBatch(view, off.data(), m, SphereMethod::kEpos26, centers.data(), radii.data(), o);
  ComputeSphereBatch(view, off.data(), m, SphereMethod::kExact, ecenters.data(), eradii.data(), o);
  Options single = o;
  single.threads = 1;
  for (size_t i = 0; i < m; ++i) {
    const size_t begin = off[i], end = off[i + 1];
    if (begin == end) {
      EXPECT_EQ(lo[3 * i], std::numeric_limits<double>::infinity()) << what;
      EXPECT_EQ(radii[i], -1.0) << what;
      continue;
    }
    const PointsView obj = ObjectView(view, begin, end);
    const Aabb box = ComputeAabb(obj, single);
    const Kdop kd = ComputeKdop(obj, n26, single);
    const Sphere s = ComputeSphere(obj, SphereMethod::kEpos26, single);
    const Sphere e = ComputeSphere(obj, SphereMethod::kExact, single);
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(SameBits(lo[3 * i + c], box.lo[c]) && SameBits(hi[3 * i + c], box.hi[c])) << what << " aabb " << i;
      ASSERT_TRUE(SameBits(centers[3 * i + c], s.center[c])) << what << " epos26 center " << i;
      ASSERT_TRUE(SameBits(ecenters[3 * i + c], e.center[c])) << what << " exact center " << i;
    }
    for (int d = 0; d < 13; ++d) {
      ASSERT_TRUE(SameBits(klo[13 * i + d], kd.lo[d]) && SameBits(khi[13 * i + d], kd.hi[d])) << what << " kdop " << i;
    }
    ASSERT_TRUE(SameBits(radii[i], s.radius)) << what << " epos26 radius " << i;
    ASSERT_TRUE(SameBits(eradii[i], e.radius)) << what << " exact radius " << i;
  }
}

TEST(Batch, EqualsSingleObjectCallsOnEveryTargetAndThreadCount) {
  const PointSet set = Gaussian(20000, 21);
  const std::vector<size_t> sizes = {1, 7, 64, 0, 100, 256, 3, 1000, 17};
  for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kStride32F32, Layout::kIndexU32F32}) {
    const LaidOut laid = LayOut(set, layout);
    const std::vector<int64_t> off = Offsets(laid.size(), sizes);
    for (const std::string& target : AvailableTargets()) {
      for (int threads : {1, 2, 0}) {
        ExpectBatchEqualsSingle(laid.view(), off, {target, threads},
                                laid.name() + "/" + target + "/t" + std::to_string(threads));
      }
    }
  }
}

/// The k-DOP (every fixed k) and box rows of a batch against single calls:
/// the batch kernel's paths (objects sharing vectors, objects alone, the
/// fallbacks) for one view.
void ExpectKdopBatchEqualsSingle(const PointsView& view, const std::vector<int64_t>& off, const Options& o,
                                 const std::vector<int>& ks, const std::string& what) {
  const size_t m = off.size() - 1;
  std::vector<double> lo(3 * m), hi(3 * m);
  ComputeAabbBatch(view, off.data(), m, lo.data(), hi.data(), o);
  Options single = o;
  single.threads = 1;
  auto object = [&](size_t i) {
    return ObjectView(view, static_cast<size_t>(off[i]), static_cast<size_t>(off[i + 1]));
  };
  for (size_t i = 0; i < m; ++i) {
    if (off[i] == off[i + 1]) {
      ASSERT_EQ(lo[3 * i], std::numeric_limits<double>::infinity()) << what;
      continue;
    }
    const Aabb box = ComputeAabb(object(i), single);
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(SameBits(lo[3 * i + c], box.lo[c]) && SameBits(hi[3 * i + c], box.hi[c])) << what << " aabb " << i;
    }
  }
  for (int k : ks) {
    const NormalSet normals = NormalSet::Fixed(k);
    const size_t h = normals.size();
    std::vector<double> klo(h * m), khi(h * m);
    ComputeKdopBatch(view, off.data(), m, normals, klo.data(), khi.data(), o);
    for (size_t i = 0; i < m; ++i) {
      if (off[i] == off[i + 1]) {
        ASSERT_EQ(klo[h * i], std::numeric_limits<double>::infinity()) << what;
        ASSERT_EQ(khi[h * i], -std::numeric_limits<double>::infinity()) << what;
        continue;
      }
      const Kdop kd = ComputeKdop(object(i), normals, single);
      for (size_t d = 0; d < h; ++d) {
        ASSERT_TRUE(SameBits(klo[h * i + d], kd.lo[d]) && SameBits(khi[h * i + d], kd.hi[d]))
            << what << " k=" << k << " object " << i << " (" << off[i + 1] - off[i] << " points) direction " << d;
      }
    }
  }
}

/// Sizes 0..70 in a scrambled order, then a run of tiny ones and a few larger
/// ones: every lane count and tail length, objects of one size sharing
/// vectors and objects of mixed sizes in one group.
std::vector<size_t> MixedSizes() {
  std::vector<size_t> sizes;
  for (size_t i = 0; i <= 70; ++i) sizes.push_back((i * 29) % 71);
  for (size_t i = 0; i < 40; ++i) sizes.push_back(1 + i % 5);
  for (size_t n : {127, 128, 129, 300, 0, 0, 1}) sizes.push_back(n);
  return sizes;
}

TEST(Batch, KernelPathsEqualSingleCallsOnEveryLayoutTargetAndThreadCount) {
  const PointSet set = Gaussian(12000, 31);
  const std::vector<size_t> sizes = MixedSizes();
  for (Layout layout : AllLayouts()) {
    const LaidOut laid = LayOut(set, layout);
    const std::vector<int64_t> off = Offsets(laid.size(), sizes);
    for (const std::string& target : AvailableTargets()) {
      for (int threads : {1, 2, 4, 8}) {
        ExpectKdopBatchEqualsSingle(laid.view(), off, {target, threads}, {26},
                                    laid.name() + "/" + target + "/t" + std::to_string(threads));
      }
    }
  }
}

TEST(Batch, KernelPathsEqualSingleCallsForEveryFixedK) {
  const PointSet set = UniformBall(6000, 32);
  const std::vector<size_t> sizes = MixedSizes();
  for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kSoa32, Layout::kIndexI64F64}) {
    const LaidOut laid = LayOut(set, layout);
    const std::vector<int64_t> off = Offsets(laid.size(), sizes);
    for (const std::string& target : AvailableTargets()) {
      ExpectKdopBatchEqualsSingle(laid.view(), off, {target, 0}, {6, 14, 18, 98}, laid.name() + "/" + target);
    }
  }
}

TEST(Batch, KernelPathsOnAdversarialSets) {
  // Signed zeros, duplicates, tiny and huge magnitudes (the wide pass): the
  // batch rows still equal single calls.
  std::vector<PointSet> sets = AdversarialSets(300);
  PointSet zeros;
  zeros.name = "signed_zeros";
  for (int i = 0; i < 300; ++i) {
    const double a = (i % 3 == 0) ? -0.0 : 0.0, b = (i % 5 == 0) ? -0.0 : (i % 7 == 0 ? 1e-3 : 0.0);
    zeros.xyz.insert(zeros.xyz.end(), {a, b, (i % 2) ? -0.0 : 0.0});
  }
  sets.push_back(zeros);
  const std::vector<size_t> sizes = {3, 17, 40, 1, 64, 5, 33, 70, 16};
  for (const PointSet& set : sets) {
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kStride32F32}) {
      const LaidOut laid = LayOut(set, layout);
      const std::vector<int64_t> off = Offsets(laid.size(), sizes);
      for (const std::string& target : AvailableTargets()) {
        ExpectKdopBatchEqualsSingle(laid.view(), off, {target, 2}, {26}, set.name + "/" + laid.name() + "/" + target);
      }
    }
  }
}

TEST(Batch, NanInASmallOrLargeObjectNamesTheRow) {
  // Row 42 sits in an object that shares vectors (5 points) or streams alone (200).
  for (const std::vector<int64_t>& off : {std::vector<int64_t>{0, 40, 45, 300}, std::vector<int64_t>{0, 5, 205, 300}}) {
    PointSet set = Gaussian(300, 3);
    set.xyz[3 * 42 + 2] = std::numeric_limits<double>::infinity();
    const std::vector<float> f = ToFloat32(set.xyz);
    std::vector<double> lo(13 * 3), hi(13 * 3);
    for (const std::string& target : AvailableTargets()) {
      for (int threads : {1, 2}) {
        try {
          ComputeKdopBatch(PackedView(f), off.data(), 3, NormalSet::Fixed(26), lo.data(), hi.data(), {target, threads});
          FAIL() << target;
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("points[42]"), std::string::npos) << e.what();
        }
      }
    }
  }
}

TEST(Batch, ManyTinyObjectsWithWideOnesEqualSingleCalls) {
  // Thousands of 1..6-point objects: several kernel pieces per range and
  // ranges per thread, lanes of mixed sizes, and objects with coordinates
  // near the float maximum (the wide pass, declined by the batched finish).
  PointSet set = Gaussian(9000, 41);
  for (size_t i = 0; i < set.xyz.size(); i += 3 * 97) set.xyz[i] = (i % 2 ? -1 : 1) * 3e37;
  const std::vector<size_t> sizes = {1, 2, 3, 4, 5, 6, 3, 1, 4, 4};
  for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kIndexU32F32}) {
    const LaidOut laid = LayOut(set, layout);
    const std::vector<int64_t> off = Offsets(laid.size(), sizes);
    for (const std::string& target : AvailableTargets()) {
      for (int threads : {1, 2}) {
        ExpectKdopBatchEqualsSingle(laid.view(), off, {target, threads}, {26, 98},
                                    "tiny/" + laid.name() + "/" + target + "/t" + std::to_string(threads));
      }
    }
  }
}

TEST(Batch, TheFirstBadObjectNamesTheRowWhateverTheKernelOrder) {
  // Object 1 (5 points, shares vectors: finished after the objects streaming
  // alone) holds the first NaN; object 2 (200 points, alone) a later one.
  const std::vector<int64_t> off = {0, 200, 205, 405};
  PointSet set = Gaussian(405, 5);
  set.xyz[3 * 202 + 1] = std::numeric_limits<double>::quiet_NaN();
  set.xyz[3 * 300] = std::numeric_limits<double>::quiet_NaN();
  const std::vector<float> f = ToFloat32(set.xyz);
  std::vector<double> lo(13 * 3), hi(13 * 3);
  for (const std::string& target : AvailableTargets()) {
    try {
      ComputeKdopBatch(PackedView(f), off.data(), 3, NormalSet::Fixed(26), lo.data(), hi.data(), {target, 1});
      FAIL() << target;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("points[202]"), std::string::npos) << target << ": " << e.what();
    }
  }
}

TEST(Batch, LargeObjectsSplitInside) {
  const PointSet set = UniformBall(300000, 4);
  const std::vector<float> xyz = ToFloat32(set.xyz);
  const std::vector<int64_t> off = {0, 5, 200000, 300000};
  ExpectBatchEqualsSingle(PackedView(xyz), off, {"", 0}, "large");
}

TEST(Batch, RejectsBadOffsets) {
  const PointSet set = Gaussian(100, 2);
  const PointsView view = PackedView(set.xyz);
  std::vector<double> lo(30), hi(30);
  auto run = [&](std::vector<int64_t> off) {
    ComputeAabbBatch(view, off.data(), off.size() - 1, lo.data(), hi.data());
  };
  EXPECT_THROW(run({0, 50, 40, 100}), InputError);  // unsorted
  EXPECT_THROW(run({0, 50, 99}), InputError);       // does not end at n
  EXPECT_THROW(run({0, 50, 101}), InputError);      // past the end
  EXPECT_THROW(run({-1, 50, 100}), InputError);     // negative
  try {
    run({0, 60, 30, 100});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("non-decreasing"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(run({0, 50, 100}));
}

TEST(Batch, NanInAnObjectNamesTheRow) {
  PointSet set = Gaussian(100, 3);
  set.xyz[3 * 42 + 1] = std::numeric_limits<double>::quiet_NaN();
  const std::vector<int64_t> off = {0, 40, 100};
  std::vector<double> lo(6), hi(6);
  for (const std::string& target : AvailableTargets()) {
    try {
      ComputeAabbBatch(PackedView(set.xyz), off.data(), 2, lo.data(), hi.data(), {target, 0});
      FAIL() << target;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("points[42]"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace bvkit::testing
