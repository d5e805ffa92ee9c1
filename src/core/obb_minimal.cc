// The minimal box's frames (method "minimal"): the smallest-volume box over
// every direction normal to a face of the convex hull (one side flush with
// the face, the other two the minimum-area rectangle of the hull's
// projection: the search trimesh's bounding_box_oriented and Open3D's
// minimal box make), then a descent from the best few of those and of a
// coarse grid of rotations (GridStarts; minima with no face flush, such as
// the regular octahedron's, lie in basins no face-flush start reaches): about each
// axis of the frame in turn, the rotation minimising the volume (again a
// minimum-area rectangle of the projection), repeated while the volume
// falls. The descent reaches boxes with no face flush, which the face search
// cannot (O'Rourke 1985: the minimum box has two adjacent faces flush with
// hull edges, not necessarily with a face). It is a local search, not
// Jylanki's (2015) exact enumeration of edge pairs; docs/obb.md measures
// how close it comes. The descent also takes small turns about 13
// directions of the frame with a halving step (a pattern search), which
// gets past the kinks of the volume where turning about one axis stalls
// (a random tetrahedron's face-flush boxes are up to 1.3x its minimum).
// The best three results descend once more with crease turns as well: where
// two faces of the box rest on hull edges the volume has a crease, and
// only a turn along it (keeping both edges flush) lowers the volume; no
// fixed direction does (golfball's minimum, 1.1e-4 below the fixed turns').
//
// Per face the projection's hull comes from the 3-D hull's silhouette: the
// vertices of the edges between faces facing the direction and faces facing
// away (or of faces parallel to it, to 1e-9), which contain every vertex of
// the projection's hull, so a face costs O(F + S log S) for F faces and S
// silhouette vertices, not a sort of all hull vertices.
//
// Bounds: the hull stops at kMaxHullVertices vertices, or 64 times as many
// insertions (convex_hull.h; hostile sets such as
// 10^6 points on a sphere); the search then runs on the hull of the points
// snapped to a grid of 2^kGridBits cells per coordinate range (a lattice
// hull has few vertices) and the result is near-minimal, not minimal. The
// frames only choose directions: FinishObb measures them on all points.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "core/convex_hull.h"
#include "core/obb_internal.h"

