// Bvh: structure, exact containment, node volumes equal to a from-scratch
// computation, determinism over threads and targets, refit, bytes, bad input.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cfenv>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "base/kdop_raw.h"
#include "bvh/bvh_obb_fit.h"
#include "bvh/bvh_state.h"
#include "bvkit/bvkit.h"
#include "core/engine.h"
#include "core/obb_rounding.h"
#include "core/target_select.h"
#include "testing/bvh_meshes.h"
#include "testing/exact.h"
#include "testing/meshes.h"

namespace bvkit {
namespace {

using testing::TriangleMesh;

BvhOptions Opts(const std::string& bv, const std::string& split = "sah", size_t leaf = 4, int threads = 1,
                const std::string& target = "") {
  BvhOptions o;
  o.volume = BvhVolume::Parse(bv);
  o.split = ParseBvhSplit(split);
  o.leaf_size = leaf;
  o.options.threads = threads;
  o.options.target = target;
  return o;
}

PointsView View(const std::vector<double>& xyz) { return PointsView::Interleaved(xyz.data(), xyz.size() / 3); }
PointsView View(const std::vector<float>& xyz) { return PointsView::Interleaved(xyz.data(), xyz.size() / 3); }

/// Buffer indices of node i's vertices (the corners of its primitives, in tree order).
std::vector<uint32_t> NodeVertices(const Bvh& t, size_t i) {
  const BvhNode& n = t.nodes()[i];
  std::vector<uint32_t> out;
  for (size_t p = n.first; p < n.first + n.count; ++p) {
    if (t.triangles()) {
      for (int c = 0; c < 3; ++c) out.push_back(t.faces()[3 * p + c]);
    } else {
      out.push_back(t.primitives()[p]);
    }
  }
  return out;
}

/// Ranges, children, depth-first order, leaf sizes, the permutation, the faces.
void ExpectValidStructure(const Bvh& t, const std::vector<uint32_t>* faces) {
  const auto& nodes = t.nodes();
  const size_t m = t.primitive_count();
  ASSERT_FALSE(nodes.empty());
  EXPECT_EQ(nodes[0].first, 0u);
  EXPECT_EQ(nodes[0].count, m);
  std::vector<int> in_leaf(m, 0);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const BvhNode& n = nodes[i];
    ASSERT_GT(n.count, 0u) << i;
    if (n.leaf()) {
      EXPECT_LE(n.count, t.leaf_size()) << i;
      for (size_t p = n.first; p < n.first + n.count; ++p) ++in_leaf[p];
      continue;
    }
    EXPECT_GT(n.count, t.leaf_size()) << i;
    ASSERT_LT(n.right, nodes.size());
    const BvhNode& l = nodes[i + 1];
    const BvhNode& r = nodes[n.right];
    EXPECT_EQ(l.first, n.first) << i;
    EXPECT_EQ(l.first + l.count, r.first) << i;
    EXPECT_EQ(l.count + r.count, n.count) << i;
  }
  for (size_t p = 0; p < m; ++p) ASSERT_EQ(in_leaf[p], 1) << "position " << p;
  std::vector<uint32_t> sorted = t.primitives();
  std::sort(sorted.begin(), sorted.end());
  for (size_t p = 0; p < m; ++p) ASSERT_EQ(sorted[p], p);
  if (faces != nullptr) {
    for (size_t p = 0; p < m; ++p) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(t.faces()[3 * p + c], (*faces)[3 * t.primitives()[p] + c]);
    }
  }
}

Kdop ObbSlabs(const Obb& obb) {
  Kdop k;
  k.normals.assign(obb.axes.begin(), obb.axes.end());
  k.lo.assign(obb.lo.begin(), obb.lo.end());
  k.hi.assign(obb.hi.begin(), obb.hi.end());
  return k;
}

/// Every vertex under node i inside node i's volume, exactly (GMP).
::testing::AssertionResult NodeContains(const Bvh& t, size_t i, const PointsView& v) {
  for (uint32_t k : NodeVertices(t, i)) {
    const double x = v.Coord(k, 0), y = v.Coord(k, 1), z = v.Coord(k, 2);
    bool in = false;
    switch (t.volume().kind) {
      case BvhVolume::Kind::kAabb: in = testing::ExactlyInAabb(t.NodeAabb(i), x, y, z); break;
      case BvhVolume::Kind::kKdop: in = testing::ExactlyInKdop(t.NodeKdop(i), x, y, z); break;
      case BvhVolume::Kind::kSphere: in = testing::ExactlyInSphere(t.spheres()[i], x, y, z); break;
      case BvhVolume::Kind::kObb: in = testing::ExactlyInKdop(ObbSlabs(t.obbs()[i]), x, y, z); break;
    }
    if (!in) {
      return ::testing::AssertionFailure()
             << t.volume().Name() << " node " << i << " misses vertex " << k << " " << testing::FormatPoint(x, y, z);
    }
  }
  return ::testing::AssertionSuccess();
}

