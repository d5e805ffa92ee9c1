// Node-node overlap tests in a's frame: separating axes between a's node
// volume and b's node volume under the motion (docs/collide.md, "Node tests").
//
// Every volume offers face axes with exact intervals (k-DOP slabs, OBB slab
// form) and a projection (mid, ext) along any direction that contains the
// volume's shadow on it. Two volumes are reported disjoint only when an
// axis separates their intervals by more than the frame's slack tau, which
// bounds every rounding error of these computations; so a pair of volumes
// that meet is never pruned.
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "bvkit/bvh.h"
#include "collide/collide_frame.h"

namespace bvkit::internal {

/// An AABB/k-DOP node's intervals along the other tree's unmatched slab
/// directions (SlabPlan's cones), filled on first use: a node stays current
/// while the descent splits the other tree under it.
struct IntervalCache {
  bool filled = false;
  std::vector<double> l, h;
};

/// An AABB/k-DOP node of a (a's frame): its slabs and its box (center, half).
struct SlabA {
  const float* lo;
  const float* hi;
  Vec3 c, h;
  IntervalCache* cache;  ///< a's interval along fl(R u_i), b's slab directions (set by the traversal)
};
/// An AABB/k-DOP node of b: its slabs (b's frame), its box in b's frame
/// (cb, hb), and the box center moved into a's frame (c = R cb + t).
struct SlabB {
  const float* lo;
  const float* hi;
  Vec3 cb, hb, c;
  IntervalCache* cache;  ///< b's interval along n_j (a's frame), a's slab directions (set by the traversal)
};
/// A sphere in a's frame (b's moved: center R c + t).
struct Ball {
  Vec3 c;
  double r;
  bool bounded = true;  ///< within the tree's magnitude bound (else never pruned)
};
/// An OBB in a's frame (b's moved: center R c + t, axes R a_i, slab
/// intervals shifted by (R a_i) . t).
struct Box {
  Vec3 c;
  Vec3 ax[3];
  double h[3];
  double lo[3], hi[3];
  bool bounded = true;  ///< within the tree's magnitude bound (else never pruned)
};

/// A query k-DOP (bvkit::Overlap): its slabs along its own unit normals,
/// and its box (c, h) from the axis slabs.
struct QueryKdop {
  const Vec3* normals;
  const double* lo;
  const double* hi;
  size_t k;
  Vec3 c, h;
};

inline double AbsDot(const Vec3& a, const Vec3& b) {
  return std::fabs(a.x) * b.x + std::fabs(a.y) * b.y + std::fabs(a.z) * b.z;
}

/// The center of a slab node's axis box (its axis slabs' midpoints).
inline Vec3 BoxCenter(const float* l, const float* u, const int* axis) {
  return Vec3(0.5 * (double(l[axis[0]]) + u[axis[0]]), 0.5 * (double(l[axis[1]]) + u[axis[1]]),
              0.5 * (double(l[axis[2]]) + u[axis[2]]));
}

/// Node getters: the volume of node i in a's frame.
struct SlabAGetter {
  const float* lo;
  const float* hi;
  size_t k;
  int axis[3];
  bool box;  ///< the box is needed (the other tree is not a slab tree)
  /// The node's size for the descent: the sum of its box's extents.
  double Size(size_t i) const {
    const float* l = lo + i * k;
    const float* u = hi + i * k;
    return (double(u[axis[0]]) - l[axis[0]]) + (double(u[axis[1]]) - l[axis[1]]) + (double(u[axis[2]]) - l[axis[2]]);
  }
  SlabA operator()(size_t i) const {
    SlabA v{nullptr, nullptr, {}, {}, nullptr};
    Load(i, v);
    return v;
  }
  /// operator() in place, the box written only when needed (the traversal's
  /// hot path: no temporary to copy).
  void Load(size_t i, SlabA& v) const {
    const float* l = lo + i * k;
    const float* u = hi + i * k;
    v.lo = l, v.hi = u;
    if (!box) return;
    for (int c = 0; c < 3; ++c) {
      const double a = l[axis[c]], b = u[axis[c]];
      v.c[c] = 0.5 * (a + b);
      v.h[c] = 0.5 * (b - a);
    }
  }
  void Prefetch(size_t i) const {
    __builtin_prefetch(lo + i * k);
    __builtin_prefetch(hi + i * k);
  }
  /// CollideAny's descent takes the child with the smaller key first: here
  /// the squared distance of its box's center from c (docs/collide.md).
  double FirstHitKey(size_t i, const Vec3& c) const { return LengthSquared(Center(i) - c); }
  Vec3 Center(size_t i) const { return BoxCenter(lo + i * k, hi + i * k, axis); }
};
struct SlabBGetter {
  const float* lo;
  const float* hi;
  size_t k;
  int axis[3];
  const RigidMotion* m;
  bool box;  ///< the box is needed (the other tree is not a slab tree)
  double Size(size_t i) const {
    const float* l = lo + i * k;
    const float* u = hi + i * k;
    return (double(u[axis[0]]) - l[axis[0]]) + (double(u[axis[1]]) - l[axis[1]]) + (double(u[axis[2]]) - l[axis[2]]);
  }
  SlabB operator()(size_t i) const {
    SlabB v{nullptr, nullptr, {}, {}, {}, nullptr};
    Load(i, v);
    return v;
  }
  void Load(size_t i, SlabB& v) const {
    const float* l = lo + i * k;
    const float* u = hi + i * k;
    v.lo = l, v.hi = u;
    if (!box) return;
    for (int c = 0; c < 3; ++c) {
      const double a = l[axis[c]], b = u[axis[c]];
      v.cb[c] = 0.5 * (a + b);
      v.hb[c] = 0.5 * (b - a);
    }
    v.c = Apply(*m, v.cb);
  }
  void Prefetch(size_t i) const {
    __builtin_prefetch(lo + i * k);
    __builtin_prefetch(hi + i * k);
  }
  double FirstHitKey(size_t i, const Vec3& c) const { return LengthSquared(Center(i) - c); }
  Vec3 Center(size_t i) const { return Apply(*m, BoxCenter(lo + i * k, hi + i * k, axis)); }
};
struct BallGetter {
  const Sphere* spheres;
  const RigidMotion* m;                                                           ///< nullptr on a's side
  double limit;                                                                   ///< the tree's TreeFacts::magnitude
  double Size(size_t i) const { return 2 * std::sqrt(3.0) * spheres[i].radius; }  // comparable to a box's extent sum
  Ball operator()(size_t i) const {
    const Sphere& s = spheres[i];
    return {m ? Apply(*m, s.center) : s.center, s.radius, VolumeMagnitude(s) <= limit};
  }
  void Load(size_t i, Ball& v) const { v = (*this)(i); }
  void Prefetch(size_t i) const { __builtin_prefetch(spheres + i); }
  /// The distance from c to the center less half the size: on hand and six
  /// other meshes fewer node tests than the plain distance for spheres and
  /// OBBs, more for slab trees (docs/tuning.md).
  double FirstHitKey(size_t i, const Vec3& c) const { return Length(Center(i) - c) - 0.5 * Size(i); }
  Vec3 Center(size_t i) const { return m ? Apply(*m, spheres[i].center) : spheres[i].center; }
};
struct BoxGetter {
  const Obb* obbs;
  const RigidMotion* m;  ///< nullptr on a's side
  double limit;          ///< the tree's TreeFacts::magnitude
  double Size(size_t i) const {
    const Vec3& h = obbs[i].half_extents;
    return 2 * (h.x + h.y + h.z);
  }
  Box operator()(size_t i) const {
    Box b;
    Load(i, b);
    return b;
  }
  /// Written in place (the traversal's hot path: building a Box and copying
  /// it reloaded fresh stores, as the slab getters did before Load).
  void Load(size_t i, Box& b) const {
    const Obb& o = obbs[i];
    b.bounded = VolumeMagnitude(o) <= limit;
    b.c = m ? Apply(*m, o.center) : o.center;
    for (int k = 0; k < 3; ++k) {
      b.ax[k] = m ? RotateOnly(*m, o.axes[k]) : o.axes[k];
      b.h[k] = o.half_extents[k];
      const double shift = m ? Dot(b.ax[k], Vec3(m->t[0], m->t[1], m->t[2])) : 0.0;
      b.lo[k] = o.lo[k] + shift;
      b.hi[k] = o.hi[k] + shift;
    }
  }
  void Prefetch(size_t i) const { __builtin_prefetch(obbs + i); }
  double FirstHitKey(size_t i, const Vec3& c) const { return Length(Center(i) - c) - 0.5 * Size(i); }
  Vec3 Center(size_t i) const { return m ? Apply(*m, obbs[i].center) : obbs[i].center; }
};

// Projections: the volume's shadow on w lies in [mid - ext, mid + ext].
// Always inlined: a few flops each, called twice per axis in the node tests
// (GCC 12 stopped inlining Proj(Ball) when this header grew: spheres 15% slower).
#define BVKIT_PROJ_INLINE inline __attribute__((always_inline))
BVKIT_PROJ_INLINE void Proj(const CollideFrame&, const SlabA& v, const Vec3& w, double& mid, double& ext) {
  mid = Dot(w, v.c);
  ext = AbsDot(w, v.h);
}
BVKIT_PROJ_INLINE void Proj(const CollideFrame& f, const SlabB& v, const Vec3& w, double& mid, double& ext) {
  mid = Dot(w, v.c);
  ext = AbsDot(TransposeApply(f.motion, w), v.hb);  // the support of R B along w is B's along R^T w
}
BVKIT_PROJ_INLINE void Proj(const CollideFrame&, const QueryKdop& v, const Vec3& w, double& mid, double& ext) {
  mid = Dot(w, v.c);
  ext = AbsDot(w, v.h);
}
BVKIT_PROJ_INLINE void Proj(const CollideFrame&, const Ball& v, const Vec3& w, double& mid, double& ext) {
  mid = Dot(w, v.c);
  ext = v.r * Length(w);
}
BVKIT_PROJ_INLINE void Proj(const CollideFrame&, const Box& v, const Vec3& w, double& mid, double& ext) {
  mid = Dot(w, v.c);
  ext = v.h[0] * std::fabs(Dot(w, v.ax[0])) + v.h[1] * std::fabs(Dot(w, v.ax[1])) + v.h[2] * std::fabs(Dot(w, v.ax[2]));
}

inline bool Apart(double l1, double h1, double l2, double h2, double tau) { return l1 > h2 + tau || l2 > h1 + tau; }

template <class Y>
bool AxisSeparates(const CollideFrame& f, const Vec3& w, double lo, double hi, const Y& y) {
  double mid, ext;
  Proj(f, y, w, mid, ext);
  return Apart(lo, hi, mid - ext, mid + ext, f.tau);
}

/// Whether one of x's face axes separates x from y.
struct Faces {
  const std::vector<Vec3>* a_normals;  ///< a's slab normals (slab trees)
  size_t ka = 0, kb = 0;