namespace bvkit::internal {
namespace {

constexpr size_t kMaxHullVertices = 8192;
constexpr int kGridBits = 8;
/// Face-flush frames the descent starts from: kStartBudget / (hull
/// vertices), clamped to [kMinStarts, kMaxStarts] (a descent costs about
/// a thousand volume evaluations, each O(vertices)).
constexpr size_t kStartBudget = 4000, kMinStarts = 4, kMaxStarts = 64;
/// The rotation grid's steps per quaternion coordinate, and how many of its
/// best frames the descent also starts from (GridStarts).
constexpr int kGridSteps = 8;
constexpr size_t kGridStarts = 4;
/// The pattern search's bound on accepted moves per start.
constexpr int kMaxMoves = 400;
/// Faces within this of parallel to a direction count as parallel.
constexpr double kParallel = 1e-9;

struct P2 {
  double x, y;
  bool operator<(const P2& o) const { return x < o.x || (x == o.x && y < o.y); }
  bool operator==(const P2& o) const { return x == o.x && y == o.y; }
};

double Cross2(const P2& o, const P2& a, const P2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

/// Andrew's monotone chain, counter-clockwise, no repeats (p is sorted in place).
void Hull2(std::vector<P2>& p, std::vector<P2>& h) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  h.clear();
  if (p.size() < 3) {
    h = p;
    return;
  }
  h.resize(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
}

/// The minimum-area rectangle of a convex polygon (counter-clockwise):
/// rotating calipers, one side along an edge (Freeman and Shapira 1975).
/// Returns the area and the side's direction; area -1 for fewer than two
/// vertices.
double MinRect(const std::vector<P2>& h, P2& dir) {
  const size_t n = h.size();
  dir = {1, 0};
  if (n < 2) return -1;
  if (n == 2) {
    dir = {h[1].x - h[0].x, h[1].y - h[0].y};
    return 0;
  }
  const auto next = [n](size_t j) { return j + 1 < n ? j + 1 : 0; };
  const auto along = [&h](const P2& e, size_t j) { return e.x * h[j].x + e.y * h[j].y; };
  const auto left = [&h](const P2& e, size_t j) { return e.x * h[j].y - e.y * h[j].x; };
  double best = -1;
  size_t kmax = 0, kmin = 0, kfar = 0;
  bool placed = false;
  for (size_t i = 0; i < n; ++i) {
    const P2 e{h[next(i)].x - h[i].x, h[next(i)].y - h[i].y};
    const double len2 = e.x * e.x + e.y * e.y;
    if (!(len2 > 0)) continue;
    if (!placed) {
      for (size_t j = 1; j < n; ++j) {
        if (along(e, j) > along(e, kmax)) kmax = j;
        if (along(e, j) < along(e, kmin)) kmin = j;
        if (left(e, j) > left(e, kfar)) kfar = j;
      }
      placed = true;
    } else {
      for (size_t s = 0; s < n && along(e, next(kmax)) >= along(e, kmax); ++s) kmax = next(kmax);
      for (size_t s = 0; s < n && along(e, next(kmin)) <= along(e, kmin); ++s) kmin = next(kmin);
      for (size_t s = 0; s < n && left(e, next(kfar)) >= left(e, kfar); ++s) kfar = next(kfar);
    }
    const double width = along(e, kmax) - along(e, kmin);
    const double height = left(e, kfar) - std::min(left(e, i), left(e, next(i)));
    const double area = width * height / len2;
    if (best < 0 || area < best) best = area, dir = e;
  }
  return best;
}

Vec3 Unit(const Vec3& v) {
  const double l = Length(v);
  return Vec3(v.x / l, v.y / l, v.z / l);
}

/// Two unit vectors completing u (unit) to a right-handed frame.
void Complete(const Vec3& u, Vec3& v, Vec3& w) {
  int c = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::fabs(u[i]) < std::fabs(u[c])) c = i;
  }
  Vec3 axis;
  axis[c] = 1.0;
  v = Unit(axis - u * Dot(axis, u));
  w = Cross(u, v);
}

struct Scored {
  double volume;
  Frame frame;
};

/// The best frame with first axis u over `pts` (hull vertices, or the
/// silhouette's): the minimum-area rectangle of their projection; volume
/// from `height` (the extent along u). False when the projection is a point.
bool BestAround(const Vec3& u, const std::vector<Vec3>& pts, double height, std::vector<P2>& proj, std::vector<P2>& h2,
                Scored& out) {
  Vec3 v, w;
  Complete(u, v, w);
  proj.resize(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) proj[i] = {Dot(v, pts[i]), Dot(w, pts[i])};
  Hull2(proj, h2);
  P2 dir;
  const double area = MinRect(h2, dir);
  if (area < 0) return false;
  const Vec3 d = Unit(v * dir.x + w * dir.y);
  const Vec3 d2 = Unit(d - u * Dot(d, u));
  out = {height * area, Frame{u, d2, Cross(u, d2)}};
  return true;
}

/// Keeps the `most` smallest (the first of equals first).
void Keep(std::vector<Scored>& best, const Scored& s, size_t most) {
  size_t at = best.size();
  while (at > 0 && s.volume < best[at - 1].volume) --at;
  if (at >= most) return;
  best.insert(best.begin() + static_cast<std::ptrdiff_t>(at), s);
  if (best.size() > most) best.pop_back();
}

/// The hull with its edges, for the projections' hulls by silhouette.
class HullSearch {
 public:
  explicit HullSearch(const ConvexHull& hull) : hull_(hull) {
    const size_t nf = hull.faces.size();
    std::vector<std::array<uint32_t, 3>> directed;  // (min, max, face) per face edge
    directed.reserve(3 * nf);
    for (uint32_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = hull.faces[f][k], b = hull.faces[f][(k + 1) % 3];
        directed.push_back({std::min(a, b), std::max(a, b), f});
      }
    }
    std::sort(directed.begin(), directed.end());
    for (size_t i = 0; i + 1 < directed.size(); ++i) {
      if (directed[i][0] == directed[i + 1][0] && directed[i][1] == directed[i + 1][1]) {
        edges_.push_back({directed[i][0], directed[i][1]});
        edge_faces_.push_back({directed[i][2], directed[i + 1][2]});
        ++i;
      }
    }
    // Columns, so that the per-direction loops vectorise.
    nx_.resize(nf), ny_.resize(nf), nz_.resize(nf), side_.resize(nf);
    for (size_t f = 0; f < nf; ++f) nx_[f] = hull.normals[f].x, ny_[f] = hull.normals[f].y, nz_[f] = hull.normals[f].z;
    const size_t nv = hull.vertices.size();
    vx_.resize(nv), vy_.resize(nv), vz_.resize(nv), stamp_.assign(nv, 0);
    for (size_t v = 0; v < nv; ++v)
      vx_[v] = hull.vertices[v].x, vy_[v] = hull.vertices[v].y, vz_[v] = hull.vertices[v].z;
  }

