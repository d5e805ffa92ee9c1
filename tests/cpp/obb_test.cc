// Oriented boxes (bvkit/obb.h): exact containment in both forms, the axis
// rule, order invariance, identical results on every target, thread count and
// layout, the batch, and bad input.
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/bvkit.h"
#include "kernels/kdop_kernels.h"
#include "kernels/obb_kernels.h"
#include "reference/reference.h"
#include "testing/exact.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

const ObbMethod kMethods[] = {ObbMethod::kDito14, ObbMethod::kDito26, ObbMethod::kPca, ObbMethod::kAabb,
                              ObbMethod::kMinimal};

std::string Name(ObbMethod m) { return ObbMethodName(m); }

Kdop SlabsOf(const Obb& obb) {
  Kdop k;
  k.normals.assign(obb.axes.begin(), obb.axes.end());
  k.lo.assign(obb.lo.begin(), obb.lo.end());
  k.hi.assign(obb.hi.begin(), obb.hi.end());
  return k;
}

void ExpectValidObb(const Obb& obb, const std::vector<double>& seen, const std::string& what) {
  SCOPED_TRACE(what);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) { EXPECT_NEAR(Dot(obb.axes[i], obb.axes[j]), i == j ? 1.0 : 0.0, 1e-14) << i << j; }
    EXPECT_GE(obb.half_extents[i], 0.0);
  }
  EXPECT_GT(Dot(Cross(obb.axes[0], obb.axes[1]), obb.axes[2]), 0.5);  // right-handed
  // The axis rule: decreasing extent, first two signed by their largest component.
  EXPECT_GE(obb.hi[0] - obb.lo[0], obb.hi[1] - obb.lo[1]);
  EXPECT_GE(obb.hi[1] - obb.lo[1], obb.hi[2] - obb.lo[2]);
  for (int i = 0; i < 2; ++i) {
    int c = 0;
    for (int j = 1; j < 3; ++j) {
      if (std::fabs(obb.axes[i][j]) > std::fabs(obb.axes[i][c])) c = j;
    }
    EXPECT_GT(obb.axes[i][c], 0.0) << "axis " << i;
  }
  EXPECT_TRUE(AllExactlyInside(SlabsOf(obb), seen));
  EXPECT_TRUE(FrameContainsExactly(obb, seen));
}

TEST(Obb, ParsesMethodNames) {
  for (ObbMethod m : kMethods) EXPECT_EQ(ParseObbMethod(ObbMethodName(m)), m);
  EXPECT_THROW(ParseObbMethod("dito98"), InputError);
}

TEST(Obb, ContainsEveryPointExactlyOnEverySet) {
  for (const PointSet& set : StandardSets()) {
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kIndexI64F32}) {
      const LaidOut laid = LayOut(set, layout);
      for (ObbMethod m : kMethods) {
        ExpectValidObb(ComputeObb(laid.view(), m), laid.seen(), laid.name() + "/" + Name(m));
      }
    }
  }
}

TEST(Obb, FarFromTheOriginAndHugeOrTinyCoordinates) {
  std::vector<PointSet> sets = {Offset1e6(500), ScaledBall(300, 1e30, "ball1e30"), ScaledBall(300, 1e-30, "ball1e-30")};
  PointSet huge{"near_double_max", {}};
  Rng rng(7);
  for (int i = 0; i < 100; ++i) {
    for (int c = 0; c < 3; ++c) huge.xyz.push_back(rng.Uniform(-1.0, 1.0) * 1.5e308);
  }
  sets.push_back(huge);
  for (const PointSet& set : sets) {
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64}) {
      if (layout == Layout::kPacked32 && set.name == "near_double_max") continue;  // not a float
      const LaidOut laid = LayOut(set, layout);
      for (ObbMethod m : kMethods) {
        const Obb obb = ComputeObb(laid.view(), m);
        SCOPED_TRACE(laid.name() + "/" + Name(m));
        EXPECT_TRUE(AllExactlyInside(SlabsOf(obb), laid.seen()));
        if (std::isfinite(obb.half_extents.x)) EXPECT_TRUE(FrameContainsExactly(obb, laid.seen()));
      }
    }
  }
}

