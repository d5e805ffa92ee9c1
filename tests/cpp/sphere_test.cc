// Bounding spheres: Ritter, EPOS-k and the exact minimum sphere, and the
// Sphere value type.
//
// Every sphere must contain every point exactly. The exact sphere must be the
// smallest: it is certified on every set by its support points (on the
// sphere, with the center in their convex hull: the optimality condition of
// the minimum enclosing ball), and checked against a brute force over all
// 2-, 3- and 4-point subsets on small sets.
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/compute.h"
#include "bvkit/sphere.h"
#include "bvkit/targets.h"
#include "testing/exact.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit {
namespace {

using testing::AllExactlyInside;
using testing::LaidOut;
using testing::Layout;
using testing::PointSet;
using P3 = std::array<long double, 3>;

constexpr SphereMethod kMethods[] = {SphereMethod::kRitter, SphereMethod::kEpos6,  SphereMethod::kEpos14,
                                     SphereMethod::kEpos26, SphereMethod::kEpos98, SphereMethod::kExact};
constexpr double kTiny = 4 * std::numeric_limits<double>::denorm_min();

P3 Point(const std::vector<double>& xyz, size_t i) { return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}; }
P3 Sub(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
long double DotLd(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
long double Dist(const P3& a, const P3& b) { return std::sqrt(DotLd(Sub(a, b), Sub(a, b))); }

bool SameBits(const Sphere& a, const Sphere& b) {
  return std::memcmp(&a.center, &b.center, sizeof(Vec3)) == 0 && std::memcmp(&a.radius, &b.radius, sizeof(double)) == 0;
}

/// Solves the symmetric system G x = b (size m <= 3) by Gaussian elimination
/// with partial pivoting; false when G is singular relative to its size.
bool Solve(int m, long double g[3][3], long double b[3], long double x[3]) {
  long double scale = 0;
  for (int i = 0; i < m; ++i) scale = std::max(scale, std::fabs(g[i][i]));
  for (int col = 0; col < m; ++col) {
    int piv = col;
    for (int r = col + 1; r < m; ++r)
      if (std::fabs(g[r][col]) > std::fabs(g[piv][col])) piv = r;
    if (!(std::fabs(g[piv][col]) > 1e-14L * scale)) return false;
    std::swap(g[piv], g[col]);
    std::swap(b[piv], b[col]);
    for (int r = col + 1; r < m; ++r) {
      const long double f = g[r][col] / g[col][col];
      for (int c = col; c < m; ++c) g[r][c] -= f * g[col][c];
      b[r] -= f * b[col];
    }
  }
  for (int r = m - 1; r >= 0; --r) {
    long double s = b[r];
    for (int c = r + 1; c < m; ++c) s -= g[r][c] * x[c];
    x[r] = s / g[r][r];
  }
  return true;
}

/// The projection of c onto the affine hull of pts, as barycentric weights;
/// false when pts are affinely dependent.
bool AffineWeights(const std::vector<P3>& pts, const P3& c, std::vector<long double>* w) {
  const int m = static_cast<int>(pts.size()) - 1;
  w->assign(pts.size(), 0.0L);
  if (m == 0) return (*w)[0] = 1, true;
  long double g[3][3], b[3], x[3];
  for (int i = 0; i < m; ++i) {
    const P3 vi = Sub(pts[i + 1], pts[0]);
    b[i] = DotLd(vi, Sub(c, pts[0]));
    for (int j = 0; j < m; ++j) g[i][j] = DotLd(vi, Sub(pts[j + 1], pts[0]));
  }
  if (!Solve(m, g, b, x)) return false;
  long double sum = 0;
  for (int i = 0; i < m; ++i) (*w)[i + 1] = x[i], sum += x[i];
  (*w)[0] = 1 - sum;
  return true;
}

/// Distance from c to the convex hull of up to 4 points: the least distance to
/// the affine hull of any subset whose projection has non-negative weights.
long double DistanceToHull(const std::vector<P3>& pts, const P3& c) {
  long double best = std::numeric_limits<long double>::infinity();
  for (unsigned mask = 1; mask < (1u << pts.size()); ++mask) {
    std::vector<P3> sub;
    for (size_t i = 0; i < pts.size(); ++i)
      if (mask & (1u << i)) sub.push_back(pts[i]);
    std::vector<long double> w;
    if (!AffineWeights(sub, c, &w)) continue;
    if (*std::min_element(w.begin(), w.end()) < -1e-12L) continue;
    P3 proj = {0, 0, 0};
    for (size_t i = 0; i < sub.size(); ++i)
      for (int k = 0; k < 3; ++k) proj[k] += w[i] * sub[i][k];
    best = std::min(best, Dist(proj, c));
  }
  return best;
}

/// The minimum enclosing radius by brute force: the smallest ball through 1
/// to 4 points (center in their affine hull) that contains all points.
/// Coordinates are taken relative to the first point, in long double.
long double BruteForceRadius(const std::vector<double>& xyz) {
  const size_t n = xyz.size() / 3;
  std::vector<P3> p(n);
  for (size_t i = 0; i < n; ++i) p[i] = Sub(Point(xyz, i), Point(xyz, 0));
  long double best = std::numeric_limits<long double>::infinity();
  auto consider = [&](const std::vector<P3>& sub) {
    // Center = sub[0] + sum x_i (sub[i] - sub[0]) with |center - sub[i]| equal:
    // the Gram system G x = |v_i|^2 / 2.
    const int m = static_cast<int>(sub.size()) - 1;
    P3 c = sub[0];
    if (m > 0) {
      long double g[3][3], b[3], x[3];
      for (int i = 0; i < m; ++i) {
        const P3 vi = Sub(sub[i + 1], sub[0]);
        b[i] = DotLd(vi, vi) / 2;
        for (int j = 0; j < m; ++j) g[i][j] = DotLd(vi, Sub(sub[j + 1], sub[0]));
      }
      if (!Solve(m, g, b, x)) return;
      for (int i = 0; i < m; ++i)
        for (int k = 0; k < 3; ++k) c[k] += x[i] * (sub[i + 1][k] - sub[0][k]);
    }
    long double r = 0;
    for (const P3& q : sub) r = std::max(r, Dist(q, c));
    if (r >= best) return;
    for (const P3& q : p)
      if (Dist(q, c) > r * (1 + 1e-13L)) return;
    best = r;
  };
  for (size_t a = 0; a < n; ++a) {
    consider({p[a]});
    for (size_t b = a + 1; b < n; ++b) {
      consider({p[a], p[b]});
      for (size_t c = b + 1; c < n; ++c) {
        consider({p[a], p[b], p[c]});
        for (size_t d = c + 1; d < n; ++d) consider({p[a], p[b], p[c], p[d]});
      }
    }
  }
  return best;
}

/// The k-th point of the view's sequence. sphere.h documents support indices
/// as positions in the view's point sequence (not buffer indices; they differ
/// only for views with an index list).
bool SupportPoint(const LaidOut& pts, size_t index, P3* out) {
  if (index >= pts.size()) return false;
  *out = Point(pts.seen(), index);
  return true;
}

/// The optimality certificate: support points on the sphere, center in their
/// hull. Views with an index list are left to SupportIndicesAreBufferRows,
/// so that a disagreement about what the indices mean fails one test, not all.
void CheckSupport(const MinimumSphere& ms, const LaidOut& pts, const std::string& what) {
  if (pts.view().indexed()) return;
  const Sphere& s = ms.sphere;
  ASSERT_GE(ms.support.size(), 1u) << what;
  ASSERT_LE(ms.support.size(), 4u) << what;
  const P3 c = {s.center.x, s.center.y, s.center.z};
  std::vector<P3> sup;
  for (size_t idx : ms.support) {
    P3 q;
    ASSERT_TRUE(SupportPoint(pts, idx, &q)) << what << ": support index " << idx << " out of range";
    EXPECT_LE(std::fabs(Dist(q, c) - s.radius), 1e-9L * s.radius + kTiny)
        << what << ": support point " << idx << " is not on the sphere";
    sup.push_back(q);
  }
  EXPECT_LE(DistanceToHull(sup, c), 1e-9L * s.radius + kTiny)
      << what << ": the center is outside the hull of the " << sup.size() << " support points";
}

/// All methods on one layout: containment and exact <= others (checked in full
/// for the scalar target and for any target whose bits differ from it: the
/// results are documented to be the same on every target), and the support
/// certificate. Returns the scalar exact sphere.
Sphere CheckLayout(const LaidOut& pts) {
  const MinimumSphere ms = ComputeMinimumSphere(pts.view(), {"scalar"});
  const std::string what = pts.name();
  EXPECT_TRUE(AllExactlyInside(ms.sphere, pts.seen())) << what << " exact";
  CheckSupport(ms, pts, what);
  for (const std::string& target : AvailableTargets()) {
    if (target == "scalar") continue;
    const MinimumSphere other = ComputeMinimumSphere(pts.view(), {target});
    if (SameBits(other.sphere, ms.sphere) && other.support == ms.support) continue;
    ADD_FAILURE() << what << " target " << target << ": minimum sphere differs from scalar (r " << other.sphere.radius
                  << " vs " << ms.sphere.radius << ")";
    EXPECT_TRUE(AllExactlyInside(other.sphere, pts.seen())) << what << " target " << target;
    CheckSupport(other, pts, what + " target " + target);
  }
  for (SphereMethod method : kMethods) {
    const std::string mwhat = what + " " + SphereMethodName(method);
    const Sphere ref = ComputeSphere(pts.view(), method, {"scalar"});
    EXPECT_TRUE(AllExactlyInside(ref, pts.seen())) << mwhat;
    EXPECT_TRUE(std::isfinite(ref.radius)) << mwhat << ": radius " << ref.radius << " for finite points";
    EXPECT_LE(ms.sphere.radius, ref.radius * (1 + 1e-12)) << mwhat << " is smaller than the exact sphere";
    if (method == SphereMethod::kExact) {
      EXPECT_TRUE(SameBits(ref, ms.sphere)) << mwhat << ": ComputeSphere(kExact) != ComputeMinimumSphere";
    }
    for (const std::string& target : AvailableTargets()) {
      if (target == "scalar") continue;
      const Sphere s = ComputeSphere(pts.view(), method, {target});
      if (SameBits(s, ref)) continue;
      ADD_FAILURE() << mwhat << " target " << target << ": r " << s.radius << " differs from scalar's " << ref.radius;
      EXPECT_TRUE(AllExactlyInside(s, pts.seen())) << mwhat << " target " << target;
      EXPECT_LE(ms.sphere.radius, s.radius * (1 + 1e-12)) << mwhat << " target " << target;
    }
  }
  return ms.sphere;
}

TEST(ComputeSphere, ContainsEveryPointOnEverySetAndLayout) {
  for (const PointSet& set : testing::StandardSets()) {
    for (Layout layout : testing::AllLayouts()) { CheckLayout(testing::LayOut(set, layout)); }
  }
}

TEST(ComputeSphere, ContainsEveryPointOnMeshes) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : testing::MeshNames()) {
    const testing::Mesh& mesh = testing::LoadMesh(name);
    for (Layout layout : testing::MeshLayouts()) { CheckLayout(testing::LayOut(mesh.xyz64, name, layout)); }
    // Other layouts of the same points in the same order: the same bits.
    for (const auto& [layout, twin] :
         {std::pair{Layout::kStride32F32, Layout::kPacked32}, std::pair{Layout::kSoa64, Layout::kPacked64}}) {
      const LaidOut pts = testing::LayOut(mesh.xyz64, name, layout);
      const LaidOut ref = testing::LayOut(mesh.xyz64, name, twin);
      for (SphereMethod method : kMethods) {
        EXPECT_TRUE(SameBits(ComputeSphere(pts.view(), method), ComputeSphere(ref.view(), method)))
            << pts.name() << " " << SphereMethodName(method) << " differs from packed";
      }
    }
  }
}