  /// Hull vertex v projected on u.
  double Along(const Vec3& u, size_t v) const { return u.x * vx_[v] + u.y * vy_[v] + u.z * vz_[v]; }
  /// The range of the hull vertices along u.
  void Range(const Vec3& u, double& lo, double& hi) const {
    lo = hi = Along(u, 0);
    for (size_t v = 1; v < vx_.size(); ++v) {
      const double t = Along(u, v);
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
  }
  /// Extent of the hull vertices along u.
  double Extent(const Vec3& u) const {
    double lo, hi;
    Range(u, lo, hi);
    return hi - lo;
  }
  double Volume(const Frame& f) const { return Extent(f[0]) * Extent(f[1]) * Extent(f[2]); }

  /// The turn axes along the volume's creases at frame f: where two faces
  /// of the box each rest on a hull edge (to `tol` of the box's size), the
  /// turns that keep both edges flush to first order, about
  /// (n_i x e_a) x (n_j x e_b). Minima with no face flush lie on such
  /// creases (O'Rourke 1985), where every fixed turn raises the volume.
  void CreaseAxes(const Frame& f, double tol, std::vector<Vec3>& out) {
    out.clear();
    struct Flush {
      Vec3 n, e;
    };
    std::vector<Flush> flush;
    for (int i = 0; i < 3; ++i) {
      double lo, hi;
      Range(f[i], lo, hi);
      const double eps = tol * (hi - lo + 1e-300);
      for (const Edge& e : edges_) {
        const double ta = Along(f[i], e.a), tb = Along(f[i], e.b);
        if ((ta <= lo + eps && tb <= lo + eps) || (ta >= hi - eps && tb >= hi - eps)) {
          if (flush.size() < 24) flush.push_back({f[i], Unit(hull_.vertices[e.b] - hull_.vertices[e.a])});
        }
      }
    }
    for (size_t p = 0; p < flush.size(); ++p) {
      for (size_t q = p + 1; q < flush.size(); ++q) {
        const Vec3 k = Cross(Cross(flush[p].n, flush[p].e), Cross(flush[q].n, flush[q].e));
        const double l = Length(k);
        if (!(l > 1e-9)) continue;
        const Vec3 u = k * (1.0 / l);
        bool seen = false;
        for (const Vec3& o : out) seen = seen || std::fabs(Dot(o, u)) > 1.0 - 1e-12;
        if (!seen) out.push_back(u);
      }
    }
  }

  /// The best frame with first axis u (the minimum-area rectangle of the
  /// projection, from the silhouette's vertices: those of the edges between
  /// faces facing u and faces facing away, or of faces parallel to it).
  bool Around(const Vec3& u, Scored& out) {
    // Per face 1 facing u, 2 facing away, 0 parallel: an edge is on the
    // silhouette unless its faces face the same way, i.e. their codes share
    // a bit. Local pointers, so that the loop vectorises.
    const size_t nf = nx_.size();
    const double *nx = nx_.data(), *ny = ny_.data(), *nz = nz_.data();
    unsigned char* side = side_.data();
    for (size_t g = 0; g < nf; ++g) {
      const double d = u.x * nx[g] + u.y * ny[g] + u.z * nz[g];
      side[g] = static_cast<unsigned char>((d > kParallel) | (d < -kParallel) << 1);
    }
    ++mark_;
    silhouette_.clear();
    const std::array<uint32_t, 2>* faces = edge_faces_.data();
    for (size_t i = 0; i < edge_faces_.size(); ++i) {
      if (side[faces[i][0]] & side[faces[i][1]]) continue;
      const Edge& e = edges_[i];
      for (uint32_t v : {e.a, e.b}) {
        if (stamp_[v] != mark_) stamp_[v] = mark_, silhouette_.push_back(hull_.vertices[v]);
      }
    }
    if (silhouette_.empty()) return false;
    return BestAround(u, silhouette_, Extent(u), proj_, h2_, out);
  }

  /// The face-flush search: the best `starts` frames over the faces'
  /// directions, each distinct normal once (coplanar triangles share one).
  std::vector<Scored> FaceFlush(size_t starts) {
    const size_t nf = hull_.faces.size();
    std::vector<uint32_t> order(nf);
    for (uint32_t f = 0; f < nf; ++f) order[f] = f;
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      const Vec3 &na = hull_.normals[a], &nb = hull_.normals[b];
      if (na.x != nb.x) return na.x < nb.x;
      if (na.y != nb.y) return na.y < nb.y;
      if (na.z != nb.z) return na.z < nb.z;
      return a < b;
    });
    std::vector<Scored> best;
    Vec3 last(2, 2, 2);
    for (uint32_t f : order) {
      const Vec3& n = hull_.normals[f];
      if (Dot(n, last) > 1.0 - 1e-15) continue;  // a coplanar neighbour's
      last = n;
      Scored s;
      if (Around(n, s)) Keep(best, s, starts);
    }
    return best;
  }

 private:
  struct Edge {
    uint32_t a, b;  ///< its vertices; edge_faces_ holds its two faces
  };
  const ConvexHull& hull_;
  std::vector<Edge> edges_;
  std::vector<std::array<uint32_t, 2>> edge_faces_;  ///< edges_[i]'s two faces, apart: the scan reads only these
  std::vector<double> nx_, ny_, nz_, vx_, vy_, vz_;
  std::vector<unsigned char> side_;
  std::vector<uint32_t> stamp_;
  uint32_t mark_ = 0;
  std::vector<Vec3> silhouette_;
  std::vector<P2> proj_, h2_;
};

