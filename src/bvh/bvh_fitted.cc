// Sphere and OBB node volumes. Sphere trees, and OBB nodes of at least
// kObbSearchCorners corners: each node's volume computed from its own
// distinct vertices (in the order of their first corner) by the library's
// single-volume functions (ComputeSphere, ComputeObb on an index-list view),
// so each carries exactly their guarantees. These volumes do not merge
// exactly, hence no bottom-up reuse: the cost is O(n log n) points over the
// tree. Large nodes run one at a time with the caller's threads, the many
// small ones in parallel across nodes. Smaller OBB nodes: FitSmallObb
// (bvh_obb_fit.h), in parallel across subtrees.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "bvh/bvh_obb_fit.h"
#include "bvh/bvh_parallel.h"
#include "bvh/bvh_state.h"
#include "core/obb_internal.h"

namespace bvkit::bvh_internal {
namespace {

/// Nodes with at least this many vertex references run alone, multi-threaded.
constexpr size_t kAloneAbove = 64 * 1024;

/// Node i's distinct vertices in the order of their first corner: a mesh
/// vertex is a corner of about six triangles, so this passes the volume
/// functions about a sixth of the corners. `seen` holds, per vertex, the
/// last stamp it was listed under.
void NodeVertexList(const Bvh::State& s, size_t i, std::vector<uint32_t>& list, std::vector<uint32_t>& seen,
                    uint32_t& stamp) {
  list.clear();
  if (seen.size() < s.vertex_count) seen.assign(s.vertex_count, 0);
  if (++stamp == 0) std::fill(seen.begin(), seen.end(), 0), stamp = 1;  // wrapped: start over
  s.ForEachVertex(i, [&](uint32_t v) {
    if (seen[v] != stamp) seen[v] = stamp, list.push_back(v);
  });
}

void FitNode(Bvh::State& s, const PointsView& vertices, size_t i, const Options& options, std::vector<uint32_t>& list) {
  thread_local std::vector<uint32_t> seen;
  thread_local uint32_t stamp = 0;
  NodeVertexList(s, i, list, seen, stamp);
  const PointsView view = vertices.WithIndices(list.data(), list.size());
  if (s.volume.kind == BvhVolume::Kind::kSphere) {
    s.spheres[i] = ComputeSphere(view, s.volume.sphere, options);
  } else {
    s.obbs[i] = ComputeObb(view, s.volume.obb, options);
  }
}

}  // namespace

void ComputeFittedVolumes(Bvh::State& s, const PointsView& vertices, const Options& options) {
  const size_t nodes = s.nodes.size();
  if (s.volume.kind == BvhVolume::Kind::kSphere) {
    s.spheres.resize(nodes);
  } else {
    s.obbs.resize(nodes);
  }
  const size_t per_primitive = s.triangles ? 3 : 1;
  // OBB trees: nodes below kObbSearchCorners corners take FitSmallObb, from
  // their parent's frame, in depth-first order within each subtree of small
  // nodes (a node's parent comes before it); ComputeObb for the larger ones,
  // which are the ancestors of every small subtree and are done first.
  bool small_fit = s.volume.kind == BvhVolume::Kind::kObb;
  Aabb box;
  if (small_fit) {
    box = ComputeAabb(vertices, options);
    for (int c = 0; c < 3; ++c) {
      small_fit = small_fit && std::fabs(box.lo[c]) < kObbSmallFitLimit && std::fabs(box.hi[c]) < kObbSmallFitLimit;
    }
  }
  auto searched = [&](size_t i) { return !small_fit || s.nodes[i].count * per_primitive >= kObbSearchCorners; };
  std::vector<uint32_t>& list = s.workspace.index_scratch;
  std::vector<uint32_t> small, roots;  // fitted one by one / roots of the small subtrees
  small.reserve(nodes);
  for (size_t i = 0; i < nodes; ++i) {
    if (!searched(i)) continue;
    if (s.nodes[i].count * per_primitive >= kAloneAbove) {
      FitNode(s, vertices, i, options, list);
    } else {
      small.push_back(static_cast<uint32_t>(i));
    }
    if (small_fit && !s.nodes[i].leaf()) {
      for (size_t child : {i + 1, size_t(s.nodes[i].right)}) {
        if (!searched(child)) roots.push_back(static_cast<uint32_t>(child));
      }
    }
  }
  if (small_fit && !searched(0)) roots.push_back(0);
  Options one = options;
  one.threads = 1;
  const bool parallel = UseThreads(options.threads, small.size(), 256);
  ForRange(options.threads, parallel, small.size(), 64, [&](size_t j) {
    thread_local std::vector<uint32_t> node_list;
    FitNode(s, vertices, small[j], one, node_list);
  });
  if (roots.empty()) return;
  std::vector<uint32_t> parent(nodes, 0);
  for (size_t i = 0; i < nodes; ++i) {
    if (!s.nodes[i].leaf())
      parent[i + 1] = static_cast<uint32_t>(i), parent[s.nodes[i].right] = static_cast<uint32_t>(i);
  }
  const uint32_t* order = s.triangles ? s.faces.data() : s.primitives.data();
  // Per small subtree: each leaf's distinct corners (in the order of their
  // first corner) gathered into x, y, z runs in tree order, so that every
  // node's points are one contiguous range (its leaves' lists one after the
  // other: a vertex shared by two leaves appears twice, which changes no
  // slab); then the moments bottom-up and the boxes top-down (a node's
  // parent before it).
  const size_t corners = per_primitive * s.primitives.size();
  std::vector<double>& xyz = s.workspace.corners;
  xyz.resize(3 * corners);
  double* cx = xyz.data();
  double* cy = cx + corners;
  double* cz = cy + corners;
  std::vector<uint32_t> range(2 * nodes);  // node i's points: [range[2 i], range[2 i + 1])
  const double scale = ObbMomentScale(box, s.origin);
  std::vector<ObbMoments>& moments = s.workspace.moments;
  moments.resize(nodes);
  ForRange(options.threads, UseThreads(options.threads, nodes, 4096), roots.size(), 1, [&](size_t r) {
    const size_t root = roots[r], end = s.SubtreeEnd(root);
    thread_local std::vector<uint32_t> seen;
    thread_local uint32_t stamp = 0;
    if (seen.size() < s.vertex_count) seen.assign(s.vertex_count, 0), stamp = 0;
    size_t at = per_primitive * s.nodes[root].first;
    for (size_t i = root; i < end; ++i) {
      const BvhNode& n = s.nodes[i];
      if (!n.leaf()) continue;
      if (++stamp == 0) std::fill(seen.begin(), seen.end(), 0), stamp = 1;  // wrapped: start over
      range[2 * i] = static_cast<uint32_t>(at);
      for (size_t k = per_primitive * n.first, e = per_primitive * (n.first + n.count); k < e; ++k) {
        const uint32_t v = order[k];
        if (seen[v] == stamp) continue;
        seen[v] = stamp;
        cx[at] = vertices.Coord(v, 0), cy[at] = vertices.Coord(v, 1), cz[at] = vertices.Coord(v, 2);
        ++at;
      }
      range[2 * i + 1] = static_cast<uint32_t>(at);
    }
    for (size_t i = end; i-- > root;) {
      const BvhNode& n = s.nodes[i];
      const size_t b = range[2 * i];
      if (n.leaf()) {
        moments[i] = PointMoments(cx + b, cy + b, cz + b, range[2 * i + 1] - b, s.origin, scale);
      } else {
        range[2 * i] = range[2 * (i + 1)], range[2 * i + 1] = range[2 * n.right + 1];
        moments[i] = moments[i + 1];
        moments[i].Add(moments[n.right]);
      }
    }
    for (size_t i = root; i < end; ++i) {
      const size_t b = range[2 * i];
      s.obbs[i] = FitSmallObb(cx + b, cy + b, cz + b, range[2 * i + 1] - b, MomentFrame(moments[i]),
                              i == 0 ? nullptr : &s.obbs[parent[i]].axes);
    }
  });
}

}  // namespace bvkit::bvh_internal