/// Node i's stored bounds against the library's own k-DOP pass over node i's
/// vertices at the tree's origin, finished and rounded to float outward.
::testing::AssertionResult NodeMatchesScratch(const Bvh& t, size_t i, const PointsView& v) {
  const std::vector<uint32_t> list = NodeVertices(t, i);
  const PointsView sub = v.WithIndices(list.data(), list.size());
  const size_t m = t.slab_count();
  std::vector<double> lo(m), hi(m);
  if (t.volume().kind == BvhVolume::Kind::kAabb) {
    const Aabb box = ComputeAabb(sub);
    for (int c = 0; c < 3; ++c) lo[c] = box.lo[c], hi[c] = box.hi[c];
  } else {
    const NormalSet normals = t.volume().k == 0
                                  ? NormalSet::Custom(t.volume().normals.data(), t.volume().normals.size())
                                  : NormalSet::Fixed(t.volume().k);
    const internal::Exec exec{internal::ResolveTarget("scalar"), 1};
    const internal::KdopRaw raw = internal::KdopPassAt(sub, normals, false, t.origin(), exec);
    internal::FinishKdopInto(raw, normals, v.type, lo.data(), hi.data());
  }
  for (size_t d = 0; d < m; ++d) {
    const float want_lo = [&] {
      float f = static_cast<float>(lo[d] + 0.0);
      return double(f) > lo[d] ? std::nextafter(f, -INFINITY) : f;
    }();
    const float want_hi = [&] {
      float f = static_cast<float>(hi[d] + 0.0);
      return double(f) < hi[d] ? std::nextafter(f, INFINITY) : f;
    }();
    const float got_lo = t.slab_lo()[i * m + d], got_hi = t.slab_hi()[i * m + d];
    if (std::memcmp(&got_lo, &want_lo, 4) != 0 || std::memcmp(&got_hi, &want_hi, 4) != 0) {
      return ::testing::AssertionFailure()
             << t.volume().Name() << " node " << i << " slab " << d << ": tree [" << got_lo << ", " << got_hi
             << "], from scratch [" << want_lo << ", " << want_hi << "]";
    }
  }
  return ::testing::AssertionSuccess();
}

/// Nodes to check: all of them when few, else a fixed sample (the root, the
/// first levels, and every stride-th node).
std::vector<size_t> Sample(const Bvh& t, size_t all_below = 4000) {
  std::vector<size_t> out;
  const size_t n = t.nodes().size();
  const size_t stride = n < all_below ? 1 : n / 1500;
  for (size_t i = 0; i < n; ++i) {
    if (i < 64 || i % stride == 0) out.push_back(i);
  }
  return out;
}

const char* const kSlabVolumes[] = {"aabb", "kdop6", "kdop14", "kdop18", "kdop26", "kdop98"};

TEST(BvhBuild, IcosphereStructureContainmentAndScratchForEveryVolumeAndSplit) {
  const TriangleMesh mesh = testing::Icosphere(3, 0.2, 7);  // 1280 triangles
  for (bool f32 : {false, true}) {
    std::vector<float> xyz32(mesh.xyz.begin(), mesh.xyz.end());
    const PointsView v = f32 ? View(xyz32) : View(mesh.xyz);
    for (const char* bv : kSlabVolumes) {
      for (const char* split : {"sah", "median"}) {
        for (size_t leaf : {1, 4, 7}) {
          SCOPED_TRACE(std::string(bv) + " " + split + " leaf " + std::to_string(leaf) + (f32 ? " f32" : " f64"));
          const Bvh t = Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), Opts(bv, split, leaf));
          ExpectValidStructure(t, &mesh.faces);
          for (size_t i = 0; i < t.nodes().size(); ++i) {
            ASSERT_TRUE(NodeContains(t, i, v));
            ASSERT_TRUE(NodeMatchesScratch(t, i, v));
          }
        }
      }
    }
  }
}

TEST(BvhBuild, MedianFillsEveryLeafButOne) {
  const TriangleMesh mesh = testing::Icosphere(3, 0.1, 3);
  for (size_t leaf : {1, 3, 4, 8}) {
    const Bvh t =
        Bvh::BuildTriangles(View(mesh.xyz), mesh.faces.data(), mesh.face_count(), Opts("aabb", "median", leaf));
    size_t partial = 0, leaves = 0;
    for (const BvhNode& n : t.nodes()) {
      if (!n.leaf()) continue;
      ++leaves;
      partial += n.count != leaf;
    }
    EXPECT_LE(partial, 1u) << leaf;
    EXPECT_EQ(leaves, (mesh.face_count() + leaf - 1) / leaf) << leaf;
  }
}

