// Every SIMD target against the scalar reference, bit for bit: volumes,
// extremal indices, and therefore EPOS and Ritter spheres (issue: SIMD
// kernels). Sizes straddle every multiple of the vector widths; layouts cover
// strides, SoA, unaligned and reversed buffers, index lists, float64.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>

#include "bvkit/bvkit.h"
#include "kernels/kdop_kernels.h"
#include "reference/reference.h"
#include "testing/all_volumes.h"
#include "testing/meshes.h"
#include "testing/point_sets.h"

namespace bvkit::testing {
namespace {

std::vector<std::string> SimdTargets() {
  std::vector<std::string> t = AvailableTargets();
  t.erase(t.begin());  // "scalar"
  return t;
}

void ExpectTargetsAgree(const PointsView& view, const std::string& what) {
  Options scalar;
  scalar.target = "scalar";
  scalar.threads = 1;
  const AllVolumes expected = ComputeAll(view, scalar);
  for (const std::string& target : SimdTargets()) {
    Options o;
    o.target = target;
    o.threads = 1;
    const std::string diff = Difference(expected, ComputeAll(view, o));
    EXPECT_TRUE(diff.empty()) << what << " on " << target << ": " << diff;
  }
}

TEST(Targets, ListsScalarAndTheSimdTargetsOfThisCpu) {
  const std::vector<std::string> t = AvailableTargets();
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t.front(), "scalar");
  EXPECT_EQ(BestTarget(), t.back());
#if defined(__x86_64__)
  // This project's machines have AVX-512; every x86-64 CPU has SSE4 here.
  EXPECT_NE(std::find(t.begin(), t.end(), "sse4"), t.end());
#endif
}

TEST(Targets, EverySizeAroundEveryVectorWidth) {
  // n from 1 to 70 covers the tails of 4-, 8- and 16-lane vectors and of the
  // 8-vector blocks the extremes tracking uses at small widths.
  const PointSet pool = Gaussian(400, 11);
  for (size_t n = 1; n <= 70; ++n) {
    std::vector<double> xyz(pool.xyz.begin(), pool.xyz.begin() + 3 * n);
    for (Layout layout : {Layout::kPacked32, Layout::kPacked64, Layout::kSoa32, Layout::kStride32F32}) {
      const LaidOut laid = LayOut(xyz, "gauss" + std::to_string(n), layout);
      ExpectTargetsAgree(laid.view(), laid.name());
    }
  }
  // Around the block of 8 vectors x 16 lanes and its multiples.
  for (size_t n : {127, 128, 129, 255, 256, 257, 383, 384, 385}) {
    const PointSet set = UniformCube(n, n);
    const LaidOut laid = LayOut(set, Layout::kPacked32);
    ExpectTargetsAgree(laid.view(), laid.name());
  }
}

TEST(Targets, AdversarialSetsInEveryLayout) {
  for (const PointSet& set : AdversarialSets(300)) {
    for (Layout layout : AllLayouts()) {
      const LaidOut laid = LayOut(set, layout);
      ExpectTargetsAgree(laid.view(), laid.name());
    }
  }
}

TEST(Targets, TiesResolveToTheEarliestPointOnEveryTarget) {
  // A lattice has many points on every extreme plane: the earliest must win.
  const PointSet lattice = Lattice(9);
  for (Layout layout : {Layout::kPacked32, Layout::kIndexU32F32, Layout::kReversed64}) {
    const LaidOut laid = LayOut(lattice, layout);
    ExpectTargetsAgree(laid.view(), laid.name());
  }
}

TEST(Targets, SharedMeshes) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  for (const std::string& name : MeshNames()) {
    const Mesh& mesh = LoadMesh(name);
    ExpectTargetsAgree(PackedView(mesh.xyz32), name + "/packed32");
    ExpectTargetsAgree(PackedView(mesh.xyz64), name + "/packed64");
  }
}

// --------------------------------------------- fixed-set passes, hostile sets
//
// The fixed-set k-DOP passes on every target against the scalar reference's
// raw values and indices, around vector and block sizes, on hostile orders,
// ties and signed zeros.

