// Overlap: the triangles of a tree that meet a query volume. One descent
// with the node tests of Collide (the query as b's volume, no motion), then
// per triangle the exact box test or a conservative separating-axis test.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bvkit/collide.h"
#include "bvkit/errors.h"
#include "collide/collide_frame.h"
#include "collide/node_tests.h"
#include "collide/traversal.h"
#include "collide/tri_tri.h"

namespace bvkit {
namespace internal {
namespace {

/// A triangle as a volume: its shadow on w is [min, max] of its vertices'.
struct Tri {
  Vec3 v[3];
};
void Proj(const CollideFrame&, const Tri& t, const Vec3& w, double& mid, double& ext) {
  const double a = Dot(w, t.v[0]), b = Dot(w, t.v[1]), c = Dot(w, t.v[2]);
  const double ab_lo = a < b ? a : b, ab_hi = a < b ? b : a;
  const double lo = c < ab_lo ? c : ab_lo, hi = c > ab_hi ? c : ab_hi;
  mid = 0.5 * (lo + hi);
  ext = 0.5 * (hi - lo);
}

/// w scaled to |w|_inf = 1 (tau is sized for such directions); false for 0.
bool Unit(Vec3& w) {
  const double m = std::fmax(std::fabs(w.x), std::fmax(std::fabs(w.y), std::fabs(w.z)));
  if (!(m > 0) || !std::isfinite(m)) return false;
  w = w * (1.0 / m);
  return true;
}

template <class Q>
bool SeparatedAxis(const CollideFrame& f, Vec3 w, const Tri& t, const Q& q) {
  return Unit(w) && SeparatedAlong(f, w, t, q);
}

/// Conservative: false only when an axis separates the triangle from q by more than tau.
template <class Q>
bool TriangleMeets(const CollideFrame& f, const Faces& faces, const Tri& t, const Q& q) {
  if (faces.Separate(f, q, t)) return false;
  const Vec3 e[3] = {t.v[1] - t.v[0], t.v[2] - t.v[1], t.v[0] - t.v[2]};
  if (SeparatedAxis(f, Cross(e[0], t.v[2] - t.v[0]), t, q)) return false;  // the triangle's normal
  if constexpr (std::is_same_v<Q, Ball>) {
    // Sphere against a convex polygon: the separating direction runs from the
    // closest point, on the face (the normal), an edge or a vertex.
    for (int k = 0; k < 3; ++k) {
      if (SeparatedAxis(f, q.c - t.v[k], t, q)) return false;
      if (SeparatedAxis(f, Cross(Cross(e[k], q.c - t.v[k]), e[k]), t, q)) return false;
    }
  } else {
    const Vec3* ax;
    Vec3 axes[3] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    if constexpr (std::is_same_v<Q, Box>) {
      ax = q.ax;
    } else {
      ax = axes;
    }
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < 3; ++i) {
        if (SeparatedAxis(f, Cross(e[k], ax[i]), t, q)) return false;
      }
    }
  }
  return true;
}

/// Exact: a vertex in the closed box, or the triangle meets one of its 12 surface triangles.
bool TriangleMeetsBox(const Tri& t, const Aabb& box) {
  for (const Vec3& v : t.v) {
    if (box.Contains(v)) return true;
  }
  Vec3 c[8];
  for (int j = 0; j < 8; ++j)
    c[j] = Vec3(j & 1 ? box.hi.x : box.lo.x, j & 2 ? box.hi.y : box.lo.y, j & 4 ? box.hi.z : box.lo.z);
  static const int kFaces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                    {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& fc : kFaces) {
    const Vec3 q[3] = {c[fc[0]], c[fc[1]], c[fc[2]]};
    if (TrianglesIntersect(t.v, q)) return true;
  }
  return false;
}

double MaxAbs(const Vec3& v) { return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z))); }