/// The OBB nodes below kObbSearchCorners corners: each is FitSmallObb of its
/// points (its leaves' distinct corners, each leaf's in the order of their
/// first corner, the leaves in tree order) with the principal axes of its
/// moments (the sums over a leaf's points of (p - origin) * scale and their
/// outer products, a parent's the sum of its children's, left first) and its
/// parent's axes, computed again node by node here (the tree computes them
/// subtree by subtree, in parallel), and its slab box is no larger than the
/// exact AABB of its vertices (the axis frame competes) nor, up to the slabs'
/// padding, than its box along the parent's axes.
void ExpectSmallObbNodes(const Bvh& t, const PointsView& v) {
  std::vector<size_t> parent(t.nodes().size(), 0);
  for (size_t i = 0; i < t.nodes().size(); ++i) {
    if (!t.nodes()[i].leaf()) parent[i + 1] = parent[t.nodes()[i].right] = i;
  }
  const Vec3 origin = t.origin();
  const double scale = bvh_internal::ObbMomentScale(ComputeAabb(v), origin);
  auto leaf_points = [&](size_t i) {
    std::vector<uint32_t> list;
    for (uint32_t k : NodeVertices(t, i)) {
      if (std::find(list.begin(), list.end(), k) == list.end()) list.push_back(k);
    }
    return list;
  };
  auto points = [&](size_t i) {
    std::vector<uint32_t> list;
    size_t end = i;
    while (!t.nodes()[end].leaf()) end = t.nodes()[end].right;
    for (size_t j = i; j <= end; ++j) {
      if (!t.nodes()[j].leaf()) continue;
      const std::vector<uint32_t> l = leaf_points(j);
      list.insert(list.end(), l.begin(), l.end());
    }
    return list;
  };
  // Moments by their definition: leaves summed over their points in order.
  std::vector<bvh_internal::ObbMoments> m(t.nodes().size());
  for (size_t i = t.nodes().size(); i-- > 0;) {
    const BvhNode& n = t.nodes()[i];
    if (!n.leaf()) {
      m[i] = m[i + 1];
      m[i].Add(m[n.right]);
      continue;
    }
    for (uint32_t k : leaf_points(i)) {
      double q[3];
      for (int c = 0; c < 3; ++c) q[c] = (v.Coord(k, c) - origin[c]) * scale;
      m[i].n += 1;
      for (int c = 0; c < 3; ++c) m[i].s[c] += q[c];
      const double ss[6] = {q[0] * q[0], q[0] * q[1], q[0] * q[2], q[1] * q[1], q[1] * q[2], q[2] * q[2]};
      for (int c = 0; c < 6; ++c) m[i].ss[c] += ss[c];
    }
  }
  size_t small = 0;
  for (size_t i = 0; i < t.nodes().size(); ++i) {
    const BvhNode& n = t.nodes()[i];
    if (3 * n.count >= bvh_internal::kObbSearchCorners) continue;
    ++small;
    const Obb& got = t.obbs()[i];
    std::vector<double> x, y, z;
    for (uint32_t k : points(i)) x.push_back(v.Coord(k, 0)), y.push_back(v.Coord(k, 1)), z.push_back(v.Coord(k, 2));
    const Obb want = bvh_internal::FitSmallObb(x.data(), y.data(), z.data(), x.size(), bvh_internal::MomentFrame(m[i]),
                                               i == 0 ? nullptr : &t.obbs()[parent[i]].axes);
    ASSERT_EQ(got, want) << "node " << i;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double plo[3] = {INFINITY, INFINITY, INFINITY}, phi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t k : NodeVertices(t, i)) {
      const Vec3 p(v.Coord(k, 0), v.Coord(k, 1), v.Coord(k, 2));
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
        if (i > 0) {
          const double d = Dot(t.obbs()[parent[i]].axes[c], p);
          plo[c] = std::min(plo[c], d), phi[c] = std::max(phi[c], d);
        }
      }
    }
    double box = 1.0, slabs = 1.0, along_parent = 1.0;
    for (int c = 0; c < 3; ++c) box *= hi[c] - lo[c], slabs *= got.hi[c] - got.lo[c], along_parent *= phi[c] - plo[c];
    EXPECT_LE(slabs, box * (1 + 1e-12)) << "node " << i;  // the axis rule reorders the product
    if (i > 0) EXPECT_LE(slabs, along_parent * (1 + 1e-9) + 1e-12) << "node " << i;
  }
  EXPECT_GT(small, 0u);
}

/// The median split by its definition, brute force: every inner node's left
/// child holds the smallest of its primitives by (centroid[axis], index) along
/// the widest centroid extent (the first axis on ties), as many as the leaf
/// size times half the leaves rounded up. Centroids as the build forms them:
/// the midpoint of the primitive's box rounded to float (the build's scaling
/// by a power of two changes no comparison).
void ExpectMedianSplits(const Bvh& t, const std::vector<std::array<float, 3>>& centroid) {
  const size_t leaf = t.leaf_size();
  for (size_t i = 0; i < t.nodes().size(); ++i) {
    const BvhNode& n = t.nodes()[i];
    if (n.leaf()) continue;
    std::vector<uint32_t> ids(t.primitives().begin() + n.first, t.primitives().begin() + n.first + n.count);
    int axis = -1;
    float widest = 0.0f;
    for (int c = 0; c < 3; ++c) {
      float lo = INFINITY, hi = -INFINITY;
      for (uint32_t id : ids) lo = std::min(lo, centroid[id][c]), hi = std::max(hi, centroid[id][c]);
      if (hi - lo > widest) widest = hi - lo, axis = c;
    }
    const size_t leaves = (n.count + leaf - 1) / leaf;
    const size_t left = (leaves + 1) / 2 * leaf;
    ASSERT_EQ(t.nodes()[i + 1].count, left) << "node " << i;
    if (axis < 0) continue;  // all centroids equal: any split
    std::vector<uint32_t> sorted = ids;
    std::sort(sorted.begin(), sorted.end(), [&](uint32_t x, uint32_t y) {
      return centroid[x][axis] < centroid[y][axis] || (centroid[x][axis] == centroid[y][axis] && x < y);
    });
    std::vector<uint32_t> want(sorted.begin(), sorted.begin() + left), got(ids.begin(), ids.begin() + left);
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, want) << "node " << i;
  }
}

TEST(BvhBuild, MedianSplitTakesTheSmallestByCentroidThenIndex) {
  const TriangleMesh mesh = testing::Icosphere(3, 0.2, 7);
  std::vector<std::array<float, 3>> tri(mesh.face_count());
  for (size_t j = 0; j < mesh.face_count(); ++j) {
    for (int c = 0; c < 3; ++c) {
      double lo = INFINITY, hi = -INFINITY;
      for (int k = 0; k < 3; ++k)
        lo = std::min(lo, mesh.xyz[3 * mesh.faces[3 * j + k] + c]),
        hi = std::max(hi, mesh.xyz[3 * mesh.faces[3 * j + k] + c]);
      tri[j][c] = 0.5f * static_cast<float>(lo) + 0.5f * static_cast<float>(hi);
    }
  }
  // Points on a coarse grid: many equal centroids, so the index decides.
  std::vector<double> grid;
  std::vector<std::array<float, 3>> at;
  std::mt19937 rng(3);
  for (int i = 0; i < 3000; ++i) {
    const double p[3] = {double(rng() % 5), double(rng() % 3) * 0.5, double(rng() % 7) * 0.25};
    grid.insert(grid.end(), p, p + 3);
    at.push_back({float(p[0]), float(p[1]), float(p[2])});
  }
  for (size_t leaf : {1, 3, 4}) {
    for (int threads : {1, 2}) {
      SCOPED_TRACE("leaf " + std::to_string(leaf) + " threads " + std::to_string(threads));
      ExpectMedianSplits(Bvh::BuildTriangles(View(mesh.xyz), mesh.faces.data(), mesh.face_count(),
                                             Opts("aabb", "median", leaf, threads)),
                         tri);
      ExpectMedianSplits(Bvh::BuildPoints(View(grid), Opts("aabb", "median", leaf, threads)), at);
    }
  }
}

