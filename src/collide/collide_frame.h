// What one collision query precomputes once: the motion, the slab
// directions of both trees carried across it, and the slack tau that makes
// every node test conservative (docs/collide.md, "Node tests").
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bvkit/bvh.h"
#include "bvkit/vec3.h"
#include "collide/rigid_motion.h"

namespace bvkit::internal {

/// A direction d written as a non-negative combination of three slab
/// normals of the other tree, d ~ sum lam[k] s_k u[idx[k]] (s_k = -1 when
/// neg[k]), so that the support of that tree's k-DOP along d is at most
/// sum lam[k] (neg ? -lo : hi)[idx[k]]. The residual is within 2^-40 in the
/// 1-norm (covered by tau).
struct Cone {
  int idx[3] = {0, 1, 2};
  double lam[3] = {0, 0, 0};
  bool neg[3] = {false, false, false};
};

/// The cone of `normals` (and their negations) with the smallest sum of
/// weights that holds d, from the facets of their hull (made once per normal
/// set and kept); the three axes' octant always qualifies (normals holds +x,
/// +y, +z at axis[]) and is the answer where no facet solves. A set of more
/// than 64 normals is searched among the triples of d's 8 nearest instead.
Cone Decompose(const Vec3& d, const std::vector<Vec3>& normals, const int axis[3]);

/// The bound on |coordinate| of a sphere or OBB node's points used by
/// TreeFacts::magnitude (computed the same way where nodes are checked).
inline double VolumeMagnitude(const Sphere& s) {
  return std::fmax(std::fmax(std::fabs(s.center.x), std::fabs(s.center.y)), std::fabs(s.center.z)) +
         std::fabs(s.radius);
}
inline double VolumeMagnitude(const Obb& o) {
  return std::fmax(std::fmax(std::fabs(o.center.x), std::fabs(o.center.y)), std::fabs(o.center.z)) +
         std::fabs(o.half_extents.x) + std::fabs(o.half_extents.y) + std::fabs(o.half_extents.z);
}

/// Per-tree facts the node tests need.
struct TreeFacts {
  BvhVolume::Kind kind = BvhVolume::Kind::kAabb;
  bool slabs = false;       ///< AABB or k-DOP
  int axis[3] = {0, 1, 2};  ///< slab trees: the slabs along +x, +y, +z (the node's box)
  /// Bound on |coordinate| of every point of every node volume the node tests
  /// prune with: slab trees, the root box; sphere and OBB trees, 4 times the
  /// root's VolumeMagnitude, and a node above it is never pruned against.
  double magnitude = 0;
  bool finite = true;
};

/// The slab-slab node test of two slab trees, flattened for branch-free
/// loops: a's directions with an exact match in b, a's other directions
/// (b's interval from its cone), and b's directions without a match (a's
/// interval from its cone). A cone term reads the node's slab values as one
/// array v (v[c] = lo[c], v[k + c] = hi[c]): the cone's upper end is
/// sum w v[ih] and its lower end sum w v[il], w = +-lam (ConeInterval's sums).
struct SlabPlan {
  size_t ka = 0, kb = 0;              ///< slab counts of a and b
  bool identity = false;              ///< every a slab j matches b's slab j (same normals, R = I)
  std::vector<int> match_a, match_b;  ///< a's slab match_a[e] against b's slab match_b[e]
  std::vector<double> match_t;        ///< ... shifted by n_j . t
  struct Cones {
    std::vector<int> dir;     ///< the slab (of the tree the direction is from) tested
    std::vector<int> ih, il;  ///< 3 per direction, into the other node's v
    std::vector<double> w;    ///< 3 per direction
    std::vector<double> t;    ///< the shift n . t (a's cones) or fl(R u_i) . t (b's cones)
    size_t size() const { return dir.size(); }
  };
  Cones a;  ///< a's unmatched directions n_j, b's node bounded along R^T n_j
  Cones b;  ///< b's unmatched directions u_i, a's node bounded along fl(R u_i)
};

struct CollideFrame {
  RigidMotion motion;
  bool moved = false;        ///< b's vertices go through Apply (a motion was given)
  bool permutation = false;  ///< R is exactly a signed permutation (R^T n is exact)
  double tau = 0;            ///< slack added to every separation test
  bool prune = true;         ///< false when magnitudes are too large for the bound (no pruning)
  TreeFacts fa, fb;

  // a's slab directions n_j (slab trees): R^T n_j, n_j . t, and the slab of
  // b with exactly the direction R^T n_j (permutations only; -1 if none).
  std::vector<Vec3> a_dir_in_b;
  std::vector<double> a_dir_t;
  std::vector<int> a_match;
  std::vector<Cone> a_dir_cone;  ///< R^T n_j in b's slab normals (both slab trees)
  // b's slab directions u_i carried into a's frame: fl(R u_i), its . t, and
  // whether an a slab already tests that exact direction.
  std::vector<Vec3> b_dir_in_a;
  std::vector<double> b_dir_t;
  std::vector<uint8_t> b_matched;
  std::vector<Cone> b_dir_cone;  ///< fl(R u_i) in a's slab normals (both slab trees)
  SlabPlan plan;                 ///< both slab trees: the node test's loops
};

/// R^T w, evaluated in double.
inline Vec3 TransposeApply(const RigidMotion& m, const Vec3& w) {
  return {m.r[0][0] * w.x + m.r[1][0] * w.y + m.r[2][0] * w.z, m.r[0][1] * w.x + m.r[1][1] * w.y + m.r[2][1] * w.z,
          m.r[0][2] * w.x + m.r[1][2] * w.y + m.r[2][2] * w.z};
}
/// R w (no translation), evaluated in double.
inline Vec3 RotateOnly(const RigidMotion& m, const Vec3& w) {
  return {m.r[0][0] * w.x + m.r[0][1] * w.y + m.r[0][2] * w.z, m.r[1][0] * w.x + m.r[1][1] * w.y + m.r[1][2] * w.z,
          m.r[2][0] * w.x + m.r[2][1] * w.y + m.r[2][2] * w.z};
}

/// Facts of one tree (throws InputError for a points tree, or a custom k-DOP
/// tree without +x, +y, +z among its normals).
TreeFacts MakeTreeFacts(const Bvh& tree, const char* name);

/// The frame for a query of a against b moved by b_to_a (nullptr: none).
CollideFrame MakeCollideFrame(const Bvh& a, const Bvh& b, const RigidMotion* b_to_a);

}  // namespace bvkit::internal
