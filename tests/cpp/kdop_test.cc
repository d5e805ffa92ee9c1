// ComputeKdop / ComputeKdopExtremes and the Kdop value type.
//
// Three properties, on every normal set, point set, layout and target:
//  * containment: every point satisfies every slab exactly (testing/exact.h);
//  * tightness: each bound is within the rounding the guarantee costs of the
//    true extreme projection onto the returned unit normal (long double brute force);
//  * determinism: argmin/argmax are the first points, in view order, that
//    attain the extremes of the projection as the library evaluates it, and
//    every layout and target gives the same bits for the same points.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/compute.h"
#include "bvkit/errors.h"
#include "bvkit/kdop.h"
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

constexpr double kU = 0x1p-53;

struct NamedNormals {
  std::string name;
  NormalSet set;
};

/// Ten random directions (seeded).
NormalSet RandomCustomSet() {
  testing::Rng rng(4242);
  std::vector<Vec3> dirs;
  for (int i = 0; i < 10; ++i) dirs.emplace_back(rng.Normal(), rng.Normal(), rng.Normal());
  return NormalSet::Custom(dirs.data(), dirs.size());
}

/// Directions that stress the evaluation: exact axes (negative ones too),
/// near-axes, and a direction given unnormalised.
NormalSet EdgeCaseCustomSet() {
  const std::vector<Vec3> dirs = {{0, -1, 0}, {1, 1e-20, 0}, {0.3, -0.4, 1e-3}, {-2, 0, 0}, {1, -1, 1}};
  return NormalSet::Custom(dirs.data(), dirs.size());
}

std::vector<NamedNormals> AllNormalSets() {
  std::vector<NamedNormals> out;
  for (int k : {6, 14, 18, 26, 98}) out.push_back({"k" + std::to_string(k), NormalSet::Fixed(k)});
  out.push_back({"custom_random", RandomCustomSet()});
  out.push_back({"custom_edge", EdgeCaseCustomSet()});
  return out;
}

/// Directions that are not axes in double but become axes when rounded to
/// float (1e-50 -> 0): for float32 input the evaluation vector is an axis.
NamedNormals FloatAxisCustomSet() {
  const std::vector<Vec3> dirs = {{1, 0, 1e-50}, {1e-60, -1, 0}, {0.5, 0.5, 0.5}};
  return {"custom_float_axis", NormalSet::Custom(dirs.data(), dirs.size())};
}

/// Largest AABB side and largest |coordinate| of packed xyz.
void Measure(const std::vector<double>& xyz, double* extent, double* magnitude) {
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = xyz[c];
  *magnitude = 0.0;
  for (size_t i = 0; i < xyz.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], xyz[i]);
    hi[i % 3] = std::max(hi[i % 3], xyz[i]);
    *magnitude = std::max(*magnitude, std::fabs(xyz[i]));
  }
  // In long double: hi - lo overflows double for sets spanning +-1e308.
  const long double side =
      std::max({(long double)hi[0] - lo[0], (long double)hi[1] - lo[1], (long double)hi[2] - lo[2]});
  *extent = static_cast<double>(std::min(side, (long double)std::numeric_limits<double>::max()));
}

/// How far a bound may sit outside the true extreme: the input precision's
/// rounding relative to the set's size (1e-5 float32, 1e-12 float64), plus
/// the double rounding of terms of the size of the coordinates themselves
/// (the local origin's projection), which even a zero-size set pays.
double Tolerance(const std::vector<double>& xyz, bool float32) {
  double extent, magnitude;
  Measure(xyz, &extent, &magnitude);
  return (float32 ? 1e-5 : 1e-12) * extent + 64 * kU * magnitude + 16 * std::numeric_limits<double>::denorm_min();
}

long double ProjectLd(const Vec3& n, const double* p) {
  return (long double)n.x * p[0] + (long double)n.y * p[1] + (long double)n.z * p[2];
}

/// The true extreme projections onto the unit normals (long double brute force).
struct TrueExtents {
  std::vector<long double> lo, hi;
};

