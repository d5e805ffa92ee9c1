// Sphere and OBB node volumes: each node's volume computed from its own
// distinct vertices (in the order of their first corner) by the library's
// single-volume functions (ComputeSphere, ComputeObb on an index-list view),
// so each carries exactly their guarantees. These volumes do not merge exactly, hence no bottom-up reuse:
// the cost is O(n log n) points over the tree. Large nodes run one at a time
// with the caller's threads, the many small ones in parallel across nodes.
#include <algorithm>
#include <vector>

#include "bvh/bvh_parallel.h"
#include "bvh/bvh_state.h"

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

void FitNode(Bvh::State& s, const PointsView& vertices, size_t i, const Options& options,
             std::vector<uint32_t>& list) {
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
  std::vector<uint32_t>& list = s.workspace.index_scratch;
  std::vector<uint32_t> small;
  small.reserve(nodes);
  for (size_t i = 0; i < nodes; ++i) {
    if (s.nodes[i].count * per_primitive >= kAloneAbove) {
      FitNode(s, vertices, i, options, list);
    } else {
      small.push_back(static_cast<uint32_t>(i));
    }
  }
  Options one = options;
  one.threads = 1;
  const bool parallel = UseThreads(options.threads, small.size(), 256);
  ForRange(options.threads, parallel, small.size(), 64, [&](size_t j) {
    thread_local std::vector<uint32_t> node_list;
    FitNode(s, vertices, small[j], one, node_list);
  });
}

}  // namespace bvkit::bvh_internal