::testing::AssertionResult FrameContainsExactly(const Obb& obb, const std::vector<Vec3>& pts) {
  std::vector<double> xyz;
  xyz.reserve(3 * pts.size());
  for (const Vec3& p : pts) xyz.insert(xyz.end(), {p.x, p.y, p.z});
  return testing::FrameContainsExactly(obb, xyz);
}

TEST(BvhBuild, ObbNodesFrameFormContainsTheirVerticesExactly) {
  // Every node's center and half-extents (the small nodes' a priori bounds,
  // the large nodes' ComputeObb), near the origin and far from it with a
  // small extent (where the roundings are largest relative to the box).
  const TriangleMesh mesh = testing::Icosphere(3, 0.3, 5);
  for (const double offset : {0.0, 1e6}) {
    std::vector<double> xyz = mesh.xyz;
    for (size_t i = 0; i < xyz.size(); ++i) xyz[i] = offset == 0 ? xyz[i] : offset + 1e-3 * xyz[i];
    for (const char* bv : {"obb:dito26", "obb:pca"}) {
      SCOPED_TRACE(std::string(bv) + " offset " + std::to_string(offset));
      const Bvh t = Bvh::BuildTriangles(View(xyz), mesh.faces.data(), mesh.face_count(), Opts(bv, "median", 4));
      const PointsView v = View(xyz);
      for (size_t i = 0; i < t.nodes().size(); ++i) {
        std::vector<Vec3> pts;
        for (uint32_t k : NodeVertices(t, i)) pts.emplace_back(v.Coord(k, 0), v.Coord(k, 1), v.Coord(k, 2));
        ASSERT_TRUE(FrameContainsExactly(t.obbs()[i], pts)) << "node " << i;
        const double size = offset == 0 ? 2.0 : 2e-3;  // the padding stays tiny: no half-extent beyond the mesh
        for (int c = 0; c < 3; ++c) ASSERT_LT(t.obbs()[i].half_extents[c], size) << "node " << i;
      }
    }
  }
}

TEST(BvhBuild, LargeObbNodesAreTheSingleVolumeOfTheirVertices) {
  // 20,480 triangles: the top nodes have at least kObbSearchCorners corners
  // and take ComputeObb of their distinct vertices (in the order of their
  // first corner); every node's slabs and frame form contain its vertices.
  const TriangleMesh mesh = testing::Icosphere(5, 0.3, 5);
  const PointsView v = View(mesh.xyz);
  const Bvh t = Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), Opts("obb:dito26", "median", 4, 2));
  size_t large = 0;
  for (size_t i = 0; i < t.nodes().size(); ++i) {
    ASSERT_TRUE(NodeContains(t, i, v)) << "node " << i;
    std::vector<Vec3> pts;
    for (uint32_t k : NodeVertices(t, i)) pts.emplace_back(v.Coord(k, 0), v.Coord(k, 1), v.Coord(k, 2));
    if (i % 7 == 0 || 3 * t.nodes()[i].count >= bvh_internal::kObbSearchCorners) {
      ASSERT_TRUE(FrameContainsExactly(t.obbs()[i], pts)) << "node " << i;
    }
    if (3 * t.nodes()[i].count < bvh_internal::kObbSearchCorners) continue;
    ++large;
    std::vector<uint32_t> list;
    std::vector<char> seen(mesh.vertex_count(), 0);
    for (uint32_t k : NodeVertices(t, i)) {
      if (!seen[k]) seen[k] = 1, list.push_back(k);
    }
    EXPECT_EQ(t.obbs()[i], ComputeObb(v.WithIndices(list.data(), list.size()), ObbMethod::kDito26)) << "node " << i;
  }
  EXPECT_GE(large, 3u);
}

TEST(BvhBuild, SphereAndObbTreesContainTheirVertices) {
  const TriangleMesh mesh = testing::Icosphere(2, 0.3, 11);  // 320 triangles
  const PointsView v = View(mesh.xyz);
  for (const char* bv : {"sphere:ritter", "sphere:epos6", "sphere:epos14", "sphere:epos26", "sphere:exact",
                         "obb:dito26", "obb:dito14", "obb:pca"}) {
    SCOPED_TRACE(bv);
    const Bvh t = Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), Opts(bv, "sah", 4));
    ExpectValidStructure(t, &mesh.faces);
    for (size_t i = 0; i < t.nodes().size(); ++i) ASSERT_TRUE(NodeContains(t, i, v));
    // Each sphere node's volume, and each OBB node's of at least
    // kObbSearchCorners corners (none here: the root has 960), is the library's single
    // volume of its distinct vertices in the order of their first corner.
    for (size_t i : {size_t{0}, t.nodes().size() / 2, t.nodes().size() - 1}) {
      std::vector<uint32_t> list;
      for (uint32_t k : NodeVertices(t, i)) {
        if (std::find(list.begin(), list.end(), k) == list.end()) list.push_back(k);
      }
      const PointsView sub = v.WithIndices(list.data(), list.size());
      if (t.volume().kind == BvhVolume::Kind::kSphere) {
        EXPECT_EQ(t.spheres()[i], ComputeSphere(sub, t.volume().sphere));
      } else if (3 * t.nodes()[i].count >= bvh_internal::kObbSearchCorners) {
        EXPECT_EQ(t.obbs()[i], ComputeObb(sub, t.volume().obb));
      }
    }
    if (t.volume().kind == BvhVolume::Kind::kObb) ExpectSmallObbNodes(t, v);
  }
}