/// The frame f turned by `angle` about the unit axis k (Rodrigues).
Frame Turned(const Frame& f, const Vec3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Frame out;
  for (int i = 0; i < 3; ++i) {
    const Vec3& v = f[i];
    out[i] = v * c + Cross(k, v) * s + k * (Dot(k, v) * (1 - c));
  }
  const Vec3 a = Unit(out[0]);
  const Vec3 b = Unit(out[1] - a * Dot(out[1], a));
  return {a, b, Cross(a, b)};
}

/// The descent from a frame, on the hull: about each axis in turn the best
/// rotation (calipers), then a pattern search over small turns about 13
/// directions of the frame (its axes, the diagonals of its faces and of the
/// cube) with a halving step, which passes the kinks where turning about
/// one axis at a time stalls (the volume is only piecewise smooth), the
/// axes again after each step size that moved. Each accepted move lowers
/// the volume measured on the hull's vertices.
Scored Descend(Scored cur, HullSearch& hull, bool creases) {
  auto axes_sweep = [&] {
    for (int r = 0; r < 16; ++r) {
      bool lower = false;
      for (int a = 0; a < 3; ++a) {
        Scored s;
        if (!hull.Around(cur.frame[a], s)) continue;
        s.volume = hull.Volume(s.frame);  // measured, not the rectangle's estimate
        if (s.volume < cur.volume) cur = s, lower = true;
      }
      if (!lower) break;
    }
  };
  axes_sweep();
  int moves = 0;
  const double dirs[13][3] = {{1, 0, 0}, {0, 1, 0},  {0, 0, 1}, {1, 1, 0},  {1, -1, 0}, {1, 0, 1}, {1, 0, -1},
                              {0, 1, 1}, {0, 1, -1}, {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {-1, 1, 1}};
  std::vector<Vec3> crease_axes;
  for (double step = 0x1p-4; step > 0x1p-30 && moves < kMaxMoves; step *= 0.5) {
    bool moved = false;
    for (bool again = true; again && moves < kMaxMoves;) {
      again = false;
      auto try_turns = [&](const Vec3& k) {
        for (double sign : {1.0, -1.0}) {
          const Frame f = Turned(cur.frame, k, sign * step);
          const double v = hull.Volume(f);
          if (v < cur.volume) cur = {v, f}, again = moved = true, ++moves;
        }
      };
      for (const auto& d : dirs) try_turns(Unit(cur.frame[0] * d[0] + cur.frame[1] * d[1] + cur.frame[2] * d[2]));
      if (!again && creases) {
        hull.CreaseAxes(cur.frame, 1e-9, crease_axes);
        for (const Vec3& k : crease_axes) try_turns(k);
      }
    }
    if (moved) axes_sweep();
  }
  return cur;
}

/// The frame of the unit quaternion (w, x, y, z) / |q| (rows).
Frame QuaternionFrame(double w, double x, double y, double z) {
  const double l = std::sqrt(w * w + x * x + y * y + z * z);
  w /= l, x /= l, y /= l, z /= l;
  const Vec3 a = Unit(Vec3(1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)));
  const Vec3 b0(2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w));
  const Vec3 b = Unit(b0 - a * Dot(b0, a));
  return {a, b, Cross(a, b)};
}

