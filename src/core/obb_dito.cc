// DiTO's candidate search (Larsson and Kallberg 2011, Section 3) on the
// extremal points of a k-DOP.
//
// p0, p1: the farthest pair; p2: the point farthest from the line p0 p1;
// q0, q1: the points farthest below and above the plane of p0 p1 p2. The
// ditetrahedron's triangles (the base and up to six sides) give three frames
// each: (edge, normal, edge x normal) for each edge. The axis-aligned frame
// is a candidate too (the box of a 14- or 26-DOP's extremes is never worse).
// Each frame is scored by the surface area of the extremal points' box
// along it, the smallest kept. Everything runs in double on at most 26
// points: O(k^2) for the farthest pair, O(k) per candidate. The points sit
// in columns on the stack (Cloud): the projections of a frame's three axes
// are then plain loops the compiler vectorises, and nothing is allocated
// before the result (for obb_batch, this search is most of an object's cost).
//
// A refinement (ours, not the paper's): for each axis of the 8 best
// candidates (by area), the rotation about it that minimises the area of
// the extremal points' 2-D box (rotating calipers over their projected
// convex hull), O(k log k) per axis; then a descent from the two best
// refined frames, turning about their other axes in the same way. Scoring
// on about 26 points over-fits, so three distinct frames go to the final
// pass (the best descended one and the two best refined ones), which
// measures them on all points at once and keeps the smallest volume
// (obb_finish.cc); DiTO's own best frame competes only when fewer than
// three exist (degenerate sets). The axis-aligned frame competes
// too, at no cost (its slabs are pass 1's exact box), so no DiTO box is
// larger than the AABB.
//
// Degenerate sets fall back to what exists: one distinct point -> the axes;
// collinear -> a frame around the line; coplanar -> the base triangle's
// frames only. Thresholds are relative (1e-12 of the diameter), so that sets
// flat or straight only up to rounding are treated as such.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/obb_internal.h"

namespace bvkit::internal {
namespace {

constexpr double kFlat = 1e-12;
/// How many of DiTO's candidates (the best by area) are refined.
constexpr size_t kRefined = 8;
/// The descent after the refinement: from this many of the best refined
/// frames, at most this many sweeps (docs/obb.md, "Pose").
constexpr size_t kDescentStarts = 2;
constexpr int kDescentRounds = 2;
/// Frames the final pass measures on all points, besides the axis-aligned
/// one (whose slabs are pass 1's exact box): 9 axes, the kernel's most.
constexpr size_t kFinalFrames = 3;

Vec3 Normalized(const Vec3& v) {
  const double len = Length(v);
  return Vec3(v.x / len, v.y / len, v.z / len);
}

/// A right-handed frame whose first axis is the unit vector u: the second is
/// the coordinate axis least aligned with u (the first on ties) made
/// orthogonal to it.
Frame FrameAround(const Vec3& u) {
  int c = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::fabs(u[i]) < std::fabs(u[c])) c = i;
  }
  Vec3 axis;
  axis[c] = 1.0;
  const Vec3 v = Normalized(axis - u * Dot(axis, u));
  return {u, v, Cross(u, v)};
}

/// (edge, n made orthogonal to it, their cross product), or false when the
/// edge has no length.
bool FrameFromEdge(const Vec3& edge, const Vec3& n, Frame& frame) {
  const double len = Length(edge);
  if (!(len > 0.0)) return false;
  const Vec3 u = edge * (1.0 / len);
  const Vec3 v = n - u * Dot(n, u);
  const double vl = Length(v);
  if (!(vl > 0.5)) return false;  // n is a unit normal of a face holding the edge: vl ~ 1
  const Vec3 vn = v * (1.0 / vl);
  frame = {u, vn, Cross(u, vn)};
  return true;
}

/// At most this many points reach the search (the 26-DOP's extremes).
constexpr size_t kMaxPoints = 32;