TEST(Obb, DegenerateSetsGiveZeroExtentWhereThereIsNone) {
  const Obb one = ComputeObb(PackedView(SinglePoint().xyz), ObbMethod::kDito26);
  const Obb equal = ComputeObb(PackedView(AllEqual(50).xyz), ObbMethod::kDito26);
  for (const Obb& o : {one, equal}) {
    for (int i = 0; i < 3; ++i) EXPECT_LE(o.half_extents[i], 1e-300 + 1e-15 * std::fabs(o.center[i]) + 1e-12);
  }
  // Collinear along (1, 2, 3): the first axis follows the line.
  std::vector<double> line;
  for (int i = 0; i < 40; ++i) line.insert(line.end(), {1.0 * i, 2.0 * i, 3.0 * i});
  const Obb l = ComputeObb(PackedView(line), ObbMethod::kDito26);
  EXPECT_NEAR(std::fabs(Dot(l.axes[0], Vec3(1, 2, 3))) / std::sqrt(14.0), 1.0, 1e-12);
  EXPECT_LT(l.half_extents[1], 1e-12);
  EXPECT_LT(l.half_extents[2], 1e-12);
}

TEST(Obb, RotatedBoxIsFoundTightly) {
  // The corners and a lattice of a rotated box: DiTO recovers the box.
  const double c = std::cos(0.3), s = std::sin(0.3);
  std::vector<double> xyz;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      for (int k = 0; k <= 4; ++k) {
        const double x = 4.0 * i, y = 2.0 * j, z = 1.0 * k;
        xyz.insert(xyz.end(), {c * x - s * y, s * x + c * y, z});
      }
    }
  }
  for (ObbMethod m : {ObbMethod::kDito14, ObbMethod::kDito26}) {
    const Obb obb = ComputeObb(PackedView(xyz), m);
    EXPECT_NEAR(obb.Volume(), 16.0 * 8.0 * 4.0, 1e-9) << Name(m);
  }
  EXPECT_GT(ComputeObb(PackedView(xyz), ObbMethod::kAabb).Volume(), 16.0 * 8.0 * 4.0 * 1.1);
}

TEST(Obb, SameBoxForAnyOrderOfThePoints) {
  std::vector<PointSet> sets = StandardSets();
  sets.push_back(Lattice(6));
  for (const PointSet& set : sets) {
    const size_t n = set.size();
    for (uint64_t seed : {1u, 2u}) {
      const std::vector<int64_t> perm = ShuffledSubsetI64(n, n, seed);
      std::vector<double> shuffled;
      for (int64_t k : perm) shuffled.insert(shuffled.end(), &set.xyz[3 * k], &set.xyz[3 * k + 3]);
      std::vector<double> reversed;
      for (size_t k = n; k-- > 0;) reversed.insert(reversed.end(), &set.xyz[3 * k], &set.xyz[3 * k + 3]);
      for (ObbMethod m : {ObbMethod::kDito14, ObbMethod::kDito26, ObbMethod::kAabb, ObbMethod::kMinimal}) {
        const Obb base = ComputeObb(PackedView(set.xyz), m);
        EXPECT_EQ(ComputeObb(PackedView(shuffled), m), base) << set.name << "/" << Name(m) << " seed " << seed;
        EXPECT_EQ(ComputeObb(PackedView(reversed), m), base) << set.name << "/" << Name(m);
        const std::vector<float> f32 = ToFloat32(set.xyz), s32 = ToFloat32(shuffled);
        EXPECT_EQ(ComputeObb(PackedView(s32), m), ComputeObb(PackedView(f32), m)) << set.name << "/f32";
      }
    }
  }
}