/// The `most` best frames of a coarse grid of rotations, by volume on the
/// hull: quaternions on the four faces (one coordinate 1) of the cube
/// [-1, 1]^4, kGridSteps + 1 values per free coordinate. Minima with no face
/// flush lie in basins the face-flush starts can miss: the regular
/// octahedron's minimum box is 64/27, its best face-flush box 8/3.
std::vector<Scored> GridStarts(const HullSearch& hull, size_t most) {
  std::vector<Scored> best;
  for (int face = 0; face < 4; ++face) {
    for (int a = 0; a <= kGridSteps; ++a) {
      for (int b = 0; b <= kGridSteps; ++b) {
        for (int c = 0; c <= kGridSteps; ++c) {
          const double free[3] = {-1 + 2.0 * a / kGridSteps, -1 + 2.0 * b / kGridSteps, -1 + 2.0 * c / kGridSteps};
          double q[4];
          for (int i = 0, j = 0; i < 4; ++i) q[i] = i == face ? 1.0 : free[j++];
          const Frame f = QuaternionFrame(q[0], q[1], q[2], q[3]);
          Keep(best, {hull.Volume(f), f}, most);
        }
      }
    }
  }
  return best;
}

}  // namespace

std::vector<Frame> MinimalFrames(std::vector<Vec3> pts) {
  const Frame identity{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  std::sort(pts.begin(), pts.end(), kernels::ObbLexLess);
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  // Directions only: shift to the box centre and scale by a power of two to
  // a range of about 1, so that no product below overflows or underflows
  // (scaling first: p - mid itself can overflow near the double maximum).
  {
    Vec3 lo = pts[0], hi = pts[0];
    for (const Vec3& p : pts) {
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    }
    double half = 0;
    Vec3 mid;
    for (int c = 0; c < 3; ++c) mid[c] = 0.5 * lo[c] + 0.5 * hi[c], half = std::max(half, 0.5 * hi[c] - 0.5 * lo[c]);
    if (!(half > 0) || !std::isfinite(half)) return {identity};
    int e;
    std::frexp(half, &e);
    for (Vec3& p : pts) {
      for (int c = 0; c < 3; ++c) p[c] = std::ldexp(p[c], -e) - std::ldexp(mid[c], -e);
    }
  }
  ConvexHull hull = ComputeConvexHull(pts, 1e-12, kMaxHullVertices);
  if (hull.truncated) {
    // Snap to a grid (relative to the box) and take that hull instead.
    Vec3 lo = pts[0], hi = pts[0];
    for (const Vec3& p : pts) {
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    }
    double range = 0;
    for (int c = 0; c < 3; ++c) range = std::max(range, hi[c] - lo[c]);
    int e;
    std::frexp(range, &e);
    const double cell = std::ldexp(1.0, e - kGridBits);
    std::vector<Vec3> snapped(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      for (int c = 0; c < 3; ++c) snapped[i][c] = std::nearbyint((pts[i][c] - lo[c]) / cell);
    }
    std::sort(snapped.begin(), snapped.end(), kernels::ObbLexLess);
    snapped.erase(std::unique(snapped.begin(), snapped.end()), snapped.end());
    hull = ComputeConvexHull(snapped, 1e-12);
  }
  std::vector<Frame> out;
  if (hull.dimension == 0) return {identity};
  std::vector<P2> proj, h2;
  if (hull.dimension == 1) {
    Frame f;
    f[0] = Unit(hull.vertices[1] - hull.vertices[0]);
    Complete(f[0], f[1], f[2]);
    return {f};
  }
  if (hull.dimension == 2) {
    Scored s;
    if (!BestAround(hull.normals[0], hull.vertices, 0.0, proj, h2, s)) return {identity};
    return {s.frame};
  }
  HullSearch search(hull);
  const size_t starts = std::min(kMaxStarts, std::max(kMinStarts, kStartBudget / hull.vertices.size()));
  std::vector<Scored> best;
  for (Scored s : search.FaceFlush(starts)) {
    s.volume = search.Volume(s.frame);
    Keep(best, Descend(s, search, false), 3);
  }
  for (const Scored& s : GridStarts(search, kGridStarts)) Keep(best, Descend(s, search, false), 3);
  // The best three again, now with the crease turns too (at every start
  // they made the search up to 2.6x slower).
  std::vector<Scored> polished;
  for (const Scored& s : best) Keep(polished, Descend(s, search, true), 3);
  best = polished;
  for (const Scored& s : best) {
    bool finite = true;
    for (const Vec3& a : s.frame) finite = finite && std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
    if (finite) out.push_back(s.frame);
  }
  return out;  // BuildObb lets the axis-aligned box compete
}

}  // namespace bvkit::internal