TrueExtents BruteExtents(const NormalSet& normals, const std::vector<double>& xyz) {
  TrueExtents t;
  for (const Vec3& n : normals.unit()) {
    long double lo = std::numeric_limits<long double>::infinity(), hi = -lo;
    for (size_t i = 0; 3 * i < xyz.size(); ++i) {
      const long double f = ProjectLd(n, &xyz[3 * i]);
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
    t.lo.push_back(lo);
    t.hi.push_back(hi);
  }
  return t;
}

/// Checks that kdop contains every point exactly and is within tol of the truth.
void CheckContainsAndTight(const Kdop& kdop, const NormalSet& normals, const std::vector<double>& xyz,
                           const TrueExtents& truth, double tol, const std::string& what) {
  ASSERT_EQ(kdop.normals, normals.unit()) << what;
  ASSERT_EQ(kdop.lo.size(), normals.size()) << what;
  ASSERT_EQ(kdop.hi.size(), normals.size()) << what;
  EXPECT_TRUE(AllExactlyInside(kdop, xyz)) << what;
  for (size_t d = 0; d < normals.size(); ++d) {
    EXPECT_LE(static_cast<double>(truth.lo[d] - kdop.lo[d]), tol)
        << what << " slab " << d << ": lo " << kdop.lo[d] << ", true " << static_cast<double>(truth.lo[d]);
    EXPECT_LE(static_cast<double>(kdop.hi[d] - truth.hi[d]), tol)
        << what << " slab " << d << ": hi " << kdop.hi[d] << ", true " << static_cast<double>(truth.hi[d]);
  }
}

bool SameBits(const Kdop& a, const Kdop& b) {
  auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), 8 * x.size()) == 0);
  };
  return a.normals == b.normals && same(a.lo, b.lo) && same(a.hi, b.hi);
}

/// Stops the compiler from contracting a * b + c into an FMA, so that the
/// expression below rounds like the library's (built with -ffp-contract=off).
/// Contraction needs FMA instructions, so only then is the (slow) barrier used.
template <typename T>
T NoContract(T v) {
#if defined(__FMA__) || defined(__FP_FAST_FMA) || defined(__FP_FAST_FMAF)
  volatile T keep = v;
  return keep;
#else
  return v;
#endif
}

/// The projection exactly as the library evaluates it (src/reference/
/// kdop_reference.cc): in the input precision T, fl(fl(a*x + b*y) + c*z) with
/// the evaluation vector rounded to T, on raw coordinates for axis directions
/// and on p - origin (rounded in T) otherwise, origin = the view's first point.
/// For the integer normals this equals the library's skipped-zero-term form:
/// products by 0, +-1, +-2 are exact.
template <typename T>
T LibraryProjection(const T a, const T b, const T c, bool axis, const T* p, const T* o) {
  T x = p[0], y = p[1], z = p[2];
  if (!axis) x = NoContract<T>(x - o[0]), y = NoContract<T>(y - o[1]), z = NoContract<T>(z - o[2]);
  return NoContract<T>(NoContract<T>(a * x) + NoContract<T>(b * y)) + NoContract<T>(c * z);
}

/// Whether the library treats direction e as an axis (kdop_raw.h's IsAxis).
bool IsAxisDirection(const Vec3& e) {
  const int zeros = (e.x == 0.0) + (e.y == 0.0) + (e.z == 0.0);
  const double s = e.x + e.y + e.z;
  return zeros == 2 && (s == 1.0 || s == -1.0);
}

/// Expected argmin / argmax: buffer indices of the first points in view
/// order attaining the extremes of the library's projections.
struct ExpectedExtremes {
  std::vector<size_t> argmin, argmax;
};

/// The library's projections in T of the points scaled by 2^-scale_exp.
template <typename T>
ExpectedExtremes ExpectedExtremesT(const NormalSet& normals, const LaidOut& pts, int scale_exp) {
  const std::vector<double>& seen = pts.seen();
  std::vector<T> p(seen.begin(), seen.end());  // exact: seen holds T values (or T is double)
  for (T& v : p) v = std::ldexp(v, -scale_exp);
  ExpectedExtremes out;
  for (const Vec3& e : normals.eval()) {
    const T a = static_cast<T>(e.x), b = static_cast<T>(e.y), c = static_cast<T>(e.z);
    const bool axis = IsAxisDirection(e);
    T lo = std::numeric_limits<T>::infinity(), hi = -lo;
    size_t kmin = 0, kmax = 0;
    for (size_t k = 0; 3 * k < p.size(); ++k) {
      const T f = LibraryProjection<T>(a, b, c, axis, &p[3 * k], &p[0]);
      // Strict comparisons: the first of equal extremes stays.
      if (f < lo) lo = f, kmin = k;
      if (f > hi) hi = f, kmax = k;
    }
    out.argmin.push_back(pts.buffer_index(kmin));
    out.argmax.push_back(pts.buffer_index(kmax));
  }
  return out;
}