TEST(Obb, IdenticalOnEveryTargetThreadCountAndLayout) {
  std::vector<PointSet> sets = AdversarialSets(200);
  sets.push_back(UniformBall(200000, 5));  // large enough to be split across threads
  for (const PointSet& set : sets) {
    for (ObbMethod m : kMethods) {
      for (bool f32 : {true, false}) {
        const LaidOut ref = LayOut(set, f32 ? Layout::kPacked32 : Layout::kPacked64);
        const Obb want = ComputeObb(ref.view(), m, {"scalar", 1});
        for (const std::string& target : AvailableTargets()) {
          for (int threads : {1, 2, 3, 4, 8, 0}) {
            EXPECT_EQ(ComputeObb(ref.view(), m, {target, threads}), want)
                << set.name << "/" << Name(m) << "/" << target << "/" << threads;
          }
        }
        for (Layout layout : AllLayouts()) {
          const LaidOut laid = LayOut(set, layout);
          if (laid.float32() != f32) continue;
          // Index layouts list the points in a shuffled order, and PCA's sums depend on the order.
          if (m == ObbMethod::kPca && laid.view().indexed()) continue;
          EXPECT_EQ(ComputeObb(laid.view(), m), want) << laid.name() << "/" << Name(m);
        }
      }
    }
  }
}

TEST(Obb, BatchEqualsSingleCalls) {
  const PointSet set = UniformCube(3000, 9);
  const std::vector<int64_t> offsets = {0, 1, 1, 40, 1000, 3000};
  const PointsView view = PackedView(set.xyz);
  for (ObbMethod m : kMethods) {
    const size_t objects = offsets.size() - 1;
    std::vector<double> centers(3 * objects), axes(9 * objects), half(3 * objects);
    ComputeObbBatch(view, offsets.data(), objects, m, centers.data(), axes.data(), half.data(), {"", 2});
    for (size_t i = 0; i < objects; ++i) {
      const std::vector<double> part(set.xyz.begin() + 3 * offsets[i], set.xyz.begin() + 3 * offsets[i + 1]);
      if (part.empty()) {
        EXPECT_EQ(half[3 * i], -1.0);
        continue;
      }
      const Obb one = ComputeObb(PackedView(part), m);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(centers[3 * i + c], one.center[c]) << Name(m) << " object " << i;
        EXPECT_EQ(half[3 * i + c], one.half_extents[c]) << Name(m) << " object " << i;
        for (int r = 0; r < 3; ++r) EXPECT_EQ(axes[9 * i + 3 * r + c], one.axes[r][c]);
      }
    }
  }
  std::vector<double> c(3), a(9), h(3);
  const int64_t bad[] = {0, 5};
  EXPECT_THROW(ComputeObbBatch(view, bad, 1, ObbMethod::kDito26, c.data(), a.data(), h.data()), InputError);
}

TEST(Obb, BadInputThrows) {
  std::vector<double> empty;
  EXPECT_THROW((void)ComputeObb(PackedView(empty)), InputError);
  std::vector<double> nan = {0, 0, 0, 1, std::nan(""), 2};
  for (ObbMethod m : kMethods) {
    for (const std::string& target : AvailableTargets()) {
      EXPECT_THROW((void)ComputeObb(PackedView(nan), m, {target, 1}), InputError) << Name(m) << target;
    }
  }
  std::vector<double> one = {1, 2, 3};
  EXPECT_THROW((void)ComputeObb(PackedView(one), ObbMethod::kDito26, {"nosuchtarget", 0}), InputError);
  EXPECT_THROW((void)ComputeObb(PackedView(one), ObbMethod::kDito26, {"", -1}), InputError);
}

TEST(Obb, MeshesContainedExactlyAndOrderFree) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : MeshNames()) {
    const Mesh& mesh = LoadMesh(name);
    const size_t n = mesh.size();
    const std::vector<int64_t> perm = ShuffledSubsetI64(n, n, 3);
    for (ObbMethod m : kMethods) {
      const Obb obb32 = ComputeObb(PackedView(mesh.xyz32), m);
      std::vector<double> seen32(mesh.xyz32.begin(), mesh.xyz32.end());
      ExpectValidObb(obb32, seen32, name + "/f32/" + Name(m));
      const Obb obb64 = ComputeObb(PackedView(mesh.xyz64), m);
      ExpectValidObb(obb64, mesh.xyz64, name + "/f64/" + Name(m));
      if (m != ObbMethod::kPca) {
        const PointsView shuffled = PackedView(mesh.xyz32).WithIndices(perm.data(), n);
        EXPECT_EQ(ComputeObb(shuffled, m), obb32) << name << "/" << Name(m);
      }
    }
  }
}