/// "" when a and b hold the same values (as numbers: the raw passes may
/// differ in the sign of a zero, which finishing makes canonical) and
/// extremal indices, else what differs.
std::string RawDiff(const internal::KdopRaw& a, const internal::KdopRaw& b) {
  if (a.min.size() != b.min.size()) return "sizes";
  for (size_t d = 0; d < a.min.size(); ++d) {
    if (a.min[d] != b.min[d] || a.max[d] != b.max[d]) return "value of direction " + std::to_string(d);
  }
  if (a.argmin != b.argmin) return "argmin";
  if (a.argmax != b.argmax) return "argmax";
  for (int c = 0; c < 3; ++c) {
    if (a.box.lo[c] != b.box.lo[c] || a.box.hi[c] != b.box.hi[c]) return "box";
  }
  return "";
}

void ExpectRawMatchesReference(const PointsView& view, const std::string& what) {
  // The passes' own origin: the first point (every test view is float32).
  Vec3 origin{0, 0, 0};
  if (view.size() > 0) {
    float c[3];
    for (int k = 0; k < 3; ++k) std::memcpy(&c[k], view.base[k], sizeof(float));
    origin = Vec3{c[0], c[1], c[2]};
  }
  for (int k : {14, 18, 26, 98}) {
    const NormalSet normals = NormalSet::Fixed(k);
    for (bool extremes : {false, true}) {
      const internal::KdopRaw ref = reference::ComputeKdopRaw(view, normals, extremes, origin);
      for (int64_t target : kernels::SupportedTargets()) {
        bool bad = false;
        const internal::KdopRaw raw = kernels::ComputeKdopRaw(view, normals, extremes, target, origin, &bad);
        const std::string where =
            what + " k=" + std::to_string(k) + (extremes ? " extremes" : "") + " on " + kernels::TargetName(target);
        EXPECT_EQ(RawDiff(ref, raw), "") << where << ": against the reference";
        EXPECT_FALSE(bad) << where << ": non-finite flag on finite points";
      }
    }
  }
}

std::vector<float> Floats(const std::vector<double>& xyz) { return ToFloat32(xyz); }

/// The point order permuted: shuffled, sorted along x, reverse sorted.
std::vector<float> Reordered(const std::vector<float>& xyz, int how, uint64_t seed = 7) {
  const size_t n = xyz.size() / 3;
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  if (how == 0) {
    std::mt19937_64 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
  } else {
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return xyz[3 * a] < xyz[3 * b]; });
    if (how == 2) std::reverse(order.begin(), order.end());
  }
  std::vector<float> out(xyz.size());
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) out[3 * i + c] = xyz[3 * order[i] + c];
  }
  return out;
}

TEST(FixedPasses, SizesAroundVectorsAndBlocks) {
  const std::vector<float> pool = Floats(Gaussian(5000, 21).xyz);
  std::vector<size_t> sizes;
  for (size_t n = 0; n <= 70; ++n) sizes.push_back(n);
  for (size_t base : {256, 512, 4096}) {
    for (size_t n = base - 17; n <= base + 17; ++n) sizes.push_back(n);
  }
  for (size_t n : sizes) {
    const std::vector<float> xyz(pool.begin(), pool.begin() + 3 * n);
    ExpectRawMatchesReference(PackedView(xyz), "gauss" + std::to_string(n));
  }
}

TEST(FixedPasses, LongPassBlocks) {
  // From 16384 points the passes with extremes track blocks of 32 vectors
  // (BlockShift): sizes around that switch and around a long block's end
  // (32 vectors of 4, 8 or 16 floats), and a lattice (ties on every extreme
  // plane, in several blocks) in both orders.
  const std::vector<float> pool = Floats(Gaussian(16384 + 1100, 22).xyz);
  for (size_t base : {size_t{16384}, size_t{16384 + 128}, size_t{16384 + 256}, size_t{16384 + 512}}) {
    for (size_t n : {base - 1, base, base + 1, base + 17}) {
      const std::vector<float> xyz(pool.begin(), pool.begin() + 3 * n);
      ExpectRawMatchesReference(PackedView(xyz), "gauss" + std::to_string(n));
    }
  }
  const std::vector<float> lattice = Floats(Lattice(26).xyz);  // 17576 points
  ExpectRawMatchesReference(PackedView(lattice), "long lattice");
  ExpectRawMatchesReference(PackedView(Reordered(lattice, 2)), "long lattice reversed");
}

