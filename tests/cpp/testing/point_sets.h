// Test point sets and the memory layouts a caller may hand them in.
//
// Sets: adversarial shapes (duplicates, degenerate dimension, exact ties,
// co-spherical points, extreme magnitudes) and random clouds, all from fixed
// seeds with a hand-rolled generator so that every platform sees the same
// numbers (std:: distributions are not portable).
//
// Layouts: packed, interleaved vertex buffers with NaN junk after the
// position (so a kernel that reads past the 3 coordinates shows it), SoA,
// unaligned and negative-stride views, and index lists over a buffer that
// also holds far-away decoy points no index selects.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bvkit/points.h"

namespace bvkit::testing {

/// A named set of points, packed x, y, z in double.
struct PointSet {
  std::string name;
  std::vector<double> xyz;
  size_t size() const { return xyz.size() / 3; }
};

// --- Generators. n is a target size; sets whose shape fixes their size ignore it.
PointSet AllEqual(size_t n);
PointSet SinglePoint();
PointSet TwoPoints();
PointSet TwoDistinctRepeated(size_t n);
/// Exactly collinear (dyadic multiples of an integer direction).
PointSet CollinearExact(size_t n);
/// Collinear up to rounding, along a random direction.
PointSet CollinearRounded(size_t n);
/// Exactly coplanar (z constant) and, separately, on a tilted plane up to rounding.
PointSet CoplanarExact(size_t n);
PointSet CoplanarTilted(size_t n);
/// The 12 integer points of the circle x^2 + y^2 = 25, z = 0: exact.
PointSet CocircularExact();
/// Random angles on a tilted circle, up to rounding.
PointSet CocircularRounded(size_t n);
/// All integer points with |p|^2 = 9 (30 points) or, for n > 30, |p|^2 = 81:
/// exactly co-spherical, many exact ties in every projection.
PointSet CosphericalExact(size_t n);
/// Random points on the unit sphere, up to rounding.
PointSet CosphericalRounded(size_t n);
/// The m x m x m integer grid: every k-DOP direction has many exact ties.
PointSet Lattice(int m);
/// Uniform in the unit cube, then translated by (1e6, -1e6, 1e6).
PointSet Offset1e6(size_t n);
/// Uniform in the unit ball scaled by `scale` (1e-30 and 1e30 in the suite).
PointSet ScaledBall(size_t n, double scale, const std::string& name);
PointSet UniformCube(size_t n, uint64_t seed = 1);
PointSet UniformBall(size_t n, uint64_t seed = 2);
PointSet Gaussian(size_t n, uint64_t seed = 3);
/// A few clusters of points 0 to 2 ulps apart in each coordinate.
PointSet NearDuplicateClusters(size_t n);

/// Every adversarial set above at about n points.
std::vector<PointSet> AdversarialSets(size_t n);
/// Random clouds at sizes n, n + 1 and n + 27 (so that n mod any lane count varies).
std::vector<PointSet> RandomSets(size_t n);
/// The suite most tests loop over: AdversarialSets(200) + RandomSets(1000).
std::vector<PointSet> StandardSets();
/// Sets of at most 30 points, for brute-force oracles.
std::vector<PointSet> SmallSets();

// --- Conversions.
std::vector<float> ToFloat32(const std::vector<double>& xyz);
/// Indices 0..n) shuffled (Fisher-Yates with the suite's generator), first m kept.
std::vector<uint32_t> ShuffledSubsetU32(size_t n, size_t m, uint64_t seed);
std::vector<int64_t> ShuffledSubsetI64(size_t n, size_t m, uint64_t seed);

// --- Layouts.
enum class Layout {
  kPacked32,
  kPacked64,
  kStride16F32,
  kStride24F32,
  kStride32F32,
  kStride48F32,
  kStride32F64,
  kStride48F64,
  kSoa32,
  kSoa64,
  kUnaligned32,  ///< packed, starting 4 bytes into the buffer
  kUnaligned64,  ///< packed doubles at a 4-byte offset: misaligned for double
  kReversed32,   ///< negative stride (numpy's p[::-1]); the view order is the set's
  kReversed64,
  kIndexU32F32,  ///< uint32 indices, a shuffled order, into a buffer with decoys
  kIndexI64F32,
  kIndexU32F64,
  kIndexI64F64,
};

std::vector<Layout> AllLayouts();
/// Packed float32 and float64 and an index list: for the big meshes, where
/// every layout would take too long (tests check the others give the same bits).
std::vector<Layout> MeshLayouts();
const char* LayoutName(Layout layout);

/// Points in a layout: owns the buffers the view points into. Move-only (a
/// move keeps the buffers where they are, so the view stays valid).
class LaidOut {
 public:
  LaidOut(const LaidOut&) = delete;
  LaidOut& operator=(const LaidOut&) = delete;
  LaidOut(LaidOut&&) = default;
  LaidOut& operator=(LaidOut&&) = default;

  /// "set/layout", for failure messages.
  const std::string& name() const { return name_; }
  const PointsView& view() const { return view_; }
  bool float32() const { return view_.type == ScalarType::kFloat32; }
  /// The points the view sees, in the view's order, exactly as stored.
  const std::vector<double>& seen() const { return seen_; }
  size_t size() const { return seen_.size() / 3; }
  /// Buffer index of the k-th point the view sees.
  size_t buffer_index(size_t k) const { return buffer_index_[k]; }

 private:
  friend LaidOut LayOut(const std::vector<double>& xyz, const std::string& set_name, Layout layout);
  LaidOut() = default;

  std::string name_;
  PointsView view_;
  std::vector<double> seen_;
  std::vector<size_t> buffer_index_;
  std::vector<double> storage_;  // 8-byte aligned backing for every buffer
  std::vector<uint32_t> idx32_;
  std::vector<int64_t> idx64_;
};

/// Lays the points out. Float32 layouts round each coordinate to nearest.
LaidOut LayOut(const std::vector<double>& xyz, const std::string& set_name, Layout layout);
inline LaidOut LayOut(const PointSet& set, Layout layout) { return LayOut(set.xyz, set.name, layout); }

/// The set as float32 / float64 packed views over its own data (no copy).
inline PointsView PackedView(const std::vector<double>& xyz) {
  return PointsView::Interleaved(xyz.data(), xyz.size() / 3);
}
inline PointsView PackedView(const std::vector<float>& xyz) {
  return PointsView::Interleaved(xyz.data(), xyz.size() / 3);
}

/// The suite's random generator (splitmix64): tiny, portable, seedable.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal (Box-Muller).
  double Normal();
  /// Uniform in 0..n).
  size_t Below(size_t n) { return static_cast<size_t>(Next() % n); }

 private:
  uint64_t state_;
};

/// A uniformly random rotation, row-major (a unit quaternion from four
/// normals of `rng`).
std::array<double, 9> RandomRotation(Rng& rng);

}  // namespace bvkit::testing