/// The distinct points in columns.
struct Cloud {
  double x[kMaxPoints], y[kMaxPoints], z[kMaxPoints];
  size_t n = 0;

  Vec3 operator[](size_t i) const { return Vec3(x[i], y[i], z[i]); }
  /// Dot(a, point i), Dot's order of operations.
  double Along(const Vec3& a, size_t i) const { return a.x * x[i] + a.y * y[i] + a.z * z[i]; }

  /// hi - lo of Dot(a, p) over the points, Dot's order of operations: the
  /// projections in one loop (vectorised), then the min and max (exact, so
  /// any order gives the same extent).
  double Extent(const Vec3& a) const {
    double t[kMaxPoints];
    for (size_t i = 0; i < n; ++i) t[i] = Along(a, i);
    double lo = t[0], hi = t[0];
    for (size_t i = 1; i < n; ++i) lo = t[i] < lo ? t[i] : lo, hi = t[i] > hi ? t[i] : hi;
    return hi - lo;
  }
};

/// The surface area (up to a factor 2) of a box with these extents.
double BoxArea(const double e[3]) { return e[0] * e[1] + e[1] * e[2] + e[2] * e[0]; }

struct Point2 {
  double x, y;
  bool operator<(const Point2& o) const { return x < o.x || (x == o.x && y < o.y); }
  bool operator==(const Point2& o) const { return x == o.x && y == o.y; }
};

