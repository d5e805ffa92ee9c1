// Input validation: every entry point rejects bad input with a bvkit::InputError
// whose message says what is wrong (checked by substring), on every target;
// and the smallest valid input, one point, works everywhere.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/compute.h"
#include "bvkit/errors.h"
#include "bvkit/kdop.h"
#include "bvkit/targets.h"
#include "testing/exact.h"
#include "testing/point_sets.h"

namespace bvkit {
namespace {

using Call = std::function<void(const PointsView&, const Options&)>;

/// Every public compute entry point, named.
std::vector<std::pair<std::string, Call>> EntryPoints() {
  std::vector<std::pair<std::string, Call>> out = {
      {"ComputeAabb", [](const PointsView& v, const Options& o) { (void)ComputeAabb(v, o); }},
      {"ComputeKdop26", [](const PointsView& v, const Options& o) { (void)ComputeKdop(v, NormalSet::Fixed(26), o); }},
      {"ComputeKdopExtremes98",
       [](const PointsView& v, const Options& o) { (void)ComputeKdopExtremes(v, NormalSet::Fixed(98), o); }},
      {"ComputeKdopCustom",
       [](const PointsView& v, const Options& o) {
         const Vec3 d[2] = {{1, 2, 3}, {0, 0, 1}};
         (void)ComputeKdop(v, NormalSet::Custom(d, 2), o);
       }},
      {"ComputeMinimumSphere", [](const PointsView& v, const Options& o) { (void)ComputeMinimumSphere(v, o); }},
  };
  for (SphereMethod m : {SphereMethod::kRitter, SphereMethod::kEpos6, SphereMethod::kEpos14, SphereMethod::kEpos26,
                         SphereMethod::kEpos98, SphereMethod::kExact}) {
    out.push_back({std::string("ComputeSphere/") + SphereMethodName(m),
                   [m](const PointsView& v, const Options& o) { (void)ComputeSphere(v, m, o); }});
  }
  return out;
}

/// Expects every entry point, on every target, to throw InputError containing
/// each of `needles`.
void ExpectInputError(const PointsView& view, const std::vector<std::string>& needles, const std::string& what,
                      Options options = {}) {
  for (const std::string& target : AvailableTargets()) {
    options.target = target;
    for (const auto& [name, call] : EntryPoints()) {
      const std::string where = what + ": " + name + " target " + target;
      try {
        call(view, options);
        ADD_FAILURE() << where << ": no exception";
      } catch (const InputError& e) {
        for (const std::string& needle : needles) {
          EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
              << where << ": message '" << e.what() << "' lacks '" << needle << "'";
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << where << ": threw something other than InputError: " << e.what();
      }
    }
  }
}

std::vector<double> Grid(size_t n) { return testing::UniformCube(n, 3).xyz; }

TEST(Validation, NoPoints) {
  const std::vector<double> xyz = Grid(4);
  ExpectInputError(PointsView::Interleaved(xyz.data(), 0), {"empty"}, "0 points");
  const uint32_t none[1] = {0};
  ExpectInputError(testing::PackedView(xyz).WithIndices(none, 0), {"empty"}, "0 indices");
  ExpectInputError(PointsView(), {}, "default view");
}

TEST(Validation, NonFiniteCoordinateNamesTheRow) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double value : bad) {
    for (int coord = 0; coord < 3; ++coord) {
      // Enough points that SIMD kernels see the bad row in a full vector, and
      // the bad row is not the first (the local origin) nor the last.
      std::vector<double> xyz = Grid(40);
      xyz[3 * 3 + coord] = value;
      const std::string what = "value " + std::to_string(value) + " in coordinate " + std::to_string(coord);
      ExpectInputError(testing::PackedView(xyz), {"points[3]", "not finite"}, what + " f64");
      const std::vector<float> f32 = testing::ToFloat32(xyz);
      ExpectInputError(testing::PackedView(f32), {"points[3]", "not finite"}, what + " f32");
      // Later bad rows do not change the message: the first is named.
      xyz[3 * 30] = value;
      ExpectInputError(testing::PackedView(xyz), {"points[3]"}, what + " two bad rows");
    }
  }
}

// With an index list the message names the buffer row, and a bad row no
// index selects is no error.
TEST(Validation, NonFiniteRowThroughIndices) {
  std::vector<double> xyz = Grid(40);
  xyz[3 * 17 + 1] = std::numeric_limits<double>::quiet_NaN();
  const uint32_t with_bad[] = {5, 2, 17, 9};
  ExpectInputError(testing::PackedView(xyz).WithIndices(with_bad, 4), {"points[17]", "not finite"}, "indexed");
  const int64_t without_bad[] = {5, 2, 16, 9, 18};
  const PointsView view = testing::PackedView(xyz).WithIndices(without_bad, 5);
  for (const std::string& target : AvailableTargets()) {
    for (const auto& [name, call] : EntryPoints()) {
      EXPECT_NO_THROW(call(view, {target})) << name << " target " << target;
    }
  }
}

TEST(Validation, IndexOutOfRange) {
  const std::vector<double> xyz = Grid(10);
  const uint32_t past_end[] = {0, 3, 10, 2};
  ExpectInputError(testing::PackedView(xyz).WithIndices(past_end, 4), {"indices[2]", "out of range"}, "uint32 = n");
  const uint32_t huge[] = {0xffffffffu};
  ExpectInputError(testing::PackedView(xyz).WithIndices(huge, 1), {"indices[0]", "out of range"}, "uint32 max");
  const int64_t negative[] = {4, -1, 2};
  // The message should show the index as the caller wrote it, not -1 wrapped to 2^64 - 1.
  ExpectInputError(testing::PackedView(xyz).WithIndices(negative, 3), {"indices[1]", "= -1", "out of range"},
                   "int64 -1");
  const int64_t past_end64[] = {9, 10};
  ExpectInputError(testing::PackedView(xyz).WithIndices(past_end64, 2), {"indices[1]", "out of range"}, "int64 = n");
}

TEST(Validation, UnknownTarget) {
  const std::vector<double> xyz = Grid(10);
  for (const auto& [name, call] : EntryPoints()) {
    try {
      call(testing::PackedView(xyz), {"avx9"});
      ADD_FAILURE() << name << ": no exception";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("avx9"), std::string::npos) << name << ": " << msg;
      EXPECT_NE(msg.find("scalar"), std::string::npos)
          << name << ": the message should list the valid targets: " << msg;
    }
  }
}