template <class Q, class Exact>
std::vector<uint32_t> Run(const Bvh& tree, const PointsView& vertices, const Q& q, double q_magnitude, Exact&& exact) {
  CollideFrame f;
  f.fa = MakeTreeFacts(tree, "tree");
  if (vertices.size() != tree.vertex_count()) {
    throw InputError("overlap: " + std::to_string(vertices.size()) + " vertices given, but the tree was built on " +
                     std::to_string(tree.vertex_count()));
  }
  const double s = f.fa.magnitude + 2.0 * q_magnitude;
  f.prune = f.fa.finite && std::isfinite(s) && s < 0x1p1000;
  f.tau = 4.0 * s * 0x1p-36 + 0x1p-1000;
  const Faces faces{&tree.slab_normals(), tree.slab_count(), 0};
  const MeshSide side{&tree, vertices, nullptr, "tree"};
  LeafTriangles leaf;
  std::vector<uint32_t> out;
  auto visit = [&](auto&& volume_of) {
    std::vector<uint32_t> stack{0};
    while (!stack.empty()) {
      const uint32_t i = stack.back();
      stack.pop_back();
      if (f.prune && Disjoint(f, faces, volume_of(i), q)) continue;
      const BvhNode& n = tree.nodes()[i];
      if (!n.leaf()) {
        stack.push_back(n.right);
        stack.push_back(i + 1);
        continue;
      }
      GatherLeaf(side, i, leaf);
      for (size_t p = 0; p < leaf.count; ++p) {
        const Tri t{{leaf.corners[3 * p], leaf.corners[3 * p + 1], leaf.corners[3 * p + 2]}};
        if (exact(t) || (!exact.kExact && f.prune && TriangleMeets(f, faces, t, q)) || (!exact.kExact && !f.prune)) {
          out.push_back(leaf.ids[p]);
        }
      }
    }
  };
  if (f.fa.slabs) {
    visit(SlabAGetter{tree.slab_lo().data(),
                      tree.slab_hi().data(),
                      tree.slab_count(),
                      {f.fa.axis[0], f.fa.axis[1], f.fa.axis[2]},
                      true});
  } else if (f.fa.kind == BvhVolume::Kind::kSphere) {
    visit(BallGetter{tree.spheres().data(), nullptr, f.fa.magnitude});
  } else {
    visit(BoxGetter{tree.obbs().data(), nullptr, f.fa.magnitude});
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The leaf decision for queries without an exact test: TriangleMeets alone.
struct NoExact {
  static constexpr bool kExact = false;
  bool operator()(const Tri&) const { return false; }
};
struct BoxExact {
  static constexpr bool kExact = true;
  const Aabb* box;
  bool operator()(const Tri& t) const { return TriangleMeetsBox(t, *box); }
};

void CheckFinite(double v, const char* what) {
  if (!std::isfinite(v)) throw InputError(std::string("overlap: the query ") + what + " is not finite");
}

}  // namespace
}  // namespace internal

std::vector<uint32_t> Overlap(const Bvh& tree, const PointsView& vertices, const Aabb& box) {
  using namespace internal;
  if (box.Empty()) throw InputError("overlap: the query box is empty");
  for (int c = 0; c < 3; ++c) CheckFinite(box.lo[c], "box"), CheckFinite(box.hi[c], "box");
  Box q;
  q.c = (box.lo + box.hi) * 0.5;
  for (int k = 0; k < 3; ++k) {
    q.ax[k] = Vec3(k == 0, k == 1, k == 2);
    q.h[k] = 0.5 * (box.hi[k] - box.lo[k]);
    q.lo[k] = box.lo[k], q.hi[k] = box.hi[k];
  }
  return Run(tree, vertices, q, std::fmax(MaxAbs(box.lo), MaxAbs(box.hi)), BoxExact{&box});
}

std::vector<uint32_t> Overlap(const Bvh& tree, const PointsView& vertices, const Sphere& sphere) {
  using namespace internal;
  if (sphere.Empty()) throw InputError("overlap: the query sphere is empty");
  CheckFinite(MaxAbs(sphere.center) + sphere.radius, "sphere");
  const Ball q{sphere.center, sphere.radius};
  return Run(tree, vertices, q, MaxAbs(sphere.center) + sphere.radius, NoExact{});
}

std::vector<uint32_t> Overlap(const Bvh& tree, const PointsView& vertices, const Obb& obb) {
  using namespace internal;
  if (obb.Empty()) throw InputError("overlap: the query box is empty");
  Box q;
  q.c = obb.center;
  double mag = MaxAbs(obb.center);
  for (int k = 0; k < 3; ++k) {
    q.ax[k] = obb.axes[k];
    q.h[k] = obb.half_extents[k];
    q.lo[k] = obb.lo[k], q.hi[k] = obb.hi[k];
    mag += std::fabs(obb.half_extents[k]);
    CheckFinite(MaxAbs(obb.axes[k]) + obb.lo[k] + obb.hi[k], "box");
  }
  CheckFinite(mag, "box");
  return Run(tree, vertices, q, mag, NoExact{});
}

std::vector<uint32_t> Overlap(const Bvh& tree, const PointsView& vertices, const Kdop& kdop) {
  using namespace internal;
  const size_t k = kdop.normals.size();
  if (k == 0 || kdop.lo.size() != k || kdop.hi.size() != k) throw InputError("overlap: the query k-DOP has no slabs");
  int axis[3];
  for (int c = 0; c < 3; ++c) {
    Vec3 a(0, 0, 0);
    a[c] = 1.0;
    const auto it = std::find(kdop.normals.begin(), kdop.normals.end(), a);
    if (it == kdop.normals.end()) throw InputError("overlap: the query k-DOP needs +x, +y and +z among its normals");
    axis[c] = int(it - kdop.normals.begin());
  }
  for (size_t j = 0; j < k; ++j) {
    if (kdop.lo[j] > kdop.hi[j]) throw InputError("overlap: the query k-DOP is empty");
    CheckFinite(kdop.lo[j] + kdop.hi[j], "k-DOP");
  }
  QueryKdop q{kdop.normals.data(), kdop.lo.data(), kdop.hi.data(), k, {}, {}};
  double mag = 0;
  for (int c = 0; c < 3; ++c) {
    const double lo = kdop.lo[axis[c]], hi = kdop.hi[axis[c]];
    q.c[c] = 0.5 * (lo + hi);
    q.h[c] = 0.5 * (hi - lo);
    mag = std::fmax(mag, std::fmax(std::fabs(lo), std::fabs(hi)));
  }
  return Run(tree, vertices, q, mag, NoExact{});
}

}  // namespace bvkit