TEST(BvhBuild, CustomNormalSet) {
  const TriangleMesh mesh = testing::Icosphere(2, 0.2, 5);
  const Vec3 dirs[] = {{1, 0, 0}, {0.3, 1, 0}, {0, 0.2, 1}, {1, 1, 1}, {1, -2, 0.5}};
  BvhOptions o;
  o.volume = BvhVolume::Custom(dirs, 5);
  const PointsView v = View(mesh.xyz);
  const Bvh t = Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), o);
  EXPECT_EQ(t.slab_count(), 5u);
  for (size_t i = 0; i < t.nodes().size(); ++i) {
    ASSERT_TRUE(NodeContains(t, i, v));
    ASSERT_TRUE(NodeMatchesScratch(t, i, v));
  }
}

TEST(BvhBuild, PointTrees) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> xyz(3 * 5000);
  for (double& x : xyz) x = g(rng);
  const PointsView v = View(xyz);
  for (const char* bv : {"aabb", "kdop26", "sphere:epos26", "obb:dito26"}) {
    for (const char* split : {"sah", "median"}) {
      SCOPED_TRACE(std::string(bv) + split);
      const Bvh t = Bvh::BuildPoints(v, Opts(bv, split, 8));
      ExpectValidStructure(t, nullptr);
      EXPECT_TRUE(t.faces().empty());
      for (size_t i : Sample(t)) {
        ASSERT_TRUE(NodeContains(t, i, v));
        if (t.slab_count() > 0) ASSERT_TRUE(NodeMatchesScratch(t, i, v));
      }
    }
  }
}

TEST(BvhBuild, AdversarialVertexSets) {
  // All one point; collinear; coplanar; duplicates; huge and tiny coordinates.
  std::vector<std::vector<double>> sets;
  std::vector<double> same(3 * 64, 0.5);
  sets.push_back(same);
  std::vector<double> line, plane, huge, tiny, dup, far;
  for (int i = 0; i < 90; ++i) {
    line.insert(line.end(), {i * 0.1, i * 0.2, -i * 0.3});
    plane.insert(plane.end(), {std::sin(i) * 3, std::cos(i * 1.7), 2.0});
    huge.insert(huge.end(), {1e300 * std::sin(i), -1e300 * std::cos(i), 1.7e308 * (i % 2 ? 1 : -1)});
    tiny.insert(tiny.end(), {1e-310 * i, 5e-324 * (i % 7), -1e-300 * std::cos(i)});
    dup.insert(dup.end(), {double(i % 3), double(i % 3), 1.0});
    // Far from 0 with a small extent: the OBB slabs' rounding is largest relative to the box.
    far.insert(far.end(), {1e7 + 1e-3 * std::sin(i), -3e7 + 1e-3 * std::cos(2.1 * i), 5e6 + 1e-4 * i});
  }
  for (auto* s : {&line, &plane, &huge, &tiny, &dup, &far}) sets.push_back(*s);
  for (const auto& xyz : sets) {
    const size_t n = xyz.size() / 3;
    std::vector<uint32_t> faces;
    for (uint32_t j = 0; j + 2 < n; ++j) faces.insert(faces.end(), {j, j + 1, j + 2});
    const PointsView v = View(xyz);
    for (const char* bv : {"aabb", "kdop14", "kdop26", "sphere:exact", "obb:dito26", "obb:pca"}) {
      for (const char* split : {"sah", "median"}) {
        SCOPED_TRACE(std::string(bv) + " " + split + " first point " + testing::FormatPoint(xyz[0], xyz[1], xyz[2]));
        const Bvh t = Bvh::BuildTriangles(v, faces.data(), faces.size() / 3, Opts(bv, split, 2));
        ExpectValidStructure(t, &faces);
        for (size_t i = 0; i < t.nodes().size(); ++i) ASSERT_TRUE(NodeContains(t, i, v));
      }
    }
    // The slab trees' finish (one direction per lane on SIMD targets) gives
    // the scalar reference's bits on these sets too: zeros, subnormals, one point.
    std::vector<float> xyz32(xyz.begin(), xyz.end());
    const bool fits_float = std::all_of(xyz.begin(), xyz.end(), [](double c) { return std::abs(c) <= FLT_MAX; });
    for (bool f32 : {false, true}) {
      if (f32 && !fits_float) continue;
      const PointsView vt = f32 ? View(xyz32) : v;
      for (const char* bv : {"kdop14", "kdop18", "kdop26"}) {
        const std::vector<uint8_t> want =
            Bvh::BuildTriangles(vt, faces.data(), faces.size() / 3, Opts(bv, "sah", 2, 1, "scalar")).ToBytes();
        for (const std::string& target : internal::AvailableTargetNames()) {
          SCOPED_TRACE(std::string(bv) + " " + target + (f32 ? " f32" : " f64") + " first point " +
                       testing::FormatPoint(xyz[0], xyz[1], xyz[2]));
          EXPECT_EQ(Bvh::BuildTriangles(vt, faces.data(), faces.size() / 3, Opts(bv, "sah", 2, 1, target)).ToBytes(),
                    want);
        }
      }
    }
    EXPECT_EQ(std::fegetround(), FE_TONEAREST) << "the finish's rounding modes were not undone";
  }
}