double Turn(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// Convex hull (Andrew's monotone chain) of p[0, n) (sorted and deduplicated
/// in place), counter-clockwise, no repeats, into h (2 n entries); returns
/// its size. Fixed arrays: this runs for every refined axis.
size_t Hull(Point2* p, size_t n, Point2* h) {
  std::sort(p, p + n);
  n = static_cast<size_t>(std::unique(p, p + n) - p);
  if (n < 3) {
    std::copy(p, p + n, h);
    return n;
  }
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    while (k >= 2 && Turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = n - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  return k - 1;
}

/// The frame (u, d, u x d) whose rotation about the unit axis u gives the
/// smallest-area 2-D box of pts projected on the plane normal to u (the
/// optimum has a side along a hull edge), and that box's sides (along d,
/// then across); false if the projection is a point.
/// Rotating calipers: as the edge turns counter-clockwise, the vertices of
/// largest and smallest projection along it and of largest distance from it
/// advance counter-clockwise too, so three pointers visit the hull about
/// once each, O(h) per axis where measuring every edge against every vertex
/// took O(h^2) (most of the candidate search's time). Each pointer moves
/// while the next vertex is at least as far (the projections of nearly
/// equal vertices may wiggle by rounding; then the extent read off can be
/// an ulp short, which only ranks frames, the final pass measures them) and
/// at most h steps per edge. The edge's own endpoints give the smallest
/// distance (the hull lies to its left).
bool BestAbout(const Vec3& u, const Cloud& pts, Frame& out, double extents[2]) {
  const Frame base = FrameAround(u);
  Point2 q[kMaxPoints], h[2 * kMaxPoints];
  for (size_t i = 0; i < pts.n; ++i) q[i] = {pts.Along(base[1], i), pts.Along(base[2], i)};
  const size_t hn = Hull(q, pts.n, h);
  if (hn < 2) return false;
  const auto next = [hn](size_t j) { return j + 1 < hn ? j + 1 : 0; };
  const auto along = [&h](const Point2& e, size_t j) { return e.x * h[j].x + e.y * h[j].y; };
  const auto left = [&h](const Point2& e, size_t j) { return e.x * h[j].y - e.y * h[j].x; };
  double best = 0.0, best_along = 0.0, best_left = 0.0, best_len2 = 1.0;
  Point2 dir{1, 0};
  bool any = false;
  size_t k_max = 0, k_min = 0, k_far = 0;
  for (size_t i = 0; i < hn; ++i) {
    const Point2& a = h[i];
    const Point2& b = h[next(i)];
    // The edge unnormalised: its projections scale by |e|, which changes no
    // comparison, and the area by |e|^2, divided out below, so no square root
    // or division sits on the pointers' dependency chain (it did: about a
    // quarter of the search's time).
    const Point2 e{b.x - a.x, b.y - a.y};
    const double len2 = e.x * e.x + e.y * e.y;  // scaled coordinates: no overflow
    if (!(len2 > 0.0)) continue;
    if (!any) {  // the first edge: a full scan places the pointers
      for (size_t j = 1; j < hn; ++j) {
        if (along(e, j) > along(e, k_max)) k_max = j;
        if (along(e, j) < along(e, k_min)) k_min = j;
        if (left(e, j) > left(e, k_far)) k_far = j;
      }
    } else {
      for (size_t step = 0; step < hn && along(e, next(k_max)) >= along(e, k_max); ++step) k_max = next(k_max);
      for (size_t step = 0; step < hn && along(e, next(k_min)) <= along(e, k_min); ++step) k_min = next(k_min);
      for (size_t step = 0; step < hn && left(e, next(k_far)) >= left(e, k_far); ++step) k_far = next(k_far);
    }
    const double lo1 = std::min(left(e, i), left(e, next(i)));
    const double width = along(e, k_max) - along(e, k_min), height = left(e, k_far) - lo1;
    const double area = width * height / len2;
    if (!any || area < best) {
      best = area, dir = e, any = true;
      best_along = width, best_left = height, best_len2 = len2;
    }
  }
  if (!any) return false;
  const double len = std::sqrt(best_len2);
  extents[0] = best_along / len, extents[1] = best_left / len;
  const Vec3 d = Normalized(base[1] * dir.x + base[2] * dir.y);
  const Vec3 v = Normalized(d - u * Dot(d, u));
  out = {u, v, Cross(u, v)};
  return true;
}

/// Insertion sort, stable (equal elements keep their order): for the few
/// candidates, without std::stable_sort's heap buffer.
template <class T, class Less>
void StableSort(T* a, size_t n, Less less) {
  for (size_t i = 1; i < n; ++i) {
    T v = a[i];
    size_t j = i;
    for (; j > 0 && less(v, a[j - 1]); --j) a[j] = a[j - 1];
    a[j] = v;
  }
}

/// Whether two frames have the same axes up to order and sign (to 1e-9).
bool SameAxes(const Frame& a, const Frame& b) {
  for (const Vec3& u : a) {
    bool found = false;
    for (const Vec3& v : b) found = found || std::fabs(Dot(u, v)) > 1.0 - 1e-9;
    if (!found) return false;
  }
  return true;
}

/// At most this many candidates: the axes, then three frames for each of
/// the base triangle and the six sides.
constexpr size_t kMaxCandidates = 1 + 7 * 3;

struct Search {
  const Cloud& pts;
  Frame best;
  double best_area = 0.0;
  size_t count = 0;  // candidates so far, in order (for the refinement)
  Frame all[kMaxCandidates];
  double extents[kMaxCandidates][3];  // along each of its axes
  double areas[kMaxCandidates];

  void Consider(const Frame& f) {
    double* ext = extents[count];
    for (int i = 0; i < 3; ++i) ext[i] = pts.Extent(f[i]);
    const double area = BoxArea(ext);
    all[count] = f, areas[count] = area;
    if (count == 0 || area < best_area) best = f, best_area = area;  // strict: the first of equals stays
    ++count;
  }
  /// The three frames of triangle (a, b, c), if it is not degenerate.
  void Triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, bc = c - b, ca = a - c;
    const Vec3 cr = Cross(ab, c - a);
    const double scale = Length(ab) * Length(c - a);
    if (!(Length(cr) > kFlat * scale)) return;
    const Vec3 n = Normalized(cr);
    Frame f;
    for (const Vec3& edge : {ab, bc, ca}) {
      if (FrameFromEdge(edge, n, f)) Consider(f);
    }
  }
};

}  // namespace

