// Bvh: a bounding volume hierarchy over triangles or points, with node
// volumes of any type bvkit computes (docs/bvh.md).
//
// Built top-down (binned SAH or median split on primitive centroids) into a
// flat array of nodes in depth-first order: node i's left child is i + 1, its
// right child nodes[i].right, and its primitives are
// primitives()[first, first + count). Every node's volume contains every
// vertex of every primitive under it, exactly (as real numbers, from the
// stored values). The tree, its volumes and its bytes are the same for every
// thread count and target.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bvkit/aabb.h"
#include "bvkit/compute.h"
#include "bvkit/kdop.h"
#include "bvkit/obb.h"
#include "bvkit/points.h"
#include "bvkit/sphere.h"

namespace bvkit {

/// Which volume every node of a tree gets.
struct BvhVolume {
  enum class Kind : uint8_t { kAabb, kKdop, kSphere, kObb };
  Kind kind = Kind::kKdop;
  int k = 26;                                   ///< kKdop: 6, 14, 18, 26 or 98; 0 with custom normals
  std::vector<Vec3> normals;                    ///< kKdop with k == 0: the caller's directions
  SphereMethod sphere = SphereMethod::kEpos26;  ///< kSphere
  ObbMethod obb = ObbMethod::kDito26;           ///< kObb

  /// "aabb", "kdop6|14|18|26|98", "sphere:ritter|epos6|epos14|epos26|epos98|exact",
  /// "obb:dito26|dito14|pca" ("sphere" and "obb" alone: epos26, dito26).
  /// Throws InputError naming the valid names.
  static BvhVolume Parse(const std::string& name);
  static BvhVolume Custom(const Vec3* directions, size_t count);
  /// The name Parse accepts ("kdop" for a custom set).
  std::string Name() const;
};

enum class BvhSplit : uint8_t { kSah, kMedian };
/// "sah" or "median"; throws InputError.
BvhSplit ParseBvhSplit(const std::string& name);

struct BvhOptions {
  BvhVolume volume;
  BvhSplit split = BvhSplit::kSah;
  /// The most primitives in a leaf (>= 1): a node with at most this many is
  /// a leaf. The median split fills every leaf but one to exactly this size.
  size_t leaf_size = 4;
  Options options;  ///< target and threads
};

/// One node: 12 bytes. A leaf has right == 0 (the root is never a child).
struct BvhNode {
  uint32_t first = 0;  ///< first position in primitives()
  uint32_t count = 0;  ///< primitives under the node
  uint32_t right = 0;  ///< right child's index (the left one is this + 1); 0 for a leaf
  bool leaf() const { return right == 0; }
};

class Bvh {
 public:
  Bvh();
  ~Bvh();
  Bvh(Bvh&&) noexcept;
  Bvh& operator=(Bvh&&) noexcept;
  Bvh(const Bvh&);
  Bvh& operator=(const Bvh&);

  /// A tree over triangles faces[3 j .. 3 j + 2] (indices into `vertices`,
  /// uint32 or int64). Throws InputError on no faces, an index out of range or
  /// negative, a NaN or infinite vertex, leaf_size 0, an unknown target or
  /// volume. Degenerate triangles are bounded like any other.
  static Bvh BuildTriangles(const PointsView& vertices, const uint32_t* faces, size_t face_count,
                            const BvhOptions& options = {});
  static Bvh BuildTriangles(const PointsView& vertices, const int64_t* faces, size_t face_count,
                            const BvhOptions& options = {});
  /// A tree whose primitives are the points themselves.
  static Bvh BuildPoints(const PointsView& points, const BvhOptions& options = {});

  /// Recomputes every node volume for moved vertices (same count, same
  /// topology). Validates first: on a wrong count or a non-finite vertex it
  /// throws InputError and leaves the tree unchanged. After the first call it
  /// allocates nothing. The result equals a fresh computation of every node's
  /// volume from its points (and, for AABB and k-DOP trees, the volumes of a
  /// tree built with the same topology).
  void Refit(const PointsView& vertices, const Options& options = {});

  bool triangles() const;
  const BvhVolume& volume() const;
  BvhSplit split() const;
  size_t leaf_size() const;
  size_t vertex_count() const;  ///< vertices (or points) the tree was built on
  size_t primitive_count() const;
  const std::vector<BvhNode>& nodes() const;
  /// Original primitive indices in tree order (a permutation).
  const std::vector<uint32_t>& primitives() const;
  /// Triangle corners in tree order: faces of primitives()[p] at 3 p .. 3 p + 2 (empty for points).
  const std::vector<uint32_t>& faces() const;
  /// The normals of the slabs (AABB: the three axes) and the tree-wide local
  /// origin the k-DOP projections are taken relative to.
  const std::vector<Vec3>& slab_normals() const;
  Vec3 origin() const;
  /// AABB and k-DOP trees: node i's bounds along slab d are
  /// slab_lo()[i * slab_count() + d] .. slab_hi()[...], float32 rounded
  /// outward from the double bounds (so they still contain every vertex).
  size_t slab_count() const;
  const std::vector<float>& slab_lo() const;
  const std::vector<float>& slab_hi() const;
  /// Sphere and OBB trees.
  const std::vector<Sphere>& spheres() const;
  const std::vector<Obb>& obbs() const;

  Aabb NodeAabb(size_t i) const;  ///< AABB trees (and the box of a k-DOP's axis slabs)
  Kdop NodeKdop(size_t i) const;  ///< AABB and k-DOP trees
  /// Depth of every node (root 0).
  std::vector<uint32_t> Depths() const;
  /// Bytes the tree holds (nodes, volumes, permutation, faces), excluding the
  /// refit workspace.
  size_t TreeBytes() const;
  /// Surface-area cost of the tree's AABBs (k-DOP trees: their axis slabs):
  /// sum over inner nodes of area / root area + leaves' area * count / root area.
  double SahCost() const;

  /// A versioned binary form ("BVKITBVH", version, sizes, arrays).
  std::vector<uint8_t> ToBytes() const;
  /// Rejects a truncated, corrupted or foreign buffer with InputError.
  static Bvh FromBytes(const uint8_t* data, size_t size);

  struct State;  ///< the implementation (src/bvh/bvh_state.h)
  const State& state() const { return *state_; }

 private:
  std::unique_ptr<State> state_;
};

}  // namespace bvkit