TEST(BvhBuild, StridedAndPackedFloatBuffersGiveTheSameTree) {
  const TriangleMesh mesh = testing::Icosphere(3, 0.2, 9);
  std::vector<float> packed(mesh.xyz.begin(), mesh.xyz.end());
  std::vector<float> strided(8 * mesh.vertex_count(), -7.0f);  // position, then 5 other floats
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    for (int c = 0; c < 3; ++c) strided[8 * i + c] = packed[3 * i + c];
  }
  std::vector<int64_t> faces64(mesh.faces.begin(), mesh.faces.end());
  for (const char* bv : {"aabb", "kdop26"}) {
    const Bvh a = Bvh::BuildTriangles(View(packed), mesh.faces.data(), mesh.face_count(), Opts(bv));
    const Bvh b = Bvh::BuildTriangles(PointsView::Interleaved(strided.data(), mesh.vertex_count(), 32), faces64.data(),
                                      mesh.face_count(), Opts(bv));
    EXPECT_EQ(a.ToBytes(), b.ToBytes()) << bv;
  }
}

TEST(BvhBuild, SameBytesForEveryThreadCountAndTarget) {
  const TriangleMesh mesh = testing::Icosphere(5, 0.3, 1);  // 20,480 triangles: subtree tasks run
  std::vector<float> xyz32(mesh.xyz.begin(), mesh.xyz.end());
  for (const char* bv : {"aabb", "kdop18", "kdop26", "sphere:epos26", "obb:dito26"}) {
    for (const char* split : {"sah", "median"}) {
      for (bool f32 : {true, false}) {
        // One sphere and one OBB case (small nodes fitted across subtree tasks) are enough time.
        const bool fitted = std::string(bv) == "sphere:epos26" || std::string(bv) == "obb:dito26";
        if (fitted && (f32 || std::string(split) == "median")) continue;
        const PointsView v = f32 ? View(xyz32) : View(mesh.xyz);
        const std::vector<uint8_t> want =
            Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), Opts(bv, split, 4, 1, "scalar")).ToBytes();
        for (const std::string& target : internal::AvailableTargetNames()) {
          for (int threads : {1, 2, 8, 0}) {
            SCOPED_TRACE(std::string(bv) + " " + split + " " + target + " threads " + std::to_string(threads));
            const Bvh t =
                Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), Opts(bv, split, 4, threads, target));
            ASSERT_EQ(t.ToBytes(), want);
          }
        }
      }
    }
  }
}

TEST(BvhBuild, SameBytesWithParallelBinning) {
  // Over 128k primitives: the top nodes bin in parallel chunks.
  std::mt19937 rng(9);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> xyz(3 * 150000);
  for (float& x : xyz) x = g(rng);
  const std::vector<uint8_t> want = Bvh::BuildPoints(View(xyz), Opts("kdop26", "sah", 4, 1, "scalar")).ToBytes();
  for (int threads : {2, 8}) {
    EXPECT_EQ(Bvh::BuildPoints(View(xyz), Opts("kdop26", "sah", 4, threads)).ToBytes(), want) << threads;
  }
}

TEST(BvhBuild, LargeSetsSplitInParallelAsTheDefinitionSays) {
  // Over 128k primitives: the median's radix sorts run in chunks and the top
  // nodes mark and partition in parallel; the SAH's top nodes partition in
  // chunks. Points on a coarse grid, so that the index decides most ties.
  std::mt19937 rng(11);
  std::vector<double> grid;
  std::vector<std::array<float, 3>> at;
  for (int i = 0; i < 150000; ++i) {
    const double p[3] = {double(rng() % 61), double(rng() % 37) * 0.5, double(rng() % 53) * 0.25};
    grid.insert(grid.end(), p, p + 3);
    at.push_back({float(p[0]), float(p[1]), float(p[2])});
  }
  for (const char* split : {"median", "sah"}) {
    const std::vector<uint8_t> want = Bvh::BuildPoints(View(grid), Opts("aabb", split, 4, 1)).ToBytes();
    for (int threads : {2, 8}) {
      SCOPED_TRACE(std::string(split) + " threads " + std::to_string(threads));
      const Bvh t = Bvh::BuildPoints(View(grid), Opts("aabb", split, 4, threads));
      EXPECT_EQ(t.ToBytes(), want);
      if (std::string(split) == "median") ExpectMedianSplits(t, at);
    }
  }
  // Triangles: the faces are checked and permuted in parallel chunks.
  const TriangleMesh mesh = testing::Icosphere(7, 0.1, 5);  // 327,680 triangles
  for (const char* split : {"median", "sah"}) {
    const std::vector<uint8_t> want =
        Bvh::BuildTriangles(View(mesh.xyz), mesh.faces.data(), mesh.face_count(), Opts("aabb", split, 4, 1)).ToBytes();
    EXPECT_EQ(
        Bvh::BuildTriangles(View(mesh.xyz), mesh.faces.data(), mesh.face_count(), Opts("aabb", split, 4, 2)).ToBytes(),
        want)
        << split;
  }
}

TEST(BvhBuild, SahSurvivesSubnormalSplitExtents) {
  // Points spread over 2^128: in the float split coordinates (scaled to
  // [-2, 2]) the small ones are subnormal, so deep nodes have subnormal
  // extents, whose bins / extent overflows (once a crash: 0 * inf gave a NaN
  // bin index).
  std::vector<double> xyz;
  for (int i = 0; i < 400; ++i) xyz.insert(xyz.end(), {std::pow(1.25, i), 1.0, -2.0});
  const PointsView v = View(xyz);
  for (int threads : {1, 2}) {
    const Bvh t = Bvh::BuildPoints(v, Opts("aabb", "sah", 1, threads));
    ExpectValidStructure(t, nullptr);
    for (size_t i = 0; i < t.nodes().size(); ++i) ASSERT_TRUE(NodeContains(t, i, v)) << threads;
  }
}

