// Partial results: what one pass computes over one chunk of a larger point
// set, merged exactly into the result over the whole set.
//
// The thread engine, bvkit.dask and the hierarchies' parent volumes all work
// this way: cut the points into chunks (any sizes, any grouping), make a
// partial per chunk, Merge them in any order and grouping, Finish once. Merge
// is exact, associative and commutative (ties go to the lowest position in
// the whole set), so the finished volume is the single call's result bit for
// bit, whatever the chunking, with the same containment guarantee.
//
// Partials travel between processes as bytes: ToBytes / FromBytes, a
// versioned, checksummed format whose reader throws InputError on a
// truncated, corrupted or foreign buffer (docs/distributed.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bvkit/aabb.h"
#include "bvkit/compute.h"
#include "bvkit/kdop.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit {

/// The exact box of a chunk. Empty until it has seen a point.
class AabbPartial {
 public:
  AabbPartial() = default;
  /// One pass over `chunk` (validated like ComputeAabb; an empty chunk gives
  /// an empty partial). `first_position` only names rows in error messages.
  [[nodiscard]] static AabbPartial Of(const PointsView& chunk, size_t first_position = 0, const Options& options = {});
  void Merge(const AabbPartial& other) { box_.Merge(other.box_); }
  bool empty() const { return box_.Empty(); }
  /// ComputeAabb of all the merged points; throws InputError when empty.
  [[nodiscard]] Aabb Finish() const;

  [[nodiscard]] std::vector<uint8_t> ToBytes() const;
  [[nodiscard]] static AabbPartial FromBytes(const void* data, size_t size);
  bool operator==(const AabbPartial& o) const { return box_ == o.box_; }

 private:
  Aabb box_;
};

/// A k-DOP's raw extents over a chunk, before scaling and outward rounding.
///
/// Projections are taken relative to `origin`, which every chunk of one set
/// must share: ComputeKdop uses the set's first point, so pass that point to
/// get its result. With `extremes`, the partial also keeps, per direction,
/// the lowest position attaining each bound and that point's coordinates.
class KdopPartial {
 public:
  KdopPartial() = default;
  /// One pass over `chunk`, whose first point is `first_position` in the
  /// whole set. `wide`: the pass in double on scaled coordinates, needed when
  /// coordinates come within 1/16 of the precision's maximum (needs_wide()).
  [[nodiscard]] static KdopPartial Of(const PointsView& chunk, const NormalSet& normals, const Vec3& origin,
                                      size_t first_position, bool extremes, bool wide = false,
                                      const Options& options = {});
  /// Throws InputError when the partials are of different normal sets,
  /// precisions, origins, extremes or wide settings.
  void Merge(const KdopPartial& other);
  bool empty() const { return box_.Empty(); }
  /// True when the merged points need the wide pass and this one was not:
  /// then make every chunk's partial again with wide = true.
  bool needs_wide() const;
  /// ComputeKdop of the merged points; throws InputError when empty or needs_wide().
  [[nodiscard]] Kdop Finish() const;
  /// With extremes: ComputeKdopExtremes, argmin / argmax as positions in the whole set.
  [[nodiscard]] KdopExtremes FinishExtremes() const;

  const NormalSet& normals() const { return normals_; }
  ScalarType type() const { return type_; }
  bool has_extremes() const { return extremes_; }
  /// Positions (in the whole set) and coordinates of the points attaining
  /// each direction's min / max (empty without extremes).
  const std::vector<size_t>& argmin() const { return bounds_.argmin; }
  const std::vector<size_t>& argmax() const { return bounds_.argmax; }
  const std::vector<Vec3>& argmin_points() const { return bounds_.argmin_points; }
  const std::vector<Vec3>& argmax_points() const { return bounds_.argmax_points; }

  [[nodiscard]] std::vector<uint8_t> ToBytes() const;
  [[nodiscard]] static KdopPartial FromBytes(const void* data, size_t size);
  bool operator==(const KdopPartial& o) const;

 private:
  friend struct PartialAccess;
  NormalSet normals_;
  ScalarType type_ = ScalarType::kFloat64;
  Vec3 origin_;
  bool extremes_ = false, wide_ = false;
  int scale_exp_ = 0;
  struct Bounds {
    std::vector<double> min, max;
    std::vector<size_t> argmin, argmax;  ///< positions in the whole set (extremes only)
    std::vector<Vec3> argmin_points, argmax_points;
  };
  Bounds bounds_;
  Aabb box_;        ///< of the pass's coordinates (scaled by 2^-scale_exp when wide)
  Aabb exact_box_;  ///< of the input coordinates
};

/// The initial spheres of EPOS-k and Ritter, from a merged k-DOP partial with
/// extremes over the whole set (k of EPOS-k; Ritter: the 6-DOP's).
[[nodiscard]] Sphere EposInitialSphere(const KdopPartial& extremes);
[[nodiscard]] Sphere RitterInitialSphere(const KdopPartial& extremes6);

