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

using Frame = std::array<Vec3, 3>;

/// The axis rule of include/bvkit/obb.h, as obb_finish.cc applies it:
/// decreasing extent (stable), the first two axes with their largest
/// component positive, the third signed for a right-handed frame.
void AxisRule(Obb& obb) {
  auto negate = [&](int i) {
    obb.axes[i] = obb.axes[i] * -1.0;  // exact, and Dot(-a, p) = -Dot(a, p) exactly
    const double lo = obb.lo[i];
    obb.lo[i] = -obb.hi[i] + 0.0, obb.hi[i] = -lo + 0.0;
  };
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int a, int b) { return obb.hi[a] - obb.lo[a] > obb.hi[b] - obb.lo[b]; });
  const Obb in = obb;
  for (int i = 0; i < 3; ++i) obb.axes[i] = in.axes[order[i]], obb.lo[i] = in.lo[order[i]], obb.hi[i] = in.hi[order[i]];
  for (int i = 0; i < 2; ++i) {
    const Vec3& a = obb.axes[i];
    int c = 0;
    for (int j = 1; j < 3; ++j) {
      if (std::fabs(a[j]) > std::fabs(a[c])) c = j;
    }
    if (a[c] < 0) negate(i);
  }
  if (Dot(Cross(obb.axes[0], obb.axes[1]), obb.axes[2]) < 0) negate(2);
}

/// The principal axes of the points (covariance about their mean, scaled by
/// a power of two so that nothing overflows); the identity without spread.
Frame PrincipalAxes(const double* x, const double* y, const double* z, size_t n, double big) {
  const Frame identity{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  if (!(big > 0.0)) return identity;
  int e;
  std::frexp(big, &e);
  const double scale = std::ldexp(1.0, -std::max(e, -1000));
  double m[3] = {0, 0, 0};
  for (size_t k = 0; k < n; ++k) m[0] += x[k] * scale, m[1] += y[k] * scale, m[2] += z[k] * scale;
  for (double& c : m) c /= static_cast<double>(n);
  double cov[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (size_t k = 0; k < n; ++k) {
    const double q[3] = {x[k] * scale - m[0], y[k] * scale - m[1], z[k] * scale - m[2]};
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) cov[i][j] += q[i] * q[j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < i; ++j) cov[i][j] = cov[j][i];
  }
  return internal::EigenFrame(cov);
}

/// One double step toward -inf / +inf (x finite): by the bits, libm's
/// nextafter was a visible cost over every node and axis.
inline double StepDown(double x) {
  if (x == 0.0) return -0x1p-1074;
  uint64_t b;
  std::memcpy(&b, &x, 8);
  b += (b >> 63) ? 1 : -1;
  std::memcpy(&x, &b, 8);
  return x;
}
inline double StepUp(double x) { return -StepDown(-x); }

/// Bounds lo <= Dot(a, p) <= hi, exactly, over the points, with `reach` the
/// largest coordinate magnitude among them. Dot's order of operations
/// fl(fl(fl(ax x) + fl(ay y)) + fl(az z)) errs by at most gamma_3 (|ax x| +
/// |ay y| + |az z|) <= gamma_3 |a|_1 reach (Higham, Theorem 3.1; gamma_3 =
/// 3u / (1 - 3u)); 2^-49 |a|_1 reach covers that and the rounding of the
/// bound itself, 2^-1070 underflow. The min and max do not round; one step
/// outward covers the rounding of t -+ err.
void Slab(const Vec3& a, const double* x, const double* y, const double* z, size_t n, double reach, double& lo,
          double& hi) {
  double mn = INFINITY, mx = -INFINITY;
  for (size_t k = 0; k < n; ++k) {
    const double t = a.x * x[k] + a.y * y[k] + a.z * z[k];
    mn = t < mn ? t : mn, mx = t > mx ? t : mx;
  }
  const double err = (std::fabs(a.x) + std::fabs(a.y) + std::fabs(a.z)) * reach * 0x1p-49 + 0x1p-1070;
  lo = StepDown(mn - err) + 0.0, hi = StepUp(mx + err) + 0.0;
}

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

Obb FitSmallObb(const PointsView& v, const uint32_t* corners, size_t count, const Frame* parent) {
  thread_local std::vector<double> buffer;
  if (buffer.size() < 3 * count) buffer.resize(3 * count);
  double* x = buffer.data();
  double* y = x + count;
  double* z = y + count;
  double reach = 0.0;
  for (size_t k = 0; k < count; ++k) {
    x[k] = v.Coord(corners[k], 0), y[k] = v.Coord(corners[k], 1), z[k] = v.Coord(corners[k], 2);
    const double m = std::fmax(std::fabs(x[k]), std::fmax(std::fabs(y[k]), std::fabs(z[k])));
    reach = m > reach ? m : reach;
  }
  Frame frames[2];
  size_t nf = 0;
  frames[nf++] = PrincipalAxes(x, y, z, count, reach);
  if (parent != nullptr) frames[nf++] = *parent;
  Obb best;
  double best_volume = 0.0;
  for (size_t f = 0; f < nf; ++f) {
    Obb o;
    double volume = 1.0;
    for (int i = 0; i < 3; ++i) {
      o.axes[i] = frames[f][i];
      Slab(o.axes[i], x, y, z, count, reach, o.lo[i], o.hi[i]);
      volume *= o.hi[i] - o.lo[i];
    }
    if (f == 0 || volume < best_volume) best = o, best_volume = volume;
  }
  // The coordinate axes last: their slabs are exact (no rounding to bound).
  Obb box;
  double volume = 1.0;
  const double* c[3] = {x, y, z};
  for (int i = 0; i < 3; ++i) {
    double lo = c[i][0], hi = c[i][0];
    for (size_t k = 1; k < count; ++k) lo = c[i][k] < lo ? c[i][k] : lo, hi = c[i][k] > hi ? c[i][k] : hi;
    box.lo[i] = lo + 0.0, box.hi[i] = hi + 0.0;
    volume *= box.hi[i] - box.lo[i];
  }
  if (volume < best_volume) best = box;
  AxisRule(best);
  internal::FrameFormFromSlabs(best);
  return best;
}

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
  if (small_fit) {
    const Aabb box = ComputeAabb(vertices, options);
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
  ForRange(options.threads, UseThreads(options.threads, nodes, 4096), roots.size(), 1, [&](size_t r) {
    const size_t root = roots[r];
    for (size_t i = root, end = s.SubtreeEnd(root); i < end; ++i) {
      const BvhNode& n = s.nodes[i];
      s.obbs[i] = FitSmallObb(vertices, order + per_primitive * n.first, per_primitive * n.count,
                              i == 0 ? nullptr : &s.obbs[parent[i]].axes);
    }
  });
}

}  // namespace bvkit::bvh_internal