/// When a coordinate exceeds the precision's maximum / 16 (projections could
/// overflow), the library evaluates the whole k-DOP in double, on the points
/// scaled by 2^-8 for float64 input (kdop_raw.h, NeedsWidePass); so does this
/// oracle.
ExpectedExtremes ExpectedFor(const NormalSet& normals, const LaidOut& pts) {
  double m = 0.0;
  for (double v : pts.seen()) m = std::max(m, std::fabs(v));
  const double limit =
      (pts.float32() ? double(std::numeric_limits<float>::max()) : std::numeric_limits<double>::max()) / 16;
  if (m <= limit) {
    return pts.float32() ? ExpectedExtremesT<float>(normals, pts, 0) : ExpectedExtremesT<double>(normals, pts, 0);
  }
  return ExpectedExtremesT<double>(normals, pts, pts.float32() ? 0 : 8);
}

void CheckExtremes(const KdopExtremes& ex, const ExpectedExtremes& want, const std::string& what) {
  ASSERT_EQ(ex.argmin.size(), want.argmin.size()) << what;
  ASSERT_EQ(ex.argmax.size(), want.argmax.size()) << what;
  for (size_t d = 0; d < want.argmin.size(); ++d) {
    EXPECT_EQ(ex.argmin[d], want.argmin[d]) << what << " direction " << d;
    EXPECT_EQ(ex.argmax[d], want.argmax[d]) << what << " direction " << d;
  }
}

/// Everything for one layout and normal set, on every target: containment and
/// tightness (checked in full for the scalar result and for any target whose
/// bits differ from it), bit-equality across targets, and the extremes.
/// Returns the scalar target's Kdop.
Kdop CheckLayout(const LaidOut& pts, const NamedNormals& normals, const TrueExtents& truth,
                 bool check_extremes = true) {
  const double tol = Tolerance(pts.seen(), pts.float32());
  Kdop reference;
  ExpectedExtremes want;
  if (check_extremes) want = ExpectedFor(normals.set, pts);
  for (const std::string& target : AvailableTargets()) {
    const std::string what = pts.name() + " " + normals.name + " target " + target;
    Options options;
    options.target = target;
    const Kdop kdop = ComputeKdop(pts.view(), normals.set, options);
    if (target == "scalar") {
      reference = kdop;
      CheckContainsAndTight(kdop, normals.set, pts.seen(), truth, tol, what);
    } else if (!SameBits(kdop, reference)) {
      ADD_FAILURE() << what << ": differs from the scalar target";
      CheckContainsAndTight(kdop, normals.set, pts.seen(), truth, tol, what);
    }
    if (!check_extremes) continue;
    const KdopExtremes ex = ComputeKdopExtremes(pts.view(), normals.set, options);
    EXPECT_TRUE(SameBits(ex.kdop, kdop)) << what << ": ComputeKdopExtremes' k-DOP differs from ComputeKdop";
    CheckExtremes(ex, want, what);
  }
  return reference;
}

Kdop CheckLayout(const LaidOut& pts, const NamedNormals& normals) {
  return CheckLayout(pts, normals, BruteExtents(normals.set, pts.seen()));
}

/// The same points, in the same order, packed in the same precision.
LaidOut PackedTwin(const LaidOut& pts, const std::string& set_name) {
  return testing::LayOut(pts.seen(), set_name + "(twin)", pts.float32() ? Layout::kPacked32 : Layout::kPacked64);
}