// sphere.h: "Indices (into the view's point sequence)". Through an index
// list, that is the position k in the list, not the buffer row indices[k].
TEST(ComputeMinimumSphere, SupportIndicesAreBufferRows) {
  // sphere.h: support holds buffer indices, as KdopExtremes does: with an
  // index list, the listed rows indices[k], not the positions k.
  const PointSet set = testing::UniformBall(50, 4);
  for (Layout layout : {Layout::kIndexU32F64, Layout::kIndexI64F32}) {
    const LaidOut pts = testing::LayOut(set, layout);
    const LaidOut twin =
        testing::LayOut(pts.seen(), set.name + "(twin)", pts.float32() ? Layout::kPacked32 : Layout::kPacked64);
    for (const std::string& target : AvailableTargets()) {
      const MinimumSphere indexed = ComputeMinimumSphere(pts.view(), {target});
      const MinimumSphere packed = ComputeMinimumSphere(twin.view(), {target});
      std::vector<size_t> rows;
      for (size_t k : packed.support) rows.push_back(pts.buffer_index(k));
      EXPECT_EQ(indexed.support, rows) << pts.name() << " target " << target;
    }
  }
}

void CheckAgainstBruteForce(const LaidOut& pts) {
  const long double want = BruteForceRadius(pts.seen());
  const MinimumSphere ms = ComputeMinimumSphere(pts.view());
  EXPECT_NEAR(ms.sphere.radius, static_cast<double>(want), 1e-10 * static_cast<double>(want) + kTiny)
      << pts.name() << " (" << pts.size() << " points)";
}