TEST(Validation, AvailableTargets) {
  const std::vector<std::string> targets = AvailableTargets();
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(targets.front(), "scalar");
  EXPECT_EQ(BestTarget(), targets.back());
}

TEST(Validation, UnknownSphereMethod) {
  for (const std::string bad : {"avx9", "", "Ritter", "epos", "epos7", "exact "}) {
    try {
      ParseSphereMethod(bad);
      ADD_FAILURE() << "'" << bad << "' parsed";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("unknown sphere method"), std::string::npos) << msg;
      EXPECT_NE(msg.find("'" + bad + "'"), std::string::npos) << msg;
      EXPECT_NE(msg.find("epos26"), std::string::npos) << "the message should list the valid names: " << msg;
    }
  }
  for (SphereMethod m : {SphereMethod::kRitter, SphereMethod::kEpos6, SphereMethod::kEpos14, SphereMethod::kEpos26,
                         SphereMethod::kEpos98, SphereMethod::kExact}) {
    EXPECT_EQ(ParseSphereMethod(SphereMethodName(m)), m) << SphereMethodName(m);
  }
}

TEST(Validation, NegativeThreads) {
  const std::vector<double> xyz = Grid(10);
  Options options;
  options.threads = -1;
  ExpectInputError(testing::PackedView(xyz), {"threads"}, "threads -1", options);
}

// One point: every method gives a zero-size volume at that point.
TEST(Validation, SinglePointWorksEverywhere) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::vector<double>& p : {std::vector<double>{0, 0, 0}, std::vector<double>{0.1, -0.2, 0.3},
                                       std::vector<double>{1e6, -1e6, 3}, std::vector<double>{-1e-30, 0, 1e30}}) {
    // The point as the third of a buffer of NaN junk, through an index list,
    // and packed in both precisions.
    std::vector<double> buffer(9, nan);
    std::copy(p.begin(), p.end(), buffer.begin() + 6);
    const int64_t idx[] = {2};
    const std::vector<float> p32 = testing::ToFloat32(p);
    struct Case {
      std::string name;
      PointsView view;
      Vec3 point;
    };
    const std::vector<Case> cases = {
        {"f64", testing::PackedView(p), Vec3(p[0], p[1], p[2])},
        {"f32", testing::PackedView(p32), Vec3(p32[0], p32[1], p32[2])},
        {"indexed", testing::PackedView(buffer).WithIndices(idx, 1), Vec3(p[0], p[1], p[2])},
    };
    for (const Case& c : cases) {
      for (const std::string& target : AvailableTargets()) {
        const std::string what = c.name + " " + testing::FormatPoint(c.point.x, c.point.y, c.point.z) + " " + target;
        const Options options{target};
        const Aabb box = ComputeAabb(c.view, options);
        EXPECT_EQ(box.lo, c.point) << what;
        EXPECT_EQ(box.hi, c.point) << what;
        for (int k : {6, 14, 18, 26, 98}) {
          const Kdop kdop = ComputeKdop(c.view, NormalSet::Fixed(k), options);
          EXPECT_TRUE(testing::ExactlyInKdop(kdop, c.point.x, c.point.y, c.point.z)) << what << " k " << k;
          const double mag = std::fabs(c.point.x) + std::fabs(c.point.y) + std::fabs(c.point.z);
          for (size_t d = 0; d < kdop.lo.size(); ++d) {
            // Zero size up to the outward rounding of the local origin's projection.
            EXPECT_LE(kdop.hi[d] - kdop.lo[d], 1e-14 * mag + 1e-300) << what << " k " << k << " slab " << d;
          }
          const KdopExtremes ex = ComputeKdopExtremes(c.view, NormalSet::Fixed(k), options);
          for (size_t d = 0; d < ex.argmin.size(); ++d) {
            EXPECT_EQ(ex.argmin[d], c.name == "indexed" ? 2u : 0u) << what;
            EXPECT_EQ(ex.argmax[d], c.name == "indexed" ? 2u : 0u) << what;
          }
        }
        for (SphereMethod m : {SphereMethod::kRitter, SphereMethod::kEpos6, SphereMethod::kEpos14,
                               SphereMethod::kEpos26, SphereMethod::kEpos98, SphereMethod::kExact}) {
          const Sphere s = ComputeSphere(c.view, m, options);
          EXPECT_EQ(s.center, c.point) << what << " " << SphereMethodName(m);
          EXPECT_EQ(s.radius, 0.0) << what << " " << SphereMethodName(m);
        }
        const MinimumSphere ms = ComputeMinimumSphere(c.view, options);
        EXPECT_EQ(ms.sphere.radius, 0.0) << what;
        EXPECT_EQ(ms.support.size(), 1u) << what;  // what the index means: sphere_test
      }
    }
  }
}

}  // namespace
}  // namespace bvkit