TEST(ComputeKdop, ContainsTightAndDeterministicOnEverySetAndLayout) {
  for (const NamedNormals& normals : AllNormalSets()) {
    for (const PointSet& set : testing::StandardSets()) {
      // The true extents depend on the set and the precision, not the layout.
      const TrueExtents truth32 = BruteExtents(normals.set, testing::LayOut(set, Layout::kPacked32).seen());
      const TrueExtents truth64 = BruteExtents(normals.set, set.xyz);
      for (Layout layout : testing::AllLayouts()) {
        const LaidOut pts = testing::LayOut(set, layout);
        const Kdop kdop = CheckLayout(pts, normals, pts.float32() ? truth32 : truth64);
        // Bit-identical to the packed layout of the same points in the same order.
        const LaidOut twin = PackedTwin(pts, set.name);
        EXPECT_TRUE(SameBits(ComputeKdop(twin.view(), normals.set, {"scalar"}), kdop))
            << pts.name() << " " << normals.name << " differs from packed";
      }
    }
  }
}

// Meshes are big: the full checks run on the packed layouts and on an index
// list (its order differs); the other layouts must give the same bits as the
// packed layout of the same precision, which makes their checks redundant.
TEST(ComputeKdop, ContainsAndTightOnMeshes) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : testing::MeshNames()) {
    const testing::Mesh& mesh = testing::LoadMesh(name);
    const LaidOut packed32 = testing::LayOut(mesh.xyz64, name, Layout::kPacked32);
    const LaidOut packed64 = testing::LayOut(mesh.xyz64, name, Layout::kPacked64);
    const LaidOut indexed = testing::LayOut(mesh.xyz64, name, Layout::kIndexU32F32);
    for (const NamedNormals& normals : AllNormalSets()) {
      const TrueExtents truth32 = BruteExtents(normals.set, packed32.seen());
      const Kdop k32 = CheckLayout(packed32, normals, truth32);
      const Kdop k64 = CheckLayout(packed64, normals, BruteExtents(normals.set, packed64.seen()));
      CheckLayout(indexed, normals, truth32);
      for (Layout layout : {Layout::kStride32F32, Layout::kSoa64}) {
        const LaidOut pts = testing::LayOut(mesh.xyz64, name, layout);
        EXPECT_TRUE(SameBits(ComputeKdop(pts.view(), normals.set), pts.float32() ? k32 : k64))
            << pts.name() << " " << normals.name << " differs from packed";
      }
    }
  }
}

// The lattice has many points on each extreme plane of every direction:
// the reported extreme must be the first of them in view order.
TEST(ComputeKdopExtremes, TiesGoToTheEarliestPoint) {
  const PointSet lattice = testing::Lattice(8);
  const NormalSet k98 = NormalSet::Fixed(98);
  // The set must actually tie: count points on the (1,0,0) min plane.
  size_t ties = 0;
  for (size_t i = 0; i < lattice.size(); ++i) ties += lattice.xyz[3 * i] == 0.0;
  ASSERT_EQ(ties, 64u);
  for (Layout layout : testing::AllLayouts()) {
    const LaidOut pts = testing::LayOut(lattice, layout);
    for (const std::string& target : AvailableTargets()) {
      Options options;
      options.target = target;
      const KdopExtremes ex = ComputeKdopExtremes(pts.view(), k98, options);
      CheckExtremes(ex, ExpectedFor(k98, pts), pts.name() + " target " + target);
    }
  }
  // In grid order (x slowest) the first point of each axis' min plane is the origin.
  const KdopExtremes ex = ComputeKdopExtremes(testing::PackedView(lattice.xyz), k98);
  EXPECT_EQ(ex.argmin[0], 0u);
  EXPECT_EQ(ex.argmin[1], 0u);
  EXPECT_EQ(ex.argmin[2], 0u);
  EXPECT_EQ(ex.argmax[2], 7u) << "(0, 0, 7) is the first point with z = 7";
}

// A custom direction that rounds to an axis in float must be evaluated
// consistently: the kernel and the finishing step must agree on whether the
// projection was taken on raw coordinates or relative to the local origin.
TEST(ComputeKdop, CustomDirectionThatIsAnAxisOnlyInFloat) {
  const NamedNormals normals = FloatAxisCustomSet();
  for (const PointSet& set : {testing::UniformCube(100), testing::Offset1e6(100), testing::TwoPoints()}) {
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kIndexU32F32}) {
      CheckLayout(testing::LayOut(set, layout), normals);
    }
  }
}