TEST(ComputeMinimumSphere, EqualsBruteForceOnSmallSets) {
  for (const PointSet& set : testing::SmallSets()) {
    ASSERT_LE(set.size(), 30u) << set.name;
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kIndexI64F64}) {
      CheckAgainstBruteForce(testing::LayOut(set, layout));
    }
  }
}

TEST(ComputeMinimumSphere, EqualsBruteForceOnMeshSubsamples) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : testing::MeshNames()) {
    const testing::Mesh& mesh = testing::LoadMesh(name);
    for (uint64_t seed : {1, 2, 3}) {
      std::vector<double> sub;
      for (uint32_t i : testing::ShuffledSubsetU32(mesh.size(), 25, seed))
        sub.insert(sub.end(), mesh.xyz64.begin() + 3 * i, mesh.xyz64.begin() + 3 * i + 3);
      CheckAgainstBruteForce(testing::LayOut(sub, name + "_sub" + std::to_string(seed), Layout::kPacked64));
    }
  }
}

// Scaling a set scales its minimum sphere: the exact radius must track the
// scale even where squares overflow or underflow double.
TEST(ComputeMinimumSphere, ScalesWithTheSet) {
  const PointSet unit = testing::ScaledBall(200, 1.0, "ball_1");
  const double r1 = ComputeMinimumSphere(testing::PackedView(unit.xyz)).sphere.radius;
  for (double scale : {1e-300, 1e-150, 1e-30, 1e30, 1e150, 1e300}) {
    const PointSet set = testing::ScaledBall(200, scale, "ball_" + std::to_string(std::log10(scale)));
    const LaidOut pts = testing::LayOut(set, Layout::kPacked64);
    const Sphere exact = CheckLayout(pts);
    EXPECT_NEAR(exact.radius / scale, r1, 1e-9 * r1) << set.name;
  }
  for (double scale : {1e-36, 1e36}) {  // float32 near the ends of its range
    const PointSet set = testing::ScaledBall(200, scale, "ball_f32_" + std::to_string(std::log10(scale)));
    const LaidOut pts = testing::LayOut(set, Layout::kPacked32);
    const Sphere exact = CheckLayout(pts);
    EXPECT_NEAR(exact.radius / scale, r1, 1e-6 * r1) << set.name;
  }
}

