// Hostile input through the C++ API: more than 2^31 points and batch offsets
// past 2^31 (no int overflow in indices or offsets), coordinates whose
// projections or squares leave the double range, subnormals, mixed scales,
// overlapping (stride < 12 bytes) and stride-0 views, and non-finite rows in
// every function and in batches.
//
// The 2^31 + 1 point view is honest about memory: its float32 coordinates are
// read with a 4-byte stride from one calloc'ed buffer of 2^31 + 3 floats
// (point i is (f[i], f[i+1], f[i+2])), whose untouched pages are the kernel's
// shared zero page (8.6 GB virtual, a few pages resident). Only f[2^31] and
// f[2^31 + 2] are non-zero, so the extreme points sit at rows 2^31 - 2 .. 2^31:
// an index or offset truncated to 32 bits anywhere returns the wrong row or
// misses the point.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/batch.h"
#include "bvkit/compute.h"
#include "bvkit/errors.h"
#include "bvkit/targets.h"
#include "testing/exact.h"
#include "testing/point_sets.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define BVKIT_UNDER_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define BVKIT_UNDER_SANITIZER 1
#endif

namespace bvkit {
namespace {

using testing::AllExactlyInside;

constexpr double kDblMax = std::numeric_limits<double>::max();
constexpr double kFltMax = std::numeric_limits<float>::max();

/// The 2^31 + 1 point view described in the file comment.
class HugeView {
 public:
  static constexpr size_t kCount = (size_t{1} << 31) + 1;
  static constexpr size_t kTop = size_t{1} << 31;  // the last row

  HugeView() {
    data_ = static_cast<float*>(std::calloc(kCount + 2, sizeof(float)));
    if (data_ == nullptr) return;
    data_[kTop] = 5.0f;       // row kTop: x = 5; row kTop-1: y = 5; row kTop-2: z = 5
    data_[kTop + 2] = -3.0f;  // row kTop: z = -3
  }
  ~HugeView() { std::free(data_); }
  bool ok() const { return data_ != nullptr; }
  PointsView view() const {
    PointsView v = PointsView::Interleaved(data_, kCount, sizeof(float));
    return v;
  }
  /// The distinct points, for the exact checks.
  static std::vector<double> Distinct() { return {0, 0, 0, 0, 0, 5, 0, 5, 0, 5, 0, -3}; }