TEST(BvhRefit, EqualsEachNodeFromScratchAfterARandomDeformation) {
  const TriangleMesh mesh = testing::Icosphere(4, 0.1, 2);  // 5,120 triangles
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (const char* bv : {"aabb", "kdop14", "kdop26", "sphere:epos26", "obb:dito26"}) {
    for (bool f32 : {false, true}) {
      SCOPED_TRACE(std::string(bv) + (f32 ? " f32" : " f64"));
      Bvh t = Bvh::BuildTriangles(View(mesh.xyz), mesh.faces.data(), mesh.face_count(), Opts(bv, "sah", 4, 2));
      for (int round = 0; round < 2; ++round) {
        std::vector<double> moved = mesh.xyz;
        for (size_t i = 0; i < moved.size(); ++i) moved[i] = moved[i] * (1.5 + round) + u(rng);
        std::vector<float> moved32(moved.begin(), moved.end());
        const PointsView v = f32 ? View(moved32) : View(moved);
        const std::vector<BvhNode> topology = t.nodes();
        t.Refit(v, Options{"", round == 0 ? 1 : 2});
        ASSERT_EQ(t.nodes().size(), topology.size());
        for (size_t i = 0; i < t.nodes().size(); ++i) {
          ASSERT_EQ(t.nodes()[i].right, topology[i].right);
          ASSERT_TRUE(NodeContains(t, i, v));
          if (t.slab_count() > 0) ASSERT_TRUE(NodeMatchesScratch(t, i, v));
        }
        // A refit is the same for any thread count.
        Bvh again = t;
        again.Refit(v, Options{"scalar", 1});
        EXPECT_EQ(again.ToBytes(), t.ToBytes());
      }
    }
  }
}

TEST(BvhRefit, FailedRefitLeavesTheTreeUnchanged) {
  const TriangleMesh mesh = testing::Icosphere(2, 0.1, 2);
  Bvh t = Bvh::BuildTriangles(View(mesh.xyz), mesh.faces.data(), mesh.face_count(), Opts("kdop26"));
  const std::vector<uint8_t> before = t.ToBytes();
  std::vector<double> fewer(mesh.xyz.begin(), mesh.xyz.end() - 3);
  EXPECT_THROW(t.Refit(View(fewer)), InputError);
  std::vector<double> nan = mesh.xyz;
  nan[3 * 17 + 1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(t.Refit(View(nan)), InputError);
  nan[3 * 17 + 1] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(t.Refit(View(nan)), InputError);
  EXPECT_THROW(t.Refit(View(mesh.xyz), Options{"no-such-target", 1}), InputError);
  EXPECT_EQ(t.ToBytes(), before);
}

TEST(BvhBytes, RoundTripAndRejectsTruncatedCorruptedAndForeignData) {
  const TriangleMesh mesh = testing::Icosphere(2, 0.1, 4);
  for (const char* bv : {"aabb", "kdop26", "sphere:exact", "obb:pca"}) {
    SCOPED_TRACE(bv);
    const Bvh t = Bvh::BuildTriangles(View(mesh.xyz), mesh.faces.data(), mesh.face_count(), Opts(bv));
    const std::vector<uint8_t> bytes = t.ToBytes();
    const Bvh back = Bvh::FromBytes(bytes.data(), bytes.size());
    EXPECT_EQ(back.ToBytes(), bytes);
    EXPECT_EQ(back.volume().Name(), t.volume().Name());
    for (size_t cut = 0; cut < bytes.size(); cut += 1 + cut / 8) {
      EXPECT_THROW(Bvh::FromBytes(bytes.data(), cut), InputError) << cut;
    }
    std::mt19937 rng(3);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<uint8_t> bad = bytes;
      bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
      EXPECT_THROW(Bvh::FromBytes(bad.data(), bad.size()), InputError) << trial;
    }
  }
  const std::string foreign = "ply\nformat binary_little_endian 1.0\n";
  EXPECT_THROW(Bvh::FromBytes(reinterpret_cast<const uint8_t*>(foreign.data()), foreign.size()), InputError);
  EXPECT_THROW(Bvh::FromBytes(nullptr, 0), InputError);
}

TEST(BvhRounding, DirectedStepsAndProductsMatchLibm) {
  // NextUp/NextDown by the bits against std::nextafter; MulUp's Dekker
  // product against the FMA residual, including where it falls back to fma.
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> mant(-2.0, 2.0);
  std::uniform_int_distribution<int> ex(-1074, 1023);
  std::vector<double> xs = {0.0,
                            -0.0,
                            0x1p-1074,
                            -0x1p-1074,
                            1.0,
                            -1.0,
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            INFINITY,
                            -INFINITY,
                            0x1p995,
                            0x1p1020};
  for (int i = 0; i < 200000; ++i) xs.push_back(std::ldexp(mant(rng), ex(rng)));
  for (double x : xs) {
    ASSERT_EQ(internal::NextUp(x), std::nextafter(x, INFINITY)) << x;
    ASSERT_EQ(internal::NextDown(x), std::nextafter(x, -INFINITY)) << x;
  }
  std::uniform_int_distribution<int> half(-540, 520);
  for (int i = 0; i < 200000; ++i) {
    const double a = std::ldexp(mant(rng), i % 64 == 0 ? ex(rng) : half(rng));
    const double b = std::ldexp(mant(rng), i % 64 == 1 ? ex(rng) : half(rng));
    const double p = a * b;
    if (!std::isfinite(p)) continue;
    const double want = std::fabs(p) < internal::kResidualFloor
                            ? ((a == 0 || b == 0) ? p : std::nextafter(p, INFINITY))
                            : (std::fma(a, b, -p) > 0 ? std::nextafter(p, INFINITY) : p);
    ASSERT_EQ(internal::MulUp(a, b), want) << a << " * " << b;
  }
}