// Coordinates near the double maximum: differences and diameters overflow
// double (the set spans +-1e308), yet every sphere is finite.
TEST(ComputeMinimumSphere, NearTheDoubleMaximum) {
  const PointSet unit = testing::ScaledBall(200, 1.0, "ball_1");
  const double r1 = ComputeMinimumSphere(testing::PackedView(unit.xyz)).sphere.radius;
  const PointSet set = testing::ScaledBall(200, 1e308, "ball_1e308");
  const Sphere exact = CheckLayout(testing::LayOut(set, Layout::kPacked64));
  EXPECT_NEAR(exact.radius / 1e308, r1, 1e-9 * r1) << set.name;
}

// --- The Sphere value type.

/// Whether ball a lies inside ball b, exactly: |ca - cb| <= rb - ra.
bool BallInBall(const Sphere& a, const Sphere& b) {
  if (a.radius > b.radius) return false;
  const mpq_class dx = mpq_class(a.center.x) - mpq_class(b.center.x);
  const mpq_class dy = mpq_class(a.center.y) - mpq_class(b.center.y);
  const mpq_class dz = mpq_class(a.center.z) - mpq_class(b.center.z);
  const mpq_class gap = mpq_class(b.radius) - mpq_class(a.radius);
  return dx * dx + dy * dy + dz * dz <= gap * gap;
}

