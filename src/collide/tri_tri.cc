#include "collide/tri_tri.h"

#include <cmath>
#include <utility>

#include "collide/predicates.h"

namespace bvkit::internal {
namespace {

// ---------------------------------------------------------------------------
// 2D: a coordinate plane. Projecting along an axis the plane's normal is not
// orthogonal to is an affine bijection of that plane, so it keeps every
// intersection and every non-intersection of shapes lying in the plane.

struct Point2 {
  double x, y;
};

/// Drops axis `drop`, keeping the cyclic order (y, z), (z, x), (x, y): the
/// projected orientation of a triangle then has the sign of its normal's
/// `drop` component.
Point2 Project(const Vec3& v, int drop) {
  if (drop == 0) return {v.y, v.z};
  if (drop == 1) return {v.z, v.x};
  return {v.x, v.y};
}

int Orient(const Point2& a, const Point2& b, const Point2& c) { return Orient2d(a.x, a.y, b.x, b.y, c.x, c.y); }

bool Collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  for (int drop = 0; drop < 3; ++drop) {
    if (Orient(Project(a, drop), Project(b, drop), Project(c, drop)) != 0) return false;
  }
  return true;
}

/// An axis along which the non-degenerate triangle's projection is
/// non-degenerate, trying the normal's largest (rounded) component first.
int DropAxis(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = Cross(b - a, c - a);
  const double m[3] = {std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
  int order[3] = {0, 1, 2};
  if (m[order[1]] > m[order[0]]) std::swap(order[0], order[1]);
  if (m[order[2]] > m[order[0]]) std::swap(order[0], order[2]);
  if (m[order[2]] > m[order[1]]) std::swap(order[1], order[2]);
  for (int drop : order) {
    if (Orient(Project(a, drop), Project(b, drop), Project(c, drop)) != 0) return drop;
  }
  return order[0];  // unreachable for a non-degenerate triangle
}

/// Whether v lies between a and b in every coordinate: for collinear points,
/// whether v is on the closed segment ab.
template <typename P>
bool InBox(const P& v, const P& a, const P& b) {
  for (int k = 0; k < 3; ++k) {
    const double lo = std::fmin(a[k], b[k]), hi = std::fmax(a[k], b[k]);
    if (v[k] < lo || v[k] > hi) return false;
  }
  return true;
}

bool InBox2(const Point2& v, const Point2& a, const Point2& b) {
  return std::fmin(a.x, b.x) <= v.x && v.x <= std::fmax(a.x, b.x) && std::fmin(a.y, b.y) <= v.y &&
         v.y <= std::fmax(a.y, b.y);
}

/// Closed point-in-triangle, the triangle counterclockwise.
bool PointInTriangle2(const Point2& v, const Point2 t[3]) {
  return Orient(t[0], t[1], v) >= 0 && Orient(t[1], t[2], v) >= 0 && Orient(t[2], t[0], v) >= 0;
}

/// Closed segments, both of distinct endpoints.
bool SegmentsIntersect2(const Point2& s1, const Point2& t1, const Point2& s2, const Point2& t2) {
  const int o1 = Orient(s1, t1, s2), o2 = Orient(s1, t1, t2);
  if (o1 * o2 > 0) return false;
  if (o1 == 0 && o2 == 0) {
    // Collinear: the order along the line is the order along either
    // coordinate the segments are not constant in.
    return InBox2(s2, s1, t1) || InBox2(t2, s1, t1) || InBox2(s1, s2, t2);
  }
  const int o3 = Orient(s2, t2, s1), o4 = Orient(s2, t2, t1);
  return o3 * o4 <= 0;
}

/// Closed segment (distinct endpoints) against a closed counterclockwise
/// triangle. They are disjoint exactly when their Minkowski difference misses
/// the origin, i.e. when a line along one of its edges separates strictly:
/// both endpoints outside one triangle edge, or the triangle strictly on one
/// side of the segment's line.
bool SegmentTriangle2(const Point2& s, const Point2& t, const Point2 tri[3]) {
  for (int i = 0; i < 3; ++i) {
    const Point2& a = tri[i];
    const Point2& b = tri[(i + 1) % 3];
    if (Orient(a, b, s) < 0 && Orient(a, b, t) < 0) return false;
  }
  const int o0 = Orient(s, t, tri[0]), o1 = Orient(s, t, tri[1]), o2 = Orient(s, t, tri[2]);
  if (o0 > 0 && o1 > 0 && o2 > 0) return false;
  if (o0 < 0 && o1 < 0 && o2 < 0) return false;
  return true;
}

/// Closed counterclockwise triangles, by the same separating-edge argument:
/// disjoint exactly when one triangle lies strictly outside an edge of the other.
bool TrianglesIntersect2(const Point2 a[3], const Point2 b[3]) {
  for (int pass = 0; pass < 2; ++pass) {
    const Point2* t = pass == 0 ? a : b;
    const Point2* o = pass == 0 ? b : a;
    for (int i = 0; i < 3; ++i) {
      const Point2& u = t[i];
      const Point2& v = t[(i + 1) % 3];
      if (Orient(u, v, o[0]) < 0 && Orient(u, v, o[1]) < 0 && Orient(u, v, o[2]) < 0) return false;
    }
  }
  return true;
}

/// The non-degenerate triangle t projected along its drop axis, counterclockwise.
int ProjectCounterclockwise(const Vec3 t[3], Point2 out[3]) {
  const int drop = DropAxis(t[0], t[1], t[2]);
  for (int i = 0; i < 3; ++i) out[i] = Project(t[i], drop);
  if (Orient(out[0], out[1], out[2]) < 0) std::swap(out[1], out[2]);
  return drop;
}

// ---------------------------------------------------------------------------
// 3D pieces for degenerate triangles: a segment or a point.

/// A triangle as the hull of its vertices: a point, a segment or a triangle.
struct Hull {
  int dim;  ///< 0 point, 1 segment (s, t distinct), 2 triangle
  Vec3 s, t;
};

Hull Classify(const Vec3 v[3]) {
  if (!Collinear(v[0], v[1], v[2])) return {2, v[0], v[1]};
  // Collinear: the extremes along any axis the points are not constant in
  // are the segment's endpoints.
  for (int k = 0; k < 3; ++k) {
    int lo = 0, hi = 0;
    for (int i = 1; i < 3; ++i) {
      if (v[i][k] < v[lo][k]) lo = i;
      if (v[i][k] > v[hi][k]) hi = i;
    }
    if (v[lo][k] != v[hi][k]) return {1, v[lo], v[hi]};
  }
  return {0, v[0], v[0]};
}

bool PointTriangle3(const Vec3& p, const Vec3 t[3]) {
  if (Orient3d(t[0], t[1], t[2], p) != 0) return false;
  Point2 tri[3];
  const int drop = ProjectCounterclockwise(t, tri);
  return PointInTriangle2(Project(p, drop), tri);
}

bool SegmentTriangle3(const Vec3& s, const Vec3& t, const Vec3 tri[3]) {
  const int os = Orient3d(tri[0], tri[1], tri[2], s);
  const int ot = Orient3d(tri[0], tri[1], tri[2], t);
  if (os * ot > 0) return false;
  if (os == 0 && ot == 0) {
    Point2 t2[3];
    const int drop = ProjectCounterclockwise(tri, t2);
    return SegmentTriangle2(Project(s, drop), Project(t, drop), t2);
  }
  // The segment meets the plane (at one point); the line st passes through
  // the closed triangle exactly when it is on the same side of (or on) all
  // three directed edges (the signs of Plücker products).
  const int e0 = Orient3d(s, t, tri[0], tri[1]);
  const int e1 = Orient3d(s, t, tri[1], tri[2]);
  const int e2 = Orient3d(s, t, tri[2], tri[0]);
  return !((e0 > 0 || e1 > 0 || e2 > 0) && (e0 < 0 || e1 < 0 || e2 < 0));
}

bool SegmentSegment3(const Vec3& s1, const Vec3& t1, const Vec3& s2, const Vec3& t2) {
  if (Orient3d(s1, t1, s2, t2) != 0) return false;
  int drop = -1;
  if (!Collinear(s1, t1, s2)) {
    drop = DropAxis(s1, t1, s2);
  } else if (!Collinear(s1, t1, t2)) {
    drop = DropAxis(s1, t1, t2);
  } else {
    // All four on one line: closed intervals along that line.
    return InBox(s2, s1, t1) || InBox(t2, s1, t1) || InBox(s1, s2, t2);
  }
  return SegmentsIntersect2(Project(s1, drop), Project(t1, drop), Project(s2, drop), Project(t2, drop));
}

bool PointSegment3(const Vec3& p, const Vec3& s, const Vec3& t) { return Collinear(p, s, t) && InBox(p, s, t); }

/// Any pair of hulls, at least one of them degenerate or both coplanar.
bool HullsIntersect(const Hull& a, const Vec3 at[3], const Hull& b, const Vec3 bt[3]) {
  if (a.dim < b.dim) return HullsIntersect(b, bt, a, at);
  if (a.dim == 2) {
    if (b.dim == 0) return PointTriangle3(b.s, at);
    if (b.dim == 1) return SegmentTriangle3(b.s, b.t, at);
    Point2 pa[3], pb[3];
    const int drop = ProjectCounterclockwise(at, pa);
    for (int i = 0; i < 3; ++i) pb[i] = Project(bt[i], drop);
    if (Orient(pb[0], pb[1], pb[2]) < 0) std::swap(pb[1], pb[2]);
    return TrianglesIntersect2(pa, pb);
  }
  if (a.dim == 1) {
    if (b.dim == 0) return PointSegment3(b.s, a.s, a.t);
    return SegmentSegment3(a.s, a.t, b.s, b.t);
  }
  return a.s == b.s;
}

// ---------------------------------------------------------------------------
// Guigue-Devillers for two non-degenerate triangles that cross each other's
// planes.

/// The vertex alone on its side of the other plane (the other two on the
/// opposite closed side) and the side it is on: a vertex strictly off the
/// plane where there is one, else (two on one side, one on the plane) the
/// vertex on the plane, counted on the side opposite the other two.
int AloneVertex(const int s[3], int* side) {
  int pos = 0, neg = 0;
  for (int i = 0; i < 3; ++i) {
    pos += s[i] > 0;
    neg += s[i] < 0;
  }
  for (int i = 0; i < 3; ++i) {
    if (pos == 1 && s[i] > 0) return *side = 1, i;
    if (pos != 1 && neg == 1 && s[i] < 0) return *side = -1, i;
  }
  for (int i = 0; i < 3; ++i) {
    if (s[i] == 0) return *side = pos == 2 ? -1 : 1, i;
  }
  return *side = 0, 0;  // unreachable: not all signs equal
}

/// sp: p's vertices against q's plane; sq: q's against p's. Neither all equal.
bool CrossingTrianglesIntersect(const Vec3 p_in[3], const Vec3 q_in[3], const int sp_in[3], const int sq_in[3]) {
  Vec3 p[3], q[3];
  int sp[3], sq[3];
  int side = 0;
  // p's lone vertex first (a cyclic shift keeps p's orientation), then q
  // turned so that it lies on q's positive side.
  const int ip = AloneVertex(sp_in, &side);
  for (int i = 0; i < 3; ++i) {
    p[i] = p_in[(ip + i) % 3];
    sp[i] = sp_in[(ip + i) % 3];
    q[i] = q_in[i];
    sq[i] = sq_in[i];
  }
  if (side < 0) {
    std::swap(q[1], q[2]);
    std::swap(sq[1], sq[2]);
    for (int& s : sp) s = -s;
  }
  // The same for q's lone vertex against p's plane.
  const int iq = AloneVertex(sq, &side);
  const Vec3 q0 = q[iq], q1 = q[(iq + 1) % 3], q2 = q[(iq + 2) % 3];
  q[0] = q0;
  q[1] = q1;
  q[2] = q2;
  if (side < 0) std::swap(p[1], p[2]);
  // Both triangles meet the line L the planes share in a segment; the
  // segments overlap exactly when these two orientations say that neither
  // lies beyond the other's end along L.
  return Orient3d(p[0], p[1], q[0], q[1]) <= 0 && Orient3d(p[0], p[2], q[2], q[0]) <= 0;
}

/// The decision once q's signs against p's plane are known; signs_p fills
/// p's against q's plane (asked only when needed).
template <class SignsP>
bool IntersectGivenSigns(const Vec3 p[3], const Vec3 q[3], const int sq[3], SignsP&& signs_p) {
  if (sq[0] == sq[1] && sq[1] == sq[2]) {
    if (sq[0] != 0) return false;
    // p is degenerate, or q lies in p's plane.
    return HullsIntersect(Classify(p), p, Classify(q), q);
  }
  // p is non-degenerate (a degenerate p has every point on its "plane").
  int sp[3];
  signs_p(sp);
  if (sp[0] == sp[1] && sp[1] == sp[2]) {
    if (sp[0] != 0) return false;
    // All of p on q's plane while q crosses p's: q is degenerate.
    return HullsIntersect(Classify(q), q, Hull{2, p[0], p[1]}, p);
  }
  return CrossingTrianglesIntersect(p, q, sp, sq);
}

/// Orient3d(t0, t1, t2, d) by the precomputed plane, decided by `bound`
/// where it can be, else by Orient3d itself.
int PlaneSign(const Vec3 t[3], const TrianglePlane& pl, double bound, const Vec3& d) {
  const double wx = d.x - t[0].x, wy = d.y - t[0].y, wz = d.z - t[0].z;
  const double det = wx * pl.m[0] + wy * pl.m[1] + wz * pl.m[2];
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return Orient3d(t[0], t[1], t[2], d);
}

/// The filter bound for Orient3d(t0, t1, t2, d) with every |d - t0| coordinate
/// at most `extent` (docs/collide.md): kFactor extent pm_sum, plus the underflow term.
double PlaneBound(const TrianglePlane& pl, double extent) {
  return Orient3dPlane::kFactor * (extent * pl.pm_sum) + (3.0 * extent + 2.0) * Orient3dPlane::kUnderflowSlack;
}

}  // namespace

bool TrianglesIntersect(const Vec3 p[3], const Vec3 q[3]) {
  const Orient3dPlane p_plane(p[0], p[1], p[2]);
  const int sq[3] = {p_plane.Sign(q[0]), p_plane.Sign(q[1]), p_plane.Sign(q[2])};
  return IntersectGivenSigns(p, q, sq, [&](int sp[3]) {
    const Orient3dPlane q_plane(q[0], q[1], q[2]);
    for (int i = 0; i < 3; ++i) sp[i] = q_plane.Sign(p[i]);
  });
}

TrianglePlane MakeTrianglePlane(const Vec3 t[3]) {
  // Orient3dPlane's formulas, so the determinant is computed the same way.
  const Vec3& a = t[0];
  const Vec3& b = t[1];
  const Vec3& c = t[2];
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  TrianglePlane pl;
  pl.m[0] = uy * vz - uz * vy;
  pl.m[1] = uz * vx - ux * vz;
  pl.m[2] = ux * vy - uy * vx;
  const double p0 = std::fabs(uy * vz) + std::fabs(uz * vy);
  const double p1 = std::fabs(uz * vx) + std::fabs(ux * vz);
  const double p2 = std::fabs(ux * vy) + std::fabs(uy * vx);
  pl.pm_sum = (p0 + p1) + p2;
  return pl;
}

bool TrianglesIntersect(const Vec3 p[3], const TrianglePlane& pp, const Vec3 q[3], const TrianglePlane& pq,
                        double extent) {
  const double bp = PlaneBound(pp, extent);
  const int sq[3] = {PlaneSign(p, pp, bp, q[0]), PlaneSign(p, pp, bp, q[1]), PlaneSign(p, pp, bp, q[2])};
  return IntersectGivenSigns(p, q, sq, [&](int sp[3]) {
    const double bq = PlaneBound(pq, extent);
    for (int i = 0; i < 3; ++i) sp[i] = PlaneSign(q, pq, bq, p[i]);
  });
}

}  // namespace bvkit::internal