TEST(BvhRounding, RoundDownIsTheLargestFloatNotAboveX) {
  // Against libm's nextafterf from the nearest float; zeros, subnormals,
  // FLT_MAX and beyond, infinities, and random doubles of every magnitude.
  std::vector<double> xs = {0.0,
                            -0.0,
                            0x1p-149,
                            -0x1p-149,
                            0x1p-150,
                            -0x1p-150,
                            1e-300,
                            -1e-300,
                            1.0,
                            -1.0,
                            double(std::numeric_limits<float>::max()),
                            -double(std::numeric_limits<float>::max()),
                            1e39,
                            -1e39,
                            INFINITY,
                            -INFINITY};
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> mant(-2.0, 2.0);
  std::uniform_int_distribution<int> ex(-160, 140);
  for (int i = 0; i < 200000; ++i) xs.push_back(std::ldexp(mant(rng), ex(rng)));
  for (double x : xs) {
    float want = static_cast<float>(x);
    while (static_cast<double>(want) > x) want = std::nextafterf(want, -INFINITY);
    const float got = bvh_internal::RoundDown(x);
    ASSERT_TRUE(got == want && std::signbit(got) == std::signbit(want) || (got == 0 && want == 0)) << x;
    ASSERT_LE(static_cast<double>(got), x) << x;
    const float up = bvh_internal::RoundUp(x);
    ASSERT_GE(static_cast<double>(up), x) << x;
    ASSERT_EQ(up, -bvh_internal::RoundDown(-x)) << x;
  }
}

TEST(BvhBuild, BadInputThrowsInputError) {
  const TriangleMesh mesh = testing::Icosphere(1, 0.1, 4);
  const PointsView v = View(mesh.xyz);
  std::vector<uint32_t> out_of_range = mesh.faces;
  out_of_range[5] = static_cast<uint32_t>(mesh.vertex_count());
  EXPECT_THROW(Bvh::BuildTriangles(v, out_of_range.data(), mesh.face_count()), InputError);
  std::vector<int64_t> negative(mesh.faces.begin(), mesh.faces.end());
  negative[4] = -1;
  EXPECT_THROW(Bvh::BuildTriangles(v, negative.data(), mesh.face_count()), InputError);
  EXPECT_THROW(Bvh::BuildTriangles(v, mesh.faces.data(), 0), InputError);
  // Faces checked in parallel chunks still name the first bad entry.
  const TriangleMesh big = testing::Icosphere(7, 0.1, 4);  // 327,680 triangles: two chunks
  std::vector<int64_t> two_bad(big.faces.begin(), big.faces.end());
  two_bad[700000] = -3, two_bad[40001] = static_cast<int64_t>(big.vertex_count());
  for (int threads : {1, 2}) {
    BvhOptions o;
    o.options.threads = threads;
    try {
      (void)Bvh::BuildTriangles(View(big.xyz), two_bad.data(), big.face_count(), o);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "faces[13333, 2] = " + std::to_string(big.vertex_count()) +
                                           " is out of range for " + std::to_string(big.vertex_count()) + " vertices")
          << threads;
    }
  }
  BvhOptions zero_leaf;
  zero_leaf.leaf_size = 0;
  EXPECT_THROW(Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), zero_leaf), InputError);
  std::vector<double> nan = mesh.xyz;
  nan[7] = std::nan("");
  EXPECT_THROW(Bvh::BuildTriangles(View(nan), mesh.faces.data(), mesh.face_count()), InputError);
  EXPECT_THROW(Bvh::BuildPoints(View(nan)), InputError);
  EXPECT_THROW(Bvh::BuildPoints(PointsView()), InputError);
  EXPECT_THROW(BvhVolume::Parse("kdop24"), InputError);
  EXPECT_THROW(BvhVolume::Parse("sphere:welzl"), InputError);
  EXPECT_THROW(ParseBvhSplit("sweep"), InputError);
  EXPECT_THROW(Bvh::BuildPoints(v, Opts("aabb", "sah", 4, 1, "avx9000")), InputError);
  BvhOptions negative_threads;
  negative_threads.options.threads = -1;
  EXPECT_THROW(Bvh::BuildPoints(v, negative_threads), InputError);
}

class BvhMeshes : public ::testing::TestWithParam<std::string> {};

TEST_P(BvhMeshes, SampledContainmentAndScratch) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  const TriangleMesh& mesh = testing::LoadTriangleMesh(GetParam());
  const PointsView v = mesh.float32 ? View(mesh.xyz32) : View(mesh.xyz);
  for (const char* bv : {"aabb", "kdop26"}) {
    for (const char* split : {"sah", "median"}) {
      SCOPED_TRACE(std::string(bv) + " " + split);
      const Bvh t = Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), Opts(bv, split, 4, 0));
      ExpectValidStructure(t, &mesh.faces);
      for (size_t i : Sample(t)) {
        ASSERT_TRUE(NodeContains(t, i, v));
        ASSERT_TRUE(NodeMatchesScratch(t, i, v));
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, BvhMeshes, ::testing::ValuesIn(testing::MeshNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace bvkit