  template <class Y>
  bool Separate(const CollideFrame& f, const SlabA& x, const Y& y) const {
    const Vec3* n = a_normals->data();
    for (size_t j = 0; j < ka; ++j) {
      if (AxisSeparates(f, n[j], x.lo[j], x.hi[j], y)) return true;
    }
    return false;
  }
  /// The interval a k-DOP (lo, hi) covers along a cone's direction: the
  /// reference form of FillCones' sums (collide_test compares the bits).
  static void ConeInterval(const Cone& c, const float* lo, const float* hi, double& l, double& h) {
    l = 0, h = 0;
    for (int k = 0; k < 3; ++k) {
      const double a = lo[c.idx[k]], b = hi[c.idx[k]];
      h += c.lam[k] * (c.neg[k] ? -a : b);
      l += c.lam[k] * (c.neg[k] ? -b : a);
    }
  }
  template <class Y>
  bool Separate(const CollideFrame& f, const SlabB& x, const Y& y) const {
    for (size_t i = 0; i < kb; ++i) {
      if (f.b_matched[i]) continue;
      const double s = f.b_dir_t[i];
      if (AxisSeparates(f, f.b_dir_in_a[i], double(x.lo[i]) + s, double(x.hi[i]) + s, y)) return true;
    }
    return false;
  }
  template <class Y>
  bool Separate(const CollideFrame& f, const QueryKdop& x, const Y& y) const {
    for (size_t j = 0; j < x.k; ++j) {
      if (AxisSeparates(f, x.normals[j], x.lo[j], x.hi[j], y)) return true;
    }
    return false;
  }
  template <class Y>
  bool Separate(const CollideFrame&, const Ball&, const Y&) const {
    return false;
  }
  template <class Y>
  bool Separate(const CollideFrame& f, const Box& x, const Y& y) const {
    for (int k = 0; k < 3; ++k) {
      if (AxisSeparates(f, x.ax[k], x.lo[k], x.hi[k], y)) return true;
    }
    return false;
  }
};

inline const Vec3& CenterOf(const SlabA& v) { return v.c; }
inline const Vec3& CenterOf(const SlabB& v) { return v.c; }
inline const Vec3& CenterOf(const Ball& v) { return v.c; }
inline const Vec3& CenterOf(const Box& v) { return v.c; }
inline const Vec3& CenterOf(const QueryKdop& v) { return v.c; }

template <class X, class Y>
bool SeparatedAlong(const CollideFrame& f, const Vec3& w, const X& x, const Y& y) {
  double mx, ex, my, ey;
  Proj(f, x, w, mx, ex);
  Proj(f, y, w, my, ey);
  return Apart(mx - ex, mx + ex, my - ey, my + ey, f.tau);
}

/// A node's intervals along the cone directions (ConeInterval's sums, in
/// the same order, so the same bits), plus each cone's shift when `shifted`.
/// out's arrays hold c.size() values (sized by the traversal).
inline void FillCones(const SlabPlan::Cones& c, const float* lo, const float* hi, size_t k, bool shifted,
                      IntervalCache& out) {
  double small[2 * 32];
  std::vector<double> big;
  double* vals = small;
  if (k > 32) big.resize(2 * k), vals = big.data();
  for (size_t e = 0; e < k; ++e) vals[e] = lo[e];
  for (size_t e = 0; e < k; ++e) vals[k + e] = hi[e];
  const int* ih = c.ih.data();
  const int* il = c.il.data();
  const double* w = c.w.data();
  const double* t = c.t.data();
  double* ol = out.l.data();
  double* oh = out.h.data();
  const size_t n = c.size();
  for (size_t e = 0; e < n; ++e) {
    const double* we = w + 3 * e;
    const int* he = ih + 3 * e;
    const int* le = il + 3 * e;
    double h = ((0.0 + we[0] * vals[he[0]]) + we[1] * vals[he[1]]) + we[2] * vals[he[2]];
    double l = ((0.0 + we[0] * vals[le[0]]) + we[1] * vals[le[1]]) + we[2] * vals[le[2]];
    if (shifted) l += t[e], h += t[e];
    ol[e] = l, oh[e] = h;
  }
  out.filled = true;
}

/// Whether one of a's directions separates (b's node bounded by its cones).
inline int ACones(const CollideFrame& f, const SlabA& x, const SlabB& y) {
  const SlabPlan& p = f.plan;
  IntervalCache& c = *y.cache;  // b's node along R^T n_j
  if (!c.filled) FillCones(p.a, y.lo, y.hi, p.kb, true, c);
  const int* dir = p.a.dir.data();
  const double* cl = c.l.data();
  const double* ch = c.h.data();
  const double tau = f.tau;
  int apart = 0;
  for (size_t e = 0; e < p.a.size(); ++e) {
    const int j = dir[e];
    apart |= int(x.lo[j] > ch[e] + tau) | int(cl[e] > x.hi[j] + tau);
  }
  return apart;
}
/// Whether one of b's unmatched directions separates (a's node by its cones).
inline int BCones(const CollideFrame& f, const SlabA& x, const SlabB& y) {
  const SlabPlan& p = f.plan;
  IntervalCache& c = *x.cache;  // a's node along fl(R u_i)
  if (!c.filled) FillCones(p.b, x.lo, x.hi, p.ka, false, c);
  const int* dir = p.b.dir.data();
  const double* t = p.b.t.data();
  const double* cl = c.l.data();
  const double* ch = c.h.data();
  const double tau = f.tau;
  int apart = 0;
  for (size_t e = 0; e < p.b.size(); ++e) {
    const int i = dir[e];
    const double l = double(y.lo[i]) + t[e], h = double(y.hi[i]) + t[e];
    apart |= int(l > ch[e] + tau) | int(cl[e] > h + tau);
  }
  return apart;
}

/// Two slab nodes: every axis is evaluated without branching on the data
/// (which axis separates is unpredictable), a's slabs and their matches
/// first, then the cones, the group whose intervals are at hand before the
/// one that must compute them.
inline bool SlabsDisjoint(const CollideFrame& f, const SlabA& x, const SlabB& y) {
  const SlabPlan& p = f.plan;
  const double tau = f.tau;
  const float* xl = x.lo;
  const float* xh = x.hi;
  const float* yl = y.lo;
  const float* yh = y.hi;
  int apart = 0;
  if (p.identity) {
    const double* t = p.match_t.data();
    const size_t k = p.match_t.size();
    for (size_t j = 0; j < k; ++j) {
      const double l = double(yl[j]) + t[j], h = double(yh[j]) + t[j];
      apart |= int(xl[j] > h + tau) | int(l > xh[j] + tau);
    }
    return apart != 0;
  }
  const size_t nm = p.match_t.size();
  for (size_t e = 0; e < nm; ++e) {
    const int j = p.match_a[e], i = p.match_b[e];
    const double l = double(yl[i]) + p.match_t[e], h = double(yh[i]) + p.match_t[e];
    apart |= int(xl[j] > h + tau) | int(l > xh[j] + tau);
  }
  if (apart) return true;
  const bool has_a = p.a.size() > 0, has_b = p.b.size() > 0;
  if (has_a && has_b && !y.cache->filled && x.cache->filled) { return BCones(f, x, y) || ACones(f, x, y); }
  return (has_a && ACones(f, x, y)) || (has_b && BCones(f, x, y));
}

/// Whether a's volume x and b's moved volume y are certainly disjoint.
inline bool Disjoint(const CollideFrame& f, const Faces&, const SlabA& x, const SlabB& y) {
  return SlabsDisjoint(f, x, y);
}
/// Whether a sphere or OBB node lies within its tree's magnitude bound (the
/// slack tau is derived for volumes within it; slab nodes always are).
template <class V>
bool Bounded(const V&) {
  return true;
}
inline bool Bounded(const Ball& v) { return v.bounded; }
inline bool Bounded(const Box& v) { return v.bounded; }

/// Two OBBs: the 15 axes of Gottschalk, Lin and Manocha (1996) from the nine
/// dot products R_ij = x_i . y_j of their axes. The face axes are the ones
/// of the general test below (the same bits); along an edge-edge axis
/// L = x_i x y_j, whose x-frame coordinates are exact functions of R,
/// x's support is sum_k hx_k |x_k . L| (= |R| terms) and y's uses
/// y_k . L = x_i . (y_j x y_k) = +-R_il, which holds to the moved axes'
/// orthonormality defect: off by at most 3 (w + 2^-50) L_b, far inside tau
/// (docs/collide.md, "Conservative rounding"). About a third of the
/// arithmetic of projecting both boxes on a computed L.
inline bool Disjoint(const CollideFrame& f, const Faces&, const Box& x, const Box& y) {
  if (!x.bounded || !y.bounded) return false;
  double r[3][3], ar[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i][j] = Dot(x.ax[i], y.ax[j]), ar[i][j] = std::fabs(r[i][j]);
    const double mid = Dot(x.ax[i], y.c);
    const double ext = y.h[0] * ar[i][0] + y.h[1] * ar[i][1] + y.h[2] * ar[i][2];
    if (Apart(x.lo[i], x.hi[i], mid - ext, mid + ext, f.tau)) return true;
  }
  for (int j = 0; j < 3; ++j) {
    const double mid = Dot(y.ax[j], x.c);
    const double ext = x.h[0] * ar[0][j] + x.h[1] * ar[1][j] + x.h[2] * ar[2][j];
    if (Apart(y.lo[j], y.hi[j], mid - ext, mid + ext, f.tau)) return true;
  }
  const Vec3 d = y.c - x.c;
  const double t[3] = {Dot(x.ax[0], d), Dot(x.ax[1], d), Dot(x.ax[2], d)};
  for (int i = 0; i < 3; ++i) {
    const int i1 = i == 2 ? 0 : i + 1, i2 = i == 0 ? 2 : i - 1;
    for (int j = 0; j < 3; ++j) {
      const int j1 = j == 2 ? 0 : j + 1, j2 = j == 0 ? 2 : j - 1;
      // L in x's frame: R_i1j e_i2 - R_i2j e_i1.
      const double centers = std::fabs(t[i2] * r[i1][j] - t[i1] * r[i2][j]);
      const double ext = (x.h[i1] * ar[i2][j] + x.h[i2] * ar[i1][j]) + (y.h[j1] * ar[i][j2] + y.h[j2] * ar[i][j1]);
      if (centers > ext + f.tau) return true;
    }
  }
  return false;
}

/// The other pairs: face axes both ways, then the line of centers where a
/// sphere takes part.
template <class X, class Y>
bool Disjoint(const CollideFrame& f, const Faces& faces, const X& x, const Y& y) {
  if (!Bounded(x) || !Bounded(y)) return false;
  if (faces.Separate(f, x, y) || faces.Separate(f, y, x)) return true;
  if constexpr (std::is_same_v<X, Ball> || std::is_same_v<Y, Ball>) {
    // The line of centers: for two balls this is the exact distance test.
    Vec3 w = CenterOf(y) - CenterOf(x);
    const double ax = std::fabs(w.x), ay = std::fabs(w.y), az = std::fabs(w.z);
    const double m = ax > ay ? (ax > az ? ax : az) : (ay > az ? ay : az);
    if (m > 0 && std::isfinite(m)) {
      w = w * (1.0 / m);
      if (SeparatedAlong(f, w, x, y)) return true;
    }
  }
  return false;
}

}  // namespace bvkit::internal