// Sizes around every plausible lane count, with the unique extreme last.
TEST(ComputeKdop, ExtremeInTheTail) {
  const NormalSet k26 = NormalSet::Fixed(26);
  for (size_t n = 1; n <= 70; ++n) {
    PointSet set = testing::UniformCube(n, 900 + n);
    set.xyz[3 * (n - 1)] = 3.0, set.xyz[3 * (n - 1) + 1] = 3.0, set.xyz[3 * (n - 1) + 2] = 3.0;
    set.name = "tail" + std::to_string(n);
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kStride16F32, Layout::kIndexI64F32}) {
      CheckLayout(testing::LayOut(set, layout), {"k26", k26});
    }
  }
}

// Magnitudes near the ends of the double range, where squares and sums overflow
// or underflow (float32 cannot hold them, so these are float64 only).
TEST(ComputeKdop, ExtremeMagnitudesFloat64) {
  for (double scale : {1e-300, 1e-150, 1e150, 1e300}) {
    const PointSet set = testing::ScaledBall(200, scale, "ball_" + std::to_string(std::log10(scale)));
    for (const NamedNormals& normals : AllNormalSets()) {
      CheckLayout(testing::LayOut(set, Layout::kPacked64), normals);
    }
  }
}

TEST(ComputeKdop, ExtremeMagnitudesFloat32) {
  for (double scale : {1e-36, 1e36}) {
    const PointSet set = testing::ScaledBall(200, scale, "ball_" + std::to_string(std::log10(scale)));
    for (const NamedNormals& normals : AllNormalSets()) {
      CheckLayout(testing::LayOut(set, Layout::kPacked32), normals);
    }
  }
}

// Valid finite input whose projections overflow the input precision
// ((2, 2, 1) . (p - o) reaches 10 max|p|). Float32 sets near the float maximum
// must still give finite, tight bounds (e.g. by evaluating in double).
TEST(ComputeKdop, FloatProjectionsThatOverflow) {
  const PointSet set = testing::ScaledBall(100, 2e38, "ball_2e38");
  for (const NamedNormals& normals : AllNormalSets()) CheckLayout(testing::LayOut(set, Layout::kPacked32), normals);
}

// The same for float64 sets near the double maximum. Containment is the
// guarantee and is checked on its own; tightness (finite bounds) after it.
TEST(ComputeKdop, ContainsWhenDoubleProjectionsOverflow) {
  const PointSet set = testing::ScaledBall(100, 1e308, "ball_1e308");
  for (const NamedNormals& normals : AllNormalSets()) {
    for (const std::string& target : AvailableTargets()) {
      const Kdop kdop = ComputeKdop(testing::PackedView(set.xyz), normals.set, {target});
      EXPECT_TRUE(AllExactlyInside(kdop, set.xyz)) << set.name << " " << normals.name << " target " << target;
    }
  }
}

TEST(ComputeKdop, TightWhenDoubleProjectionsOverflow) {
  const PointSet set = testing::ScaledBall(100, 1e308, "ball_1e308");
  for (const NamedNormals& normals : AllNormalSets()) CheckLayout(testing::LayOut(set, Layout::kPacked64), normals);
}

// Each half has its own local origin, so the merged bounds may differ from the
// whole's by outward rounding, never by more than the tightness tolerance.
TEST(KdopValue, MergeOfHalves) {
  for (const NamedNormals& normals : AllNormalSets()) {
    for (const PointSet& set : testing::StandardSets()) {
      if (set.size() < 2) continue;
      for (bool f32 : {true, false}) {
        const std::vector<double> xyz = f32 ? testing::LayOut(set, Layout::kPacked32).seen() : set.xyz;
        const size_t half = 3 * (set.size() / 2);
        const std::vector<double> a(xyz.begin(), xyz.begin() + half), b(xyz.begin() + half, xyz.end());
        auto kdop_of = [&](const std::vector<double>& v) {
          return f32 ? ComputeKdop(testing::PackedView(testing::ToFloat32(v)), normals.set)
                     : ComputeKdop(testing::PackedView(v), normals.set);
        };
        const Kdop whole = kdop_of(xyz), merged = kdop_of(a).Merged(kdop_of(b));
        const std::string what = set.name + " " + normals.name + (f32 ? " f32" : " f64");
        EXPECT_TRUE(AllExactlyInside(merged, xyz)) << what;
        const double tol = Tolerance(xyz, f32);
        for (size_t d = 0; d < normals.set.size(); ++d) {
          EXPECT_NEAR(merged.lo[d], whole.lo[d], tol) << what << " slab " << d;
          EXPECT_NEAR(merged.hi[d], whole.hi[d], tol) << what << " slab " << d;
        }
        EXPECT_TRUE(SameBits(whole.Merged(whole), whole)) << what << " (idempotent)";
      }
    }
  }
}