// ------------------------------------------------------- the block kernels
//
// kernels/obb_kernels.h on every target (0: Highway's scalar fallback, the
// "scalar" target's path) against plain scalar oracles: pass 1's k-DOP
// values against the reference, its block boxes and super-block extremes
// against brute force, the attaining points against a scan of every point,
// and the final pass against min/max over every point.

/// Packed points (x, y, z first) in records of `stride` bytes, starting
/// `skew` bytes into an allocation: strides 12 to 48 and unaligned bases.
template <typename T>
struct Records {
  std::vector<char> bytes;
  size_t n = 0, stride = 0, skew = 0;
  Records(const std::vector<double>& xyz, size_t stride_bytes, size_t skew_bytes)
      : bytes(xyz.size() / 3 * stride_bytes + skew_bytes + 64, 0),
        n(xyz.size() / 3),
        stride(stride_bytes),
        skew(skew_bytes) {
    for (size_t k = 0; k < n; ++k) {
      for (int c = 0; c < 3; ++c) {
        const T v = static_cast<T>(xyz[3 * k + c]);
        std::memcpy(bytes.data() + skew + k * stride + c * sizeof(T), &v, sizeof(T));
      }
    }
  }
  PointsView view() const {
    const char* b = bytes.data() + skew;
    return PointsView::Interleaved(reinterpret_cast<const T*>(b), n, static_cast<ptrdiff_t>(stride));
  }
  Vec3 Point(size_t k) const {
    T v[3];
    std::memcpy(v, bytes.data() + skew + k * stride, 3 * sizeof(T));
    return Vec3(v[0], v[1], v[2]);
  }
};

template <typename T>
const std::vector<T>& BlockStore(const kernels::ObbBlocks& b) {
  if constexpr (sizeof(T) == 4) return b.f;
  else return b.d;
}

std::vector<int64_t> KernelTargets() {
  std::vector<int64_t> t = {0};
  for (int64_t s : kernels::SupportedTargets()) t.push_back(s);
  return t;
}

/// The kernels' projection on a fixed set's integer normal (ProjectInt).
template <typename T>
T ProjectInt(const Vec3& e, bool axis, const Vec3& p, const Vec3& o) {
  const T q[3] = {axis ? T(p.x) : T(T(p.x) - T(o.x)), axis ? T(p.y) : T(T(p.y) - T(o.y)),
                  axis ? T(p.z) : T(T(p.z) - T(o.z))};
  T acc = 0;
  bool first = true;
  for (int c = 0; c < 3; ++c) {
    if (e[c] == 0) continue;
    const T t = (e[c] == 2 || e[c] == -2) ? T(q[c] + q[c]) : q[c];
    acc = first ? t : e[c] > 0 ? T(acc + t) : T(acc - t);
    first = false;
  }
  return acc;
}