/// EPOS's and Ritter's growth pass over a chunk: the points outside the
/// initial sphere by the engine's margin, with their positions. Every point
/// left out is inside every later sphere, so growing the initial sphere over
/// the merged candidates in position order is the whole growth pass.
class SphereGrowthPartial {
 public:
  SphereGrowthPartial() = default;
  [[nodiscard]] static SphereGrowthPartial Of(const PointsView& chunk, const Sphere& initial, size_t first_position,
                                              const Options& options = {});
  /// Throws InputError for partials of different initial spheres or overlapping positions.
  void Merge(const SphereGrowthPartial& other);
  /// The sphere after the growth pass: ComputeSphere's result over the whole set.
  [[nodiscard]] Sphere Finish() const;
  const Sphere& initial() const { return initial_; }
  size_t size() const { return positions_.size(); }

  [[nodiscard]] std::vector<uint8_t> ToBytes() const;
  [[nodiscard]] static SphereGrowthPartial FromBytes(const void* data, size_t size);
  bool operator==(const SphereGrowthPartial& o) const;

 private:
  Sphere initial_;
  std::vector<size_t> positions_;  ///< increasing
  std::vector<Vec3> points_;
};

/// One distance pass of the exact sphere's core-set loop over a chunk: how
/// many points lie outside the round's sphere by more than its tolerance, the
/// `keep` farthest of them (lowest position on ties), and the largest proven
/// distance of any point not certainly inside. Made by MinimumSphereSearch::Scan.
class FarPointsPartial {
 public:
  FarPointsPartial() = default;
  /// Throws InputError for partials of different rounds (sphere or keep).
  void Merge(const FarPointsPartial& other);
  size_t violator_count() const { return count_; }
  double max_upper_distance() const { return upper_; }
  const Sphere& round_sphere() const { return sphere_; }
  size_t keep() const { return keep_; }
  const std::vector<size_t>& positions() const { return positions_; }
  const std::vector<Vec3>& points() const { return points_; }

  [[nodiscard]] std::vector<uint8_t> ToBytes() const;
  [[nodiscard]] static FarPointsPartial FromBytes(const void* data, size_t size);
  bool operator==(const FarPointsPartial& o) const;

 private:
  friend struct PartialAccess;
  Sphere sphere_;
  size_t keep_ = 0, count_ = 0;
  double upper_ = 0.0;
  std::vector<double> distances_;  ///< farthest first, then lowest position
  std::vector<size_t> positions_;
  std::vector<Vec3> points_;
};

/// The exact minimum sphere's core-set loop (ComputeMinimumSphere), driven
/// one pass at a time by whoever owns the points: start from the 26-DOP's
/// extremes, then per round Scan every chunk against round_sphere(), merge
/// the FarPointsPartials and Advance, until done(). The same candidates and
/// the same solver as in memory: the same sphere and support, bit for bit.
class MinimumSphereSearch {
 public:
  /// Rounds after which each round adds twice as many points as the one
  /// before (a candidate set of any size is then reached in O(log n) rounds).
  static constexpr int kRoundsBeforeDoubling = 32;
  /// `extremes26`: a merged KdopPartial over the whole set, k = 26, with
  /// extremes. `rounds_before_doubling` other than the default gives other
  /// candidates than the in-memory loop after that many rounds (the same
  /// sphere up to the guarantee's rounding, not the same bits).
  explicit MinimumSphereSearch(const KdopPartial& extremes26, int rounds_before_doubling = kRoundsBeforeDoubling);

  /// The sphere of this round's candidates, against which chunks are scanned.
  const Sphere& round_sphere() const { return round_.sphere; }
  /// How many far points this round adds at most.
  size_t keep() const { return keep_; }
  /// The round's distance pass over `chunk`, whose first point is
  /// `first_position` in the whole set. The chunks are those the k-DOP
  /// partial was made of, which validated them.
  [[nodiscard]] FarPointsPartial Scan(const PointsView& chunk, size_t first_position,
                                      const Options& options = {}) const {
    return ScanRound(chunk, round_sphere(), keep(), first_position, options);
  }
  /// Scan for a round given by its sphere and keep (what a worker process
  /// receives instead of the search); Advance checks that they match.
  [[nodiscard]] static FarPointsPartial ScanRound(const PointsView& chunk, const Sphere& round_sphere, size_t keep,
                                                  size_t first_position, const Options& options = {});
  /// Takes the merged scan of every point; returns done().
  bool Advance(const FarPointsPartial& all);
  bool done() const { return done_; }
  /// Rounds advanced so far (passes over the points after the k-DOP's).
  int rounds() const { return rounds_; }
  /// The minimum sphere; support as positions in the whole set. Throws
  /// InputError before done().
  [[nodiscard]] MinimumSphere Result() const;

 private:
  friend struct PartialAccess;
  struct Round {
    Sphere sphere;
    std::vector<size_t> support;  ///< positions in candidates
  };
  void Solve();

  std::vector<size_t> candidates_;  ///< positions, increasing
  std::vector<Vec3> candidate_points_;
  Round round_;
  size_t keep_ = 0;
  int rounds_ = 0, rounds_before_doubling_ = kRoundsBeforeDoubling;
  bool done_ = false;
  double final_radius_ = 0.0;
};

}  // namespace bvkit