TEST(KdopValue, MergeRejectsDifferentNormals) {
  const std::vector<double> xyz = {0, 0, 0, 1, 2, 3};
  Kdop a = ComputeKdop(testing::PackedView(xyz), NormalSet::Fixed(14));
  const Kdop b = ComputeKdop(testing::PackedView(xyz), NormalSet::Fixed(26));
  EXPECT_THROW(a.Merge(b), InputError);
}

TEST(KdopValue, ExpandByKeepsContainment) {
  testing::Rng rng(31337);
  for (const NamedNormals& normals : AllNormalSets()) {
    for (const PointSet& set : testing::StandardSets()) {
      Kdop kdop = ComputeKdop(testing::PackedView(set.xyz), normals.set);
      std::vector<double> all = set.xyz;
      double extent, magnitude;
      Measure(set.xyz, &extent, &magnitude);
      const double reach = std::max(extent, magnitude) + 1.0;
      for (int i = 0; i < 20; ++i) {
        const Kdop before = kdop;
        // Points near the set, far from it, and exact copies of set points.
        double p[3];
        const size_t j = rng.Below(set.size());
        for (int c = 0; c < 3; ++c) {
          const double base = set.xyz[3 * j + c];
          p[c] =
              i % 3 == 0 ? base : (i % 3 == 1 ? base + rng.Uniform(-1, 1) * 1e-3 * reach : rng.Uniform(-3, 3) * reach);
        }
        kdop.ExpandBy(Vec3(p[0], p[1], p[2]));
        all.insert(all.end(), p, p + 3);
        for (size_t d = 0; d < kdop.lo.size(); ++d) {
          EXPECT_LE(kdop.lo[d], before.lo[d]) << set.name << " slab " << d << ": ExpandBy shrank lo";
          EXPECT_GE(kdop.hi[d], before.hi[d]) << set.name << " slab " << d << ": ExpandBy shrank hi";
        }
      }
      EXPECT_TRUE(AllExactlyInside(kdop, all)) << set.name << " " << normals.name;
    }
  }
}

// The exact predicate's double filter must agree with the rationals alone.
TEST(ExactKdopPredicate, FilterAgreesWithRationals) {
  testing::Rng rng(5);
  const PointSet set = testing::Gaussian(300);
  const Kdop kdop = ComputeKdop(testing::PackedView(set.xyz), NormalSet::Fixed(26));
  size_t inside = 0;
  for (int i = 0; i < 3000; ++i) {
    double p[3];
    const size_t j = rng.Below(set.size());
    for (int c = 0; c < 3; ++c) p[c] = set.xyz[3 * j + c] * (1.0 + (rng.Uniform() - 0.5) * 1e-14);
    const bool fast = testing::ExactlyInKdop(kdop, p[0], p[1], p[2]);
    EXPECT_EQ(fast, testing::ExactlyInKdopRational(kdop, p[0], p[1], p[2])) << i;
    inside += fast;
  }
  EXPECT_GT(inside, 0u);
  // A point exactly on a bound is inside; one ulp beyond it is not.
  Kdop axis = ComputeKdop(testing::PackedView(std::vector<double>{0, 0, 0, 1, 1, 1}), NormalSet::Fixed(6));
  EXPECT_TRUE(testing::ExactlyInKdop(axis, 1, 1, 1));
  EXPECT_FALSE(testing::ExactlyInKdop(axis, std::nextafter(1.0, 2.0), 1, 1));
}

}  // namespace
}  // namespace bvkit