/// Small sets with many ties: lattice values, duplicates, a few random points.
std::vector<double> KernelPoints(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> cell(-3, 3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> xyz;
  for (size_t k = 0; k < n; ++k) {
    if (k % 5 == 4 && k > 0) {  // a duplicate
      xyz.insert(xyz.end(), xyz.begin() + 3 * (k / 2), xyz.begin() + 3 * (k / 2) + 3);
    } else if (k % 3 == 0) {
      for (int c = 0; c < 3; ++c) xyz.push_back(g(rng) * 2.5 + 0.125);
    } else {
      for (int c = 0; c < 3; ++c) xyz.push_back(cell(rng) * 0.5);
    }
  }
  if (n > 2) xyz[0] = -0.0, xyz[3] = 0.0;  // -0 and +0 in one bound's ties
  return xyz;
}

template <typename T>
void CheckKernels(const std::vector<double>& xyz, size_t stride, size_t skew, const Vec3& origin, int k,
                  const std::string& what) {
  const Records<T> rec(xyz, stride, skew);
  const PointsView v = rec.view();
  const size_t n = rec.n;
  const NormalSet normals = NormalSet::Fixed(k);
  const size_t m = normals.size();
  internal::KdopRaw want;
  if (n > 0) want = reference::ComputeKdopRaw(v, normals, false, origin);
  // Oracle: the attaining points.
  std::vector<Vec3> best(2 * m);
  std::vector<char> found(2 * m, 0);
  for (size_t d = 0; d < m && n > 0; ++d) {
    for (size_t j = 0; j < n; ++j) {
      const Vec3 p = rec.Point(j);
      const T f = ProjectInt<T>(normals.eval()[d], d < 3, p, origin);
      for (int side = 0; side < 2; ++side) {
        if (double(f) != (side == 0 ? want.min[d] : want.max[d])) continue;
        const size_t b = 2 * d + side;
        if (!found[b] || kernels::ObbLexLess(p, best[b])) best[b] = p, found[b] = 1;
      }
    }
  }
  // Oracle: the final pass along some directions, seeded by point 0 or +-inf.
  std::mt19937_64 rng(n * 7 + stride);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> eval;
  for (int i = 0; i < 9; ++i) {
    Vec3 e(g(rng), g(rng), i == 4 ? 0.0 : g(rng));
    e = e * (1.0 / Length(e));
    if (sizeof(T) == 4) e = internal::EvalInPrecision(e, ScalarType::kFloat32);
    eval.push_back(e);
  }
  for (int64_t target : KernelTargets()) {
    const std::string at = what + " target " + (target ? kernels::TargetName(target) : "fallback");
    internal::KdopRaw raw;
    kernels::ObbBlocks blocks;
    bool bad = true;
    kernels::ObbKdopBlocks(v, k, origin, target, &raw, &blocks, &bad);
    EXPECT_FALSE(bad) << at;
    ASSERT_EQ(blocks.count, (n + blocks.block_points - 1) / std::max<size_t>(1, blocks.block_points)) << at;
    if (n == 0) continue;
    for (size_t d = 0; d < m; ++d) {
      ASSERT_EQ(raw.min[d], want.min[d]) << at << " direction " << d;
      ASSERT_EQ(raw.max[d], want.max[d]) << at << " direction " << d;
    }
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(raw.box.lo[c], want.box.lo[c]) << at;
      EXPECT_EQ(raw.box.hi[c], want.box.hi[c]) << at;
    }
    // Block boxes hold their points; all but the last (which the tail's
    // padding may widen with point 0) are exact. Likewise the super-blocks.
    const std::vector<T>& store = BlockStore<T>(blocks);
    for (size_t b = 0; b < blocks.count; ++b) {
      double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
      for (size_t j = b * blocks.block_points; j < std::min(n, (b + 1) * blocks.block_points); ++j) {
        const Vec3 p = rec.Point(j);
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
      }
      for (int c = 0; c < 3; ++c) {
        const double blo = store[c * blocks.stride + b], bhi = store[(3 + c) * blocks.stride + b];
        EXPECT_TRUE(blo <= lo[c] && bhi >= hi[c]) << at << " block " << b;
        if (b + 1 < blocks.count) EXPECT_TRUE(blo == lo[c] && bhi == hi[c]) << at << " block " << b;
      }
    }
    const size_t super_points = blocks.block_points * blocks.super_blocks;
    ASSERT_EQ(blocks.super_count, (n + super_points - 1) / super_points) << at;
    for (size_t s = 0; s < blocks.super_count; ++s) {
      for (size_t d = 0; d < m; ++d) {
        T lo = std::numeric_limits<T>::infinity(), hi = -lo;
        for (size_t j = s * super_points; j < std::min(n, (s + 1) * super_points); ++j) {
          const T f = ProjectInt<T>(normals.eval()[d], d < 3, rec.Point(j), origin);
          lo = std::min(lo, f), hi = std::max(hi, f);
        }
        const T slo = store[6 * blocks.stride + d * blocks.super_stride + s];
        const T shi = store[6 * blocks.stride + (m + d) * blocks.super_stride + s];
        EXPECT_TRUE(slo <= lo && shi >= hi) << at << " super-block " << s << " direction " << d;
        if (s + 1 < blocks.super_count) EXPECT_TRUE(slo == lo && shi == hi) << at << " super-block " << s;
      }
    }
    std::vector<Vec3> got(2 * m);
    std::vector<char> got_found(2 * m, 0);
    kernels::ObbAttainers(v, k, raw, blocks, target, got.data(), got_found.data());
    for (size_t b = 0; b < 2 * m; ++b) {
      ASSERT_EQ(got_found[b], found[b]) << at << " bound " << b;
      EXPECT_TRUE(got[b] == best[b] && std::signbit(got[b].x) == std::signbit(best[b].x)) << at << " bound " << b;
    }
    for (size_t count = 1; count <= 9; count += 4) {
      std::vector<double> lo(count), hi(count), wlo(count), whi(count);
      for (size_t i = 0; i < count; ++i) {
        // Seeds: a point's projection, or none.
        lo[i] = hi[i] = i % 2 ? kernels::ObbProject(v.type, eval[i], origin, rec.Point(n / 2))
                              : std::numeric_limits<double>::infinity();
        if (i % 2 == 0) hi[i] = -lo[i];
        wlo[i] = lo[i], whi[i] = hi[i];
        for (size_t j = 0; j < n; ++j) {
          const double f = kernels::ObbProject(v.type, eval[i], origin, rec.Point(j));
          wlo[i] = std::min(wlo[i], f), whi[i] = std::max(whi[i], f);
        }
      }
      kernels::ObbAxesPass(v, eval.data(), count, origin, blocks, target, lo.data(), hi.data());
      for (size_t i = 0; i < count; ++i) {
        EXPECT_EQ(lo[i], wlo[i]) << at << " axis " << i << " of " << count;
        EXPECT_EQ(hi[i], whi[i]) << at << " axis " << i << " of " << count;
      }
    }
  }
}

