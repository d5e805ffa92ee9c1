// The constexpr normal tables and NormalSet construction.
//
// The tables are data that a typo would silently corrupt (FCL's k-DOP table
// has a wrong comment to this day), so the expected sets are rebuilt here
// independently, by enumeration, and compared as sets.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/errors.h"
#include "bvkit/kdop.h"
#include "bvkit/normal_sets.h"

namespace bvkit {
namespace {

using Dir = std::array<int, 3>;

Dir ToDir(const IntNormal& n) { return {n.x, n.y, n.z}; }

/// Divides out the gcd and makes the first non-zero component positive: one
/// representative per line through the origin.
Dir Canonical(Dir d) {
  const int g = std::gcd(std::gcd(std::abs(d[0]), std::abs(d[1])), std::abs(d[2]));
  for (int& c : d) c /= g;
  const int first = d[0] != 0 ? d[0] : (d[1] != 0 ? d[1] : d[2]);
  if (first < 0)
    for (int& c : d) c = -c;
  return d;
}

/// Sorted absolute components: the "type" of a direction, e.g. (0, 1, 2).
Dir Type(const Dir& d) {
  Dir t = {std::abs(d[0]), std::abs(d[1]), std::abs(d[2])};
  std::sort(t.begin(), t.end());
  return t;
}

/// Every line through the origin with a primitive direction in {-2..2}^3,
/// grouped by type.
std::map<Dir, std::set<Dir>> EnumerateByType() {
  std::map<Dir, std::set<Dir>> out;
  for (int x = -2; x <= 2; ++x)
    for (int y = -2; y <= 2; ++y)
      for (int z = -2; z <= 2; ++z) {
        if (x == 0 && y == 0 && z == 0) continue;
        const Dir c = Canonical({x, y, z});
        out[Type(c)].insert(c);
      }
  return out;
}

std::vector<Dir> Table(const IntNormal* table, size_t count) {
  std::vector<Dir> out;
  for (size_t i = 0; i < count; ++i) out.push_back(ToDir(table[i]));
  return out;
}

std::set<Dir> CanonicalSet(const std::vector<Dir>& dirs) {
  std::set<Dir> out;
  for (const Dir& d : dirs) out.insert(Canonical(d));
  return out;
}

const Dir kAxis = {0, 0, 1}, kCorner = {1, 1, 1}, kEdge = {0, 1, 1};

TEST(NormalTables, Counts) {
  EXPECT_EQ(FixedSetForK(6).count, 3u);
  EXPECT_EQ(FixedSetForK(14).count, 7u);
  EXPECT_EQ(FixedSetForK(18).count, 9u);
  EXPECT_EQ(FixedSetForK(26).count, 13u);
  EXPECT_EQ(FixedSetForK(98).count, 49u);
  EXPECT_EQ(std::size(kNormals98), 49u);
  EXPECT_EQ(std::size(kNormals18), 9u);
  for (int k : {6, 14, 18, 26, 98}) {
    EXPECT_EQ(FixedSetForK(k).k, k);
    EXPECT_EQ(2 * FixedSetForK(k).count, static_cast<size_t>(k));
  }
  EXPECT_EQ(FixedSetForK(7).table, nullptr);
  EXPECT_EQ(FixedSetForK(0).table, nullptr);
}

TEST(NormalTables, ComponentsInZeroOneTwo) {
  for (const IntNormal* table : {kNormals98, kNormals18}) {
    const size_t count = table == kNormals98 ? 49 : 9;
    for (size_t i = 0; i < count; ++i) {
      for (int c : ToDir(table[i])) { EXPECT_TRUE(c == 0 || c == 1 || c == -1 || c == 2 || c == -2) << "entry " << i; }
      const Dir d = ToDir(table[i]);
      EXPECT_FALSE(d[0] == 0 && d[1] == 0 && d[2] == 0) << "entry " << i;
    }
  }
}

// Distinct lines: no repeated, parallel (2,2,2 vs 1,1,1) or antipodal (d, -d) entries.
TEST(NormalTables, DirectionsDistinctNoAntipodes) {
  for (const auto& [name, dirs] : {std::pair{"98", Table(kNormals98, 49)}, std::pair{"18", Table(kNormals18, 9)}}) {
    for (size_t i = 0; i < dirs.size(); ++i) {
      for (size_t j = i + 1; j < dirs.size(); ++j) {
        const Dir neg = {-dirs[j][0], -dirs[j][1], -dirs[j][2]};
        EXPECT_NE(dirs[i], dirs[j]) << name << ": entries " << i << " and " << j;
        EXPECT_NE(dirs[i], neg) << name << ": entries " << i << " and " << j << " are antipodal";
        EXPECT_NE(Canonical(dirs[i]), Canonical(dirs[j]))
            << name << ": entries " << i << " and " << j << " are parallel";
      }
    }
  }
}

// The table's order is its documented layout: axes, corners, edges, then the
// three EPOS-98 groups of 12, so each prefix is a named fixed set.
TEST(NormalTables, GroupsInDocumentedOrder) {
  const std::vector<Dir> t = Table(kNormals98, 49);
  const std::vector<std::pair<Dir, std::pair<int, int>>> groups = {{kAxis, {0, 3}},       {kCorner, {3, 7}},
                                                                   {kEdge, {7, 13}},      {{0, 1, 2}, {13, 25}},
                                                                   {{1, 1, 2}, {25, 37}}, {{1, 2, 2}, {37, 49}}};
  for (const auto& [type, range] : groups) {
    for (int i = range.first; i < range.second; ++i) EXPECT_EQ(Type(t[i]), type) << "entry " << i;
  }
}

TEST(NormalTables, EposExtrasAreAllDirectionsOfTheirTypes) {
  const auto expected = EnumerateByType();
  // The enumeration itself: 3 axes, 4 corners, 6 edges, 12 of each other type.
  ASSERT_EQ(expected.size(), 6u);
  EXPECT_EQ(expected.at(kAxis).size(), 3u);
  EXPECT_EQ(expected.at(kCorner).size(), 4u);
  EXPECT_EQ(expected.at(kEdge).size(), 6u);
  const std::vector<Dir> t = Table(kNormals98, 49);
  const std::vector<Dir> extras(t.begin() + 13, t.end());
  ASSERT_EQ(extras.size(), 36u);
  EXPECT_EQ(CanonicalSet(extras).size(), 36u) << "one entry per +- pair";
  std::set<Dir> want;
  for (const Dir& type : {Dir{0, 1, 2}, Dir{1, 1, 2}, Dir{1, 2, 2}}) {
    EXPECT_EQ(expected.at(type).size(), 12u);
    want.insert(expected.at(type).begin(), expected.at(type).end());
  }
  EXPECT_EQ(CanonicalSet(extras), want);
  // And all 49 entries are every primitive direction in {-2..2}^3.
  std::set<Dir> all;
  for (const auto& [type, dirs] : expected) all.insert(dirs.begin(), dirs.end());
  EXPECT_EQ(CanonicalSet(t), all);
}

TEST(NormalTables, FixedSetsAreTheNamedUnions) {
  const auto e = EnumerateByType();
  auto unite = [&](std::initializer_list<Dir> types) {
    std::set<Dir> out;
    for (const Dir& ty : types) out.insert(e.at(ty).begin(), e.at(ty).end());
    return out;
  };
  auto table_of = [](int k) {
    const FixedNormalSet f = FixedSetForK(k);
    return Table(f.table, f.count);
  };
  EXPECT_EQ(CanonicalSet(table_of(6)), unite({kAxis}));
  EXPECT_EQ(CanonicalSet(table_of(14)), unite({kAxis, kCorner}));
  EXPECT_EQ(CanonicalSet(table_of(18)), unite({kAxis, kEdge}));
  EXPECT_EQ(CanonicalSet(table_of(26)), unite({kAxis, kCorner, kEdge}));
  EXPECT_EQ(CanonicalSet(table_of(98)).size(), 49u);
  // Every set starts with the three axes, in x, y, z order (the kernels rely on it).
  for (int k : {6, 14, 18, 26, 98}) {
    const std::vector<Dir> t = table_of(k);
    EXPECT_EQ(t[0], (Dir{1, 0, 0})) << k;
    EXPECT_EQ(t[1], (Dir{0, 1, 0})) << k;
    EXPECT_EQ(t[2], (Dir{0, 0, 1})) << k;
  }
}

long double LengthLd(const Vec3& v) {
  return std::sqrt((long double)v.x * v.x + (long double)v.y * v.y + (long double)v.z * v.z);
}

TEST(NormalSetFixed, UnitNormalsMatchTheTable) {
  for (int k : {6, 14, 18, 26, 98}) {
    const NormalSet set = NormalSet::Fixed(k);
    const FixedNormalSet table = FixedSetForK(k);
    ASSERT_EQ(set.size(), table.count);
    EXPECT_EQ(set.k(), k);
    EXPECT_TRUE(set.is_fixed());
    EXPECT_EQ(set.fixed_k(), k);
    for (size_t i = 0; i < set.size(); ++i) {
      const IntNormal& n = table.table[i];
      const Vec3& u = set.unit()[i];
      // Correctly rounded components (e_i / |e| rounded once) achieve this;
      // compared in long double, since the length rounded to double would
      // hide or exaggerate the error.
      EXPECT_LE(std::fabs(LengthLd(u) - 1.0L), 1e-16L)
          << "k " << k << " entry " << i << ": |u| - 1 = " << static_cast<double>(LengthLd(u) - 1.0L);
      EXPECT_EQ(set.eval()[i], Vec3(n.x, n.y, n.z)) << "k " << k << " entry " << i;
      const double len = std::sqrt(double(n.x * n.x + n.y * n.y + n.z * n.z));
      EXPECT_EQ(set.eval_length()[i], len) << "k " << k << " entry " << i;
      // Parallel to the integer normal: u - e / |e| within a few ulps.
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(u[c], Vec3(n.x, n.y, n.z)[c] / len, 4e-16);
    }
  }
}

TEST(NormalSetFixed, RejectsOtherK) {
  for (int k : {7, 0, -6, 8, 12, 20, 100}) { EXPECT_THROW(NormalSet::Fixed(k), InputError) << k; }
  try {
    NormalSet::Fixed(7);
    FAIL() << "no exception";
  } catch (const InputError& e) { EXPECT_NE(std::string(e.what()).find("7"), std::string::npos) << e.what(); }
}

TEST(NormalSetCustom, Normalises) {
  const std::vector<Vec3> dirs = {{3, 4, 0},           {0, 0, -2},     {1, 1, 1}, {1e300, -1e300, 1e300},
                                  {1e-300, 2e-300, 0}, {0.1, 0.2, 0.3}};
  const NormalSet set = NormalSet::Custom(dirs.data(), dirs.size());
  ASSERT_EQ(set.size(), dirs.size());
  EXPECT_FALSE(set.is_fixed());
  EXPECT_EQ(set.k(), 2 * static_cast<int>(dirs.size()));
  for (size_t i = 0; i < dirs.size(); ++i) {
    const Vec3& u = set.unit()[i];
    EXPECT_LE(std::fabs(LengthLd(u) - 1.0L), 4e-16L) << i;
    // long double has the range for 1e300^2 and 1e-300^2.
    const long double len = LengthLd(dirs[i]);
    for (int c = 0; c < 3; ++c) { EXPECT_NEAR(u[c], static_cast<double>(dirs[i][c] / len), 4e-16) << i << " " << c; }
  }
  EXPECT_NEAR(set.unit()[0].x, 0.6, 1.2e-16);
  EXPECT_NEAR(set.unit()[0].y, 0.8, 1.2e-16);
  EXPECT_EQ(set.unit()[0].z, 0.0);
  EXPECT_EQ(set.unit()[1], Vec3(0.0, 0.0, -1.0)) << "a power-of-two length normalises exactly";
}

// A subnormal direction is finite and non-zero, so it must normalise too.
TEST(NormalSetCustom, NormalisesSubnormalDirections) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const std::vector<Vec3> dirs = {{tiny, 0, 0}, {0, -1e-310, 0}, {3e-320, 4e-320, 0}};
  const NormalSet set = NormalSet::Custom(dirs.data(), dirs.size());
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(set.unit()[0], Vec3(1, 0, 0));
  EXPECT_EQ(set.unit()[1], Vec3(0, -1, 0));
  const Vec3 u = set.unit()[2];
  EXPECT_NEAR(u.x, 0.6, 1e-3) << "3e-320 and 4e-320 are subnormal, so only roughly 3:4";
  EXPECT_NEAR(u.y, 0.8, 1e-3);
  EXPECT_LE(std::fabs(LengthLd(u) - 1.0L), 4e-16L);
}

TEST(NormalSetCustom, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3 good(1, 0, 0);
  EXPECT_THROW(NormalSet::Custom(&good, 0), InputError);
  EXPECT_THROW(NormalSet::Custom(nullptr, 0), InputError);
  for (const Vec3& bad :
       {Vec3(0, 0, 0), Vec3(-0.0, 0, -0.0), Vec3(nan, 0, 1), Vec3(0, nan, 0), Vec3(inf, 0, 0), Vec3(0, 0, -inf)}) {
    const std::vector<Vec3> dirs = {good, bad};
    try {
      NormalSet::Custom(dirs.data(), dirs.size());
      ADD_FAILURE() << "accepted " << bad.x << " " << bad.y << " " << bad.z;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("normals[1]"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace bvkit