 private:
  float* data_ = nullptr;
};

#define BVKIT_SKIP_HUGE_UNDER_SANITIZERS()                                                      \
  do {                                                                                          \
    if (BVKIT_UNDER_SANITIZER_VALUE) GTEST_SKIP() << "2^31 points: too slow under a sanitizer"; \
  } while (0)
#ifdef BVKIT_UNDER_SANITIZER
#define BVKIT_UNDER_SANITIZER_VALUE true
#else
#define BVKIT_UNDER_SANITIZER_VALUE false
#endif

TEST(HugeCount, MoreThan2To31PointsKeepTheirRows) {
  BVKIT_SKIP_HUGE_UNDER_SANITIZERS();
  HugeView huge;
  ASSERT_TRUE(huge.ok()) << "calloc of 8.6 GB (virtual) failed";
  const PointsView v = huge.view();
  ASSERT_EQ(v.size(), HugeView::kCount);

  const Aabb box = ComputeAabb(v);
  EXPECT_EQ(box.lo, Vec3(0, 0, -3));
  EXPECT_EQ(box.hi, Vec3(5, 5, 5));

  const KdopExtremes ext = ComputeKdopExtremes(v, NormalSet::Fixed(6));
  const size_t top = HugeView::kTop;
  EXPECT_EQ(ext.argmax, (std::vector<size_t>{top, top - 1, top - 2}));
  EXPECT_EQ(ext.argmin, (std::vector<size_t>{0, 0, top}));  // ties: the earliest row
  EXPECT_TRUE(AllExactlyInside(ext.kdop, HugeView::Distinct()));

  const MinimumSphere exact = ComputeMinimumSphere(v);
  EXPECT_TRUE(AllExactlyInside(exact.sphere, HugeView::Distinct()));
  for (size_t row : exact.support) {
    EXPECT_TRUE(row == 0 || row >= top - 2) << "support row " << row << " is not one of the distinct points";
  }
  const Sphere epos = ComputeSphere(v, SphereMethod::kEpos6);
  EXPECT_TRUE(AllExactlyInside(epos, HugeView::Distinct()));
  EXPECT_GE(epos.radius, exact.sphere.radius);
}

TEST(HugeCount, BatchOffsetsPast2To31) {
  BVKIT_SKIP_HUGE_UNDER_SANITIZERS();
  HugeView huge;
  ASSERT_TRUE(huge.ok());
  const int64_t top = static_cast<int64_t>(HugeView::kTop);
  // Object 0: rows [0, 2^31 - 1) (holds the z = 5 point); object 1: the last two rows.
  const int64_t offsets[] = {0, top - 1, top + 1};
  double lo[6], hi[6];
  ComputeAabbBatch(huge.view(), offsets, 2, lo, hi);
  EXPECT_EQ(std::vector<double>(lo, lo + 6), (std::vector<double>{0, 0, 0, 0, 0, -3}));
  EXPECT_EQ(std::vector<double>(hi, hi + 6), (std::vector<double>{0, 0, 5, 5, 5, 0}));
  // An offset past the end, and one that does not end at n, name the problem.
  const int64_t past[] = {0, top + 2};
  EXPECT_THROW(ComputeAabbBatch(huge.view(), past, 1, lo, hi), InputError);
}

// --- Extreme magnitudes: exact containment, bit-identical on every target.

struct Extreme {
  const char* name;
  std::vector<double> xyz;
  bool float32;
};

/// (max, max/2, max), 13 x (max, max, max), (max, max, -max): found by the Python fuzzer.
std::vector<double> RitterOverflowSet() {
  std::vector<double> xyz = {kDblMax, kDblMax / 2, kDblMax};
  for (int i = 0; i < 13; ++i) xyz.insert(xyz.end(), {kDblMax, kDblMax, kDblMax});
  xyz.insert(xyz.end(), {kDblMax, kDblMax, -kDblMax});
  return xyz;
}

std::vector<Extreme> ExtremeSets() {
  const double sub = std::numeric_limits<double>::denorm_min();
  const double fsub = std::numeric_limits<float>::denorm_min();
  return {
      {"dbl_max_one_point", {kDblMax, kDblMax, kDblMax}, false},
      {"dbl_max_mixed_signs", {-kDblMax, kDblMax, kDblMax}, false},
      {"dbl_max_corners", {kDblMax, kDblMax, kDblMax, -kDblMax, -kDblMax, -kDblMax, kDblMax, -kDblMax, 0}, false},
      {"dbl_max_with_origin", {kDblMax, kDblMax, kDblMax, 0, 0, 0, 1, 2, 3}, false},
      {"flt_max_corners", {kFltMax, kFltMax, kFltMax, -kFltMax, -kFltMax, -kFltMax, kFltMax, 0, -kFltMax}, true},
      {"flt_max_one_point", {kFltMax, -kFltMax, kFltMax}, true},
      {"subnormal", {sub, 0, -sub, 3 * sub, sub, 0, -7 * sub, 2 * sub, sub}, false},
      {"float_subnormal", {fsub, 0, -fsub, 3 * fsub, fsub, 0, -7 * fsub, 2 * fsub, fsub}, true},
      {"mixed_1e-30_1e30", {1e-30, 2e-30, -1e-30, 1e30, -1e30, 1e30, -1e-30, 0, 1e-30, 3e29, 1e30, -2e30}, false},
      {"mixed_f32", {1e-30, 2e-30, -1e-30, 1e30, -1e30, 1e30, -1e-30, 0, 1e-30}, true},
      // Ritter grew by inf / inf = NaN here (a distance beyond the double range).
      {"dbl_max_ritter", RitterOverflowSet(), false},
      {"single_point", {1.25, -3, 7}, false},
      {"two_points", {1.25, -3, 7, -1e10, 4, 0.5}, false},
  };
}

TEST(Extremes, EveryVolumeContainsEveryPoint) {
  for (const Extreme& set : ExtremeSets()) {
    std::vector<float> f;
    PointsView v = testing::PackedView(set.xyz);
    if (set.float32) {
      f = testing::ToFloat32(set.xyz);
      v = testing::PackedView(f);
    }
    std::vector<double> seen = set.xyz;
    if (set.float32) seen.assign(f.begin(), f.end());
    for (const std::string& target : AvailableTargets()) {
      const Options o{target, 0};
      SCOPED_TRACE(std::string(set.name) + " " + target);
      EXPECT_TRUE(AllExactlyInside(ComputeAabb(v, o), seen));
      for (int k : {6, 14, 18, 26, 98})
        EXPECT_TRUE(AllExactlyInside(ComputeKdop(v, NormalSet::Fixed(k), o), seen)) << k;
      for (SphereMethod m : {SphereMethod::kRitter, SphereMethod::kEpos6, SphereMethod::kEpos14, SphereMethod::kEpos26,
                             SphereMethod::kEpos98, SphereMethod::kExact}) {
        const Sphere s = ComputeSphere(v, m, o);
        EXPECT_FALSE(std::isnan(s.radius) || std::isnan(s.center.x) || std::isnan(s.center.y) || std::isnan(s.center.z))
            << SphereMethodName(m);
        EXPECT_TRUE(AllExactlyInside(s, seen)) << SphereMethodName(m);
      }
    }
  }
}

// The regression that the Python fuzzer found: (1,1,1)/sqrt(3) . (max, max,
// max) exceeds the double range, and lo rounded to +inf contained nothing.
TEST(Extremes, SlabBeyondTheDoubleRangeKeepsAFiniteInnerBound) {
  const std::vector<double> p = {kDblMax, kDblMax, kDblMax};
  const Kdop d = ComputeKdop(testing::PackedView(p), NormalSet::Fixed(14), {"scalar", 1});
  EXPECT_EQ(d.lo[3], kDblMax);
  EXPECT_EQ(d.hi[3], std::numeric_limits<double>::infinity());
  const std::vector<double> q = {-kDblMax, kDblMax, kDblMax};
  const Kdop e = ComputeKdop(testing::PackedView(q), NormalSet::Fixed(14), {"scalar", 1});
  EXPECT_EQ(e.hi[6], -kDblMax);  // (1,-1,-1): far below -max
  EXPECT_TRUE(AllExactlyInside(e, q));
}

// Found by the libFuzzer target: the minimum sphere of these points has its
// center on z = -max exactly, and one ulp of rounding in the solver's scaled
// frame put it at -inf (every EPOS method and the exact sphere). Any finite
// center with an infinite radius is a valid answer; an infinite center is not.
TEST(Extremes, CenterOnTheDoubleBoundaryStaysFinite) {
  std::vector<double> p = {7.0312499999999999e+37,
                           0.4609375,
                           9.531250000000001e+299,  //
                           -kDblMax,
                           -8.8281250000000008e+29,
                           -kDblMax,  //
                           kDblMax,
                           6.0937499999999998e-39,
                           -kDblMax,  //
                           -kDblMax,
                           kDblMax,
                           -kDblMax};
  for (int i = 0; i < 21; ++i) p.insert(p.end(), {-kDblMax, -kDblMax, -kDblMax});
  p.insert(p.end(), {0, 0, 0, 0, 0, 0});
  for (const std::string& target : AvailableTargets()) {
    for (SphereMethod m : {SphereMethod::kRitter, SphereMethod::kEpos6, SphereMethod::kEpos14, SphereMethod::kEpos26,
                           SphereMethod::kEpos98, SphereMethod::kExact}) {
      const Sphere s = ComputeSphere(testing::PackedView(p), m, {target, 1});
      SCOPED_TRACE(target + " " + SphereMethodName(m));
      EXPECT_TRUE(std::isfinite(s.center.x) && std::isfinite(s.center.y) && std::isfinite(s.center.z))
          << testing::FormatPoint(s.center.x, s.center.y, s.center.z);
      EXPECT_TRUE(AllExactlyInside(s, p));
    }
  }
}

// Found by the libFuzzer target: float32 subnormal differences along custom
// (unit, non-integer) normals: the float projection's underflow error was not
// in the bound, and (0, 9.2e-41, 0) fell outside the slab along (1, 2, 3).
TEST(Extremes, FloatSubnormalsAlongCustomNormals) {
  const Vec3 dirs[] = {{1, 2, 3}, {0.3, -1, 0}, {1e-3, 1, 1}, {-2, 1, 0.5}};
  const NormalSet set = NormalSet::Custom(dirs, 4);
  const float sub = 9.2194228564858365e-41f;
  for (const std::vector<float>& f : {std::vector<float>{0, 0, 0, 0, sub, 0}, std::vector<float>{0, sub, 0, 0, 0, 0},
                                      std::vector<float>{sub, -sub, 3 * sub, 0, 0, 0, -sub, 0, sub}}) {
    const std::vector<double> seen(f.begin(), f.end());
    for (const std::string& target : AvailableTargets()) {
      EXPECT_TRUE(AllExactlyInside(ComputeKdop(testing::PackedView(f), set, {target, 1}), seen)) << target;
      for (int k : {14, 26, 98}) {
        EXPECT_TRUE(AllExactlyInside(ComputeKdop(testing::PackedView(f), NormalSet::Fixed(k), {target, 1}), seen));
      }
    }
  }
}

// --- Views with stride < 12 bytes (overlapping records) and stride 0.

TEST(Strides, OverlappingAndZeroStridesEqualACopy) {
  testing::Rng rng(3);
  std::vector<float> buf(3000);
  for (float& x : buf) x = static_cast<float>(rng.Uniform(-10, 10));
  for (ptrdiff_t stride : {0, 4, 8}) {
    const size_t n = stride == 0 ? 777 : (buf.size() - 3) / (stride / 4) + 1;
    const PointsView v = PointsView::Interleaved(buf.data(), n, stride);
    std::vector<double> copy;
    for (size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) copy.push_back(buf[i * (stride / 4) + c]);
    }
    const std::vector<float> copy32(copy.begin(), copy.end());
    const PointsView packed = testing::PackedView(copy32);
    for (const std::string& target : AvailableTargets()) {
      const Options o{target, 0};
      SCOPED_TRACE("stride " + std::to_string(stride) + " " + target);
      EXPECT_EQ(ComputeAabb(v, o), ComputeAabb(packed, o));
      const KdopExtremes a = ComputeKdopExtremes(v, NormalSet::Fixed(26), o);
      const KdopExtremes b = ComputeKdopExtremes(packed, NormalSet::Fixed(26), o);
      EXPECT_EQ(a.kdop, b.kdop);
      EXPECT_EQ(a.argmin, b.argmin);
      EXPECT_EQ(a.argmax, b.argmax);
      EXPECT_TRUE(AllExactlyInside(a.kdop, copy));
      const MinimumSphere s = ComputeMinimumSphere(v, o);
      EXPECT_EQ(s.sphere, ComputeMinimumSphere(packed, o).sphere);
      EXPECT_TRUE(AllExactlyInside(s.sphere, copy));
    }
  }
}

// --- Non-finite rows: every function names the first bad row.

TEST(NonFinite, EveryFunctionNamesTheFirstBadRow) {
  const double bad_values[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};
  for (double bad : bad_values) {
    for (bool f32 : {false, true}) {
      for (size_t n : {1, 2, 17, 1000, 5000}) {
        std::vector<double> xyz(3 * n, 1.0);
        const size_t row = n / 2 + (n > 2 ? 1 : 0) - (n == 1 ? 0 : 0);
        const size_t r = std::min(row, n - 1);
        xyz[3 * r + (n % 3)] = bad;
        if (n > 3) xyz[3 * (n - 1)] = bad;  // a later bad row: the first is named
        std::vector<float> f = testing::ToFloat32(xyz);
        const PointsView v = f32 ? testing::PackedView(f) : testing::PackedView(xyz);
        const std::string want = "points[" + std::to_string(r) + "]";
        for (const std::string& target : AvailableTargets()) {
          for (int threads : {1, 2}) {
            const Options o{target, threads};
            auto expect_named = [&](auto&& call, const char* what) {
              try {
                call();
                ADD_FAILURE() << what << ": no error (n " << n << ", " << target << ")";
              } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find(want), std::string::npos)
                    << what << ": " << e.what() << " (want " << want << ")";
              }
            };
            expect_named([&] { (void)ComputeAabb(v, o); }, "aabb");
            expect_named([&] { (void)ComputeKdop(v, NormalSet::Fixed(98), o); }, "kdop98");
            expect_named([&] { (void)ComputeKdopExtremes(v, NormalSet::Fixed(14), o); }, "kdop14 extremes");
            expect_named([&] { (void)ComputeSphere(v, SphereMethod::kRitter, o); }, "ritter");
            expect_named([&] { (void)ComputeSphere(v, SphereMethod::kEpos26, o); }, "epos26");
            expect_named([&] { (void)ComputeMinimumSphere(v, o); }, "exact");
            const int64_t offsets[] = {0, static_cast<int64_t>(n / 3), static_cast<int64_t>(n)};
            std::vector<double> lo(2 * 13), hi(2 * 13), c(6), rad(2);
            expect_named([&] { ComputeAabbBatch(v, offsets, 2, lo.data(), hi.data(), o); }, "aabb batch");
            expect_named([&] { ComputeKdopBatch(v, offsets, 2, NormalSet::Fixed(26), lo.data(), hi.data(), o); },
                         "kdop batch");
            expect_named([&] { ComputeSphereBatch(v, offsets, 2, SphereMethod::kExact, c.data(), rad.data(), o); },
                         "sphere batch");
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace bvkit