TEST(FixedPasses, PrefixBlocksFromHalfAMillionPoints) {
  // From 2^19 points the fixed sets' prefix bounds take blocks of 128 vectors
  // (PrefixShift), past the block count up to which ResolvePrefix scans
  // (kLinearBlocks), so the first block reaching a bound is bisected: sizes
  // around that switch, and far extremes planted late with an earlier tie
  // (the earlier one must win) and inside a block.
  const size_t half_million = size_t{1} << 19;
  const std::vector<float> pool = Floats(Gaussian(half_million + 2100, 31).xyz);
  for (size_t n : {half_million - 1, half_million + 2049}) {
    std::vector<float> xyz(pool.begin(), pool.begin() + 3 * n);
    ExpectRawMatchesReference(PackedView(xyz), "gauss" + std::to_string(n));
    const auto plant = [&](size_t i, float x, float y, float z) {
      xyz[3 * i] = x, xyz[3 * i + 1] = y, xyz[3 * i + 2] = z;
    };
    plant(300001, 60, -60, 60), plant(n - 1, 60, -60, 60), plant(n / 2 + 5, -60, 60, -60);
    ExpectRawMatchesReference(PackedView(xyz), "planted " + std::to_string(n));
  }
}

TEST(FixedPasses, AdversarialOrdersAndTies) {
  // A coherent order (a sorted sphere), its reverse, a shuffle, all equal,
  // a lattice (many points on every extreme plane), and the first point the
  // unique extreme of everything.
  const std::vector<float> ball = Floats(UniformBall(20000, 5).xyz);
  for (int how : {0, 1, 2})
    ExpectRawMatchesReference(PackedView(Reordered(ball, how)), "ball order " + std::to_string(how));
  ExpectRawMatchesReference(PackedView(Floats(AllEqual(3000).xyz)), "all equal");
  const std::vector<float> lattice = Floats(Lattice(14).xyz);
  ExpectRawMatchesReference(PackedView(lattice), "lattice");
  ExpectRawMatchesReference(PackedView(Reordered(lattice, 2)), "lattice reversed");
  ExpectRawMatchesReference(PackedView(Floats(TwoDistinctRepeated(4000).xyz)), "two distinct repeated");
  std::vector<float> spike = Reordered(ball, 1);
  spike[0] = 50, spike[1] = 50, spike[2] = 50;
  ExpectRawMatchesReference(PackedView(spike), "spike first");
  spike[0] = spike[1] = spike[2] = 0;
  spike[spike.size() - 3] = -50;
  ExpectRawMatchesReference(PackedView(spike), "spike last");
}

TEST(FixedPasses, SignedZerosAtTheExtremes) {
  // Every coordinate <= 0 with max 0 reached as -0 and +0 in many places; the
  // passes must pick the reference's zero and its earliest index.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 0.0f);
  std::vector<float> xyz(3 * 6000);
  for (float& c : xyz) c = u(rng);
  for (size_t i = 0; i < 6000; i += 97) xyz[3 * i + (i % 3)] = (i / 97) % 2 ? -0.0f : 0.0f;
  for (size_t i = 5; i < 6000; i += 389) xyz[3 * i] = xyz[3 * i + 1] = xyz[3 * i + 2] = (i % 2) ? -0.0f : 0.0f;
  ExpectRawMatchesReference(PackedView(xyz), "signed zeros");
}

TEST(FixedPasses, UnalignedStartAndNonFinite) {
  const std::vector<float> ball = Floats(UniformBall(3001, 9).xyz);
  std::vector<float> shifted(ball.size() + 1);
  std::copy(ball.begin(), ball.end(), shifted.begin() + 1);
  ExpectRawMatchesReference(PointsView::Interleaved(shifted.data() + 1, 3001), "unaligned");
  // A NaN anywhere raises the flag.
  std::vector<float> with_nan = Reordered(ball, 1);
  with_nan[3 * 1500 + 1] = std::numeric_limits<float>::quiet_NaN();
  for (int64_t target : kernels::SupportedTargets()) {
    bool bad = false;
    kernels::ComputeKdopRaw(PackedView(with_nan), NormalSet::Fixed(26), false, target, Vec3{0, 0, 0}, &bad);
    EXPECT_TRUE(bad) << kernels::TargetName(target);
  }
}

}  // namespace
}  // namespace bvkit::testing