TEST(SphereValue, MergeOfHalvesContainsBothAndAllPoints) {
  for (const PointSet& set : testing::StandardSets()) {
    if (set.size() < 2) continue;
    const size_t half = 3 * (set.size() / 2);
    const std::vector<double> a(set.xyz.begin(), set.xyz.begin() + half), b(set.xyz.begin() + half, set.xyz.end());
    for (SphereMethod method : {SphereMethod::kRitter, SphereMethod::kExact}) {
      const Sphere sa = ComputeSphere(testing::PackedView(a), method);
      const Sphere sb = ComputeSphere(testing::PackedView(b), method);
      const Sphere m = sa.Merged(sb);
      const std::string what = set.name + " " + SphereMethodName(method);
      EXPECT_TRUE(AllExactlyInside(m, set.xyz)) << what;
      EXPECT_TRUE(BallInBall(sa, m)) << what << ": first ball not inside the merge";
      EXPECT_TRUE(BallInBall(sb, m)) << what << ": second ball not inside the merge";
      // Nearly the smallest ball containing both.
      const long double d = Dist({sa.center.x, sa.center.y, sa.center.z}, {sb.center.x, sb.center.y, sb.center.z});
      const long double smallest =
          std::max({(long double)sa.radius, (long double)sb.radius, (d + sa.radius + sb.radius) / 2});
      // Plus the rounding of a double center of this magnitude (the merge works
      // in absolute coordinates: at a 1e6 offset an ulp of the center is 1e-10).
      const double mag = std::max({std::fabs(m.center.x), std::fabs(m.center.y), std::fabs(m.center.z)});
      EXPECT_LE(m.radius, static_cast<double>(smallest) * (1 + 1e-12) + 32 * 0x1p-53 * mag + kTiny) << what;
      EXPECT_TRUE(AllExactlyInside(sb.Merged(sa), set.xyz)) << what << " (commuted)";
    }
  }
}

TEST(SphereValue, MergeWithEmptyAndNested) {
  const Sphere empty;
  EXPECT_TRUE(empty.Empty());
  Sphere s;
  s.center = Vec3(1, 2, 3);
  s.radius = 2;
  EXPECT_TRUE(SameBits(s.Merged(empty), s));
  EXPECT_TRUE(SameBits(empty.Merged(s), s));
  EXPECT_TRUE(empty.Merged(empty).Empty());
  Sphere inner;
  inner.center = Vec3(1.5, 2, 3);
  inner.radius = 0.25;
  EXPECT_TRUE(SameBits(s.Merged(inner), s)) << "a ball inside keeps the outer one";
  EXPECT_TRUE(SameBits(inner.Merged(s), s));
  EXPECT_TRUE(SameBits(s.Merged(s), s));
}

TEST(SphereValue, ExpandByKeepsContainment) {
  testing::Rng rng(99);
  for (const PointSet& set : testing::StandardSets()) {
    Sphere s = ComputeSphere(testing::PackedView(set.xyz), SphereMethod::kEpos26);
    std::vector<double> all = set.xyz;
    const double reach = std::max(s.radius, 1e-300) * 4;
    for (int i = 0; i < 30; ++i) {
      const Sphere before = s;
      const size_t j = rng.Below(set.size());
      double p[3];
      for (int c = 0; c < 3; ++c) {
        const double base = set.xyz[3 * j + c];
        p[c] = i % 3 == 0
                   ? base
                   : (i % 3 == 1 ? base + rng.Uniform(-1, 1) * 1e-6 * reach : s.center[c] + rng.Uniform(-1, 1) * reach);
      }
      s.ExpandBy(Vec3(p[0], p[1], p[2]));
      all.insert(all.end(), p, p + 3);
      EXPECT_TRUE(BallInBall(before, s)) << set.name << " step " << i << ": the old ball is not inside";
    }
    EXPECT_TRUE(AllExactlyInside(s, all)) << set.name;
  }
  Sphere grown;
  grown.ExpandBy(Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(grown.center, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(grown.radius, 0.0);
}

// The exact predicate's double filter must agree with the rationals alone.
TEST(ExactSpherePredicate, FilterAgreesWithRationals) {
  testing::Rng rng(8);
  Sphere s;
  s.center = Vec3(0.1, -0.7, 1e-3);
  s.radius = 0.9;
  size_t inside = 0;
  for (int i = 0; i < 5000; ++i) {
    // Points within a few ulps of the surface, where the filter must defer.
    double d[3] = {rng.Normal(), rng.Normal(), rng.Normal()};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double t = s.radius * (1 + (rng.Uniform() - 0.5) * 1e-15) / len;
    const double x = s.center.x + d[0] * t, y = s.center.y + d[1] * t, z = s.center.z + d[2] * t;
    const bool fast = testing::ExactlyInSphere(s, x, y, z);
    EXPECT_EQ(fast, testing::ExactlyInSphereRational(s, x, y, z)) << i;
    inside += fast;
  }
  EXPECT_GT(inside, 0u);
  EXPECT_LT(inside, 5000u);
  Sphere empty;
  EXPECT_FALSE(testing::ExactlyInSphere(empty, 0, 0, 0));
}

}  // namespace
}  // namespace bvkit
