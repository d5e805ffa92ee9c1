// Mesh-mesh collision on two triangle Bvh trees: every intersecting triangle
// pair, decided exactly, under any rigid motion of b (docs/collide.md).
//
// The traversal works in a's frame and bounds b's nodes under the motion
// without copying a mesh or rebuilding a tree. Every node test is
// conservative (it only prunes pairs of volumes that are disjoint after
// bounding every rounding error outward), and every leaf pair is decided by
// the exact triangle-triangle test (touching counts as intersecting), so the
// pair set does not depend on the volume types, the trees' shapes, the
// thread count or the target.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bvkit/aabb.h"
#include "bvkit/bvh.h"
#include "bvkit/compute.h"
#include "bvkit/kdop.h"
#include "bvkit/obb.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit {

/// A rigid motion x -> R x + t (R row-major). Build it with FromMatrix or
/// FromRt, which validate; the default is the identity.
struct RigidMotion {
  double r[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double t[3] = {0, 0, 0};

  /// From a row-major 4x4 [R t; 0 0 0 1] (the last row exactly 0 0 0 1).
  /// Throws InputError for a non-finite entry, an R that is not orthonormal
  /// within 1e-6 (every entry of R^T R - I) or has det R <= 0.
  static RigidMotion FromMatrix(const double m[16]);
  /// From row-major R (9 values) and t (3); validated as FromMatrix.
  static RigidMotion FromRt(const double r[9], const double t[3]);
};

/// Triangle a of the first mesh and triangle b of the second, as indices of
/// the original triangle numbering (the faces the trees were built on).
struct TrianglePair {
  uint32_t a, b;
  bool operator==(const TrianglePair& o) const { return a == o.a && b == o.b; }
  bool operator<(const TrianglePair& o) const { return a != o.a ? a < o.a : b < o.b; }
};

/// What a query did (for benchmarks and tuning).
struct CollideStats {
  uint64_t node_tests = 0;      ///< volume-volume overlap tests
  uint64_t leaf_pairs = 0;      ///< leaf pairs whose triangles were compared
  uint64_t triangle_tests = 0;  ///< exact triangle tests (after the triangle-box prefilter)
};

/// Every pair (i, j) of a's triangle i and b's triangle j that intersect,
/// b moved by b_to_a into a's frame (nullptr: the identity), sorted by
/// (i, j). A Bvh does not keep its vertices, so each tree comes with the
/// vertex view it was built on (or last refit with): the same count, and the
/// same values, which the node volumes must contain for the answer to be
/// complete. The moved vertices are R v + t rounded to double in a fixed
/// order (internal::Apply), as ReferenceCollide moves them; the answer is
/// exact for those. options.threads: 0 automatic, 1 serial, N at most N
/// (options.target is unused). Throws InputError for a tree of points, a
/// vertex view of another size, a custom k-DOP tree without the three axes
/// among its normals, or moved vertices that overflow.
std::vector<TrianglePair> Collide(const Bvh& a, const PointsView& a_vertices, const Bvh& b,
                                  const PointsView& b_vertices, const RigidMotion* b_to_a = nullptr,
                                  const Options& options = {}, CollideStats* stats = nullptr);

/// Whether Collide would return at least one pair; stops at the first found.
bool CollideAny(const Bvh& a, const PointsView& a_vertices, const Bvh& b, const PointsView& b_vertices,
                const RigidMotion* b_to_a = nullptr, const Options& options = {}, CollideStats* stats = nullptr);

/// Pairs (i, j), i < j, of intersecting triangles of one mesh that share no
/// vertex index (adjacent triangles always touch, so they are left out).
/// Sorted. For a deforming mesh: Refit the tree, then call this.
std::vector<TrianglePair> SelfCollide(const Bvh& tree, const PointsView& vertices, const Options& options = {},
                                      CollideStats* stats = nullptr);

/// The triangles (original indices, sorted) of a triangle tree that meet a
/// query volume (closed sets: touching counts). Node volumes are tested
/// conservatively as in Collide. The triangle test is exact for an Aabb
/// (a vertex inside, or the triangle meeting one of the box's 12 surface
/// triangles, by TrianglesIntersect). For a Sphere, Obb or Kdop it is a
/// floating-point test with the outward slack tau of Collide: every
/// triangle that meets the volume is returned, and a triangle that misses
/// it by less than about 2^-34 times the coordinates' magnitude may be too.
/// A Kdop query needs +x, +y, +z among its normals. Throws InputError for a
/// tree of points, a vertex view of another size or an empty volume.
std::vector<uint32_t> Overlap(const Bvh& tree, const PointsView& vertices, const Aabb& box);
std::vector<uint32_t> Overlap(const Bvh& tree, const PointsView& vertices, const Sphere& sphere);
std::vector<uint32_t> Overlap(const Bvh& tree, const PointsView& vertices, const Obb& obb);
std::vector<uint32_t> Overlap(const Bvh& tree, const PointsView& vertices, const Kdop& kdop);

}  // namespace bvkit