TEST(ObbKernels, EveryTargetMatchesTheScalarOracles) {
  for (size_t n = 0; n <= 70; ++n) {
    const std::vector<double> xyz = KernelPoints(n, n + 1);
    for (size_t stride : {12, 16, 24, 32, 48}) {
      CheckKernels<float>(xyz, stride, stride % 8 == 0 ? 4 : 0, Vec3(), 26,
                          "f32 n " + std::to_string(n) + " stride " + std::to_string(stride));
      if (stride >= 24) {
        CheckKernels<double>(xyz, stride, 4, Vec3(), n % 2 ? 14 : 26,
                             "f64 n " + std::to_string(n) + " stride " + std::to_string(stride));
      }
    }
  }
}

TEST(ObbKernels, ManyBlocksOriginsAndTies) {
  for (size_t n : {size_t{1000}, size_t{4099}, size_t{20000}}) {
    std::vector<double> xyz = KernelPoints(n, n);
    for (int k : {14, 26}) {
      CheckKernels<float>(xyz, 12, 0, Vec3(), k, "f32 n " + std::to_string(n));
      CheckKernels<double>(xyz, 24, 0, Vec3(), k, "f64 n " + std::to_string(n));
      CheckKernels<float>(xyz, 16, 4, Vec3(0.5, -1.0, 0.25), k, "f32 origin n " + std::to_string(n));
      CheckKernels<double>(xyz, 32, 8, Vec3(0.5, -1.0, 0.25), k, "f64 origin n " + std::to_string(n));
    }
  }
}

}  // namespace
}  // namespace bvkit::testing