namespace {

/// DiTO's candidates into `search` (all of them kept in search.all); returns the best.
Frame DitoSearch(Search& search) {
  const Cloud& pts = search.pts;
  const Frame identity{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  search.Consider(identity);
  if (pts.n < 2) return search.best;

  size_t i0 = 0, i1 = 1;
  double far2 = -1.0;
  for (size_t i = 0; i < pts.n; ++i) {
    for (size_t j = i + 1; j < pts.n; ++j) {
      const double d2 = LengthSquared(pts[j] - pts[i]);
      if (d2 > far2) far2 = d2, i0 = i, i1 = j;
    }
  }
  const Vec3 p0 = pts[i0], p1 = pts[i1];
  if (!(far2 > 0.0)) return search.best;
  const Vec3 e0 = Normalized(p1 - p0);
  const double diameter = std::sqrt(far2);

  size_t i2 = i0;
  double line2 = -1.0;
  for (size_t i = 0; i < pts.n; ++i) {
    const Vec3 d = pts[i] - p0;
    const double d2 = LengthSquared(d - e0 * Dot(d, e0));
    if (d2 > line2) line2 = d2, i2 = i;
  }
  if (!(std::sqrt(line2) > kFlat * diameter)) {  // collinear
    search.Consider(FrameAround(e0));
    return search.best;
  }
  const Vec3 p2 = pts[i2];
  search.Triangle(p0, p1, p2);
  const Vec3 n = Normalized(Cross(p1 - p0, p2 - p0));

  size_t below = i0, above = i0;
  double lo = 0.0, hi = 0.0;
  for (size_t i = 0; i < pts.n; ++i) {
    const double t = Dot(n, pts[i] - p0);
    if (t < lo) lo = t, below = i;
    if (t > hi) hi = t, above = i;
  }
  for (const auto& [t, idx] : {std::pair<double, size_t>{hi, above}, std::pair<double, size_t>{-lo, below}}) {
    if (!(t > kFlat * diameter)) continue;  // flat on this side
    const Vec3 q = pts[idx];
    search.Triangle(p0, p1, q);
    search.Triangle(p1, p2, q);
    search.Triangle(p2, p0, q);
  }
  return search.best;
}

}  // namespace

std::vector<Frame> DitoFrames(const std::vector<Vec3>& input) {
  if (input.size() > kMaxPoints) throw std::logic_error("bvkit: DitoFrames takes at most 32 points");
  // Scale by a power of two so that the largest coordinate is in [0.5, 1):
  // differences and squares then neither overflow nor underflow, and the
  // frame (a set of directions) does not change.
  double big = 0.0;
  for (const Vec3& p : input)
    big = std::fmax(big, std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z))));
  int e = 0;
  if (big > 0.0) std::frexp(big, &e);
  const bool by_multiply = e > -1000 && e < 1000;  // then 2^-e is a normal double: the same as ldexp
  const double scale = by_multiply ? std::ldexp(1.0, -e) : 1.0;
  Cloud pts;
  for (const Vec3& p : input) {
    const Vec3 q = by_multiply ? p * scale : Vec3(std::ldexp(p.x, -e), std::ldexp(p.y, -e), std::ldexp(p.z, -e));
    bool seen = false;
    for (size_t i = 0; i < pts.n; ++i) seen = seen || pts[i] == q;
    if (!seen) pts.x[pts.n] = q.x, pts.y[pts.n] = q.y, pts.z[pts.n] = q.z, ++pts.n;
  }
  Search search{pts};
  const Frame dito = DitoSearch(search);
  // The refinement: about each distinct axis of the kRefined best candidates
  // (by area; the first of equals first).
  size_t order[kMaxCandidates];
  for (size_t i = 0; i < search.count; ++i) order[i] = i;
  StableSort(order, search.count, [&](size_t a, size_t b) { return search.areas[a] < search.areas[b]; });
  const size_t refine = std::min(search.count, kRefined);
  struct Scored {
    double area;
    Frame frame;
  };
  Scored refined[3 * kRefined + kDescentStarts];
  size_t refined_count = 0;
  Vec3 axes[3 * kRefined];  // each direction once (frames share edges and normals)
  size_t axis_count = 0;
  Frame f;
  for (size_t r = 0; r < refine; ++r) {
    const size_t ci = order[r];
    for (int a = 0; a < 3; ++a) {
      const Vec3& u = search.all[ci][a];
      bool seen = false;
      for (size_t w = 0; w < axis_count; ++w) seen = seen || std::fabs(Dot(u, axes[w])) > 1.0 - 1e-12;
      if (seen) continue;
      axes[axis_count++] = u;
      double sides[2];
      if (!BestAbout(u, pts, f, sides)) continue;
      // f[0] is u itself: its extent is the candidate's; the other two are
      // the 2-D box's sides (the hull's extremes are the points' extremes).
      const double ext[3] = {search.extents[ci][a], sides[0], sides[1]};
      refined[refined_count++] = {BoxArea(ext), f};
    }
  }
  StableSort(refined, refined_count, [](const Scored& a, const Scored& b) { return a.area < b.area; });
  // A short descent from the two best: about the frame's other two axes in
  // turn, the calipers' best rotation, kept when it lowers the area, for at
  // most kDescentRounds sweeps. Each refined frame is optimal only about the
  // one candidate axis it turned about; the best box in a pose where no
  // candidate axis lies near its axes is reached only by turning about
  // others (docs/obb.md, "Pose").
  const size_t starts = std::min<size_t>(refined_count, kDescentStarts);
  const size_t plain = refined_count;  // refined[0, plain): the refined frames, by area
  for (size_t s = 0; s < starts; ++s) {
    Scored cur = refined[s];
    for (int round = 0; round < kDescentRounds; ++round) {
      bool lower = false;
      for (int a = 1; a < 3; ++a) {
        const Vec3 u = cur.frame[a];
        double sides[2];
        if (!BestAbout(u, pts, f, sides)) continue;
        const double ext[3] = {pts.Extent(u), sides[0], sides[1]};
        const double area = BoxArea(ext);
        if (area < cur.area) cur = {area, f}, lower = true;
      }
      if (!lower) break;
    }
    refined[refined_count++] = cur;
  }
  // The final pass measures kFinalFrames distinct frames on all points: the
  // best descended frame (by area on the points, the first of equals
  // first), then the best refined ones. Scores on ~26 points rank the good
  // frames high but not reliably first, and a descended frame's lower area
  // on the points can be a larger box on all of them (tiger's stored pose:
  // 1.041x PCA with the two best of both kinds, 0.996 with this choice).
  // DiTO's own frame competes only when fewer exist.
  std::vector<Frame> out;
  out.reserve(kFinalFrames + 1);
  auto add = [&](const Frame& frame, size_t most) {
    bool same = false;
    for (const Frame& o : out) same = same || SameAxes(o, frame);
    if (!same && out.size() < most) out.push_back(frame);
  };
  size_t descended = plain;
  for (size_t r = plain + 1; r < refined_count; ++r) {
    if (refined[r].area < refined[descended].area) descended = r;
  }
  if (refined_count > plain) add(refined[descended].frame, kFinalFrames);
  for (size_t r = 0; r < plain; ++r) add(refined[r].frame, kFinalFrames);
  add(dito, kFinalFrames);
  // The axis-aligned frame last (it wins only when strictly smaller): its
  // slabs are the exact box of pass 1, so the final pass measures it for
  // free, and the box is never larger than the AABB (frog, where the two
  // refined frames are 3 % larger, and gaussian blobs, up to 9 %).
  add(Frame{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, kFinalFrames + 1);
  return out;
}

}  // namespace bvkit::internal
