// Quickhull (Barber, Dobkin and Huhdanpaa 1996) in double, for the minimal
// box's candidate directions.
//
// The points are shifted to their box centre and scaled by a power of two to
// a coordinate range of about 1; a point counts as outside a face only when
// it lies more than `tolerance` beyond its plane (the planes' own rounding is
// ~1e-16 there), so rounding never decides visibility. Each step takes the
// farthest outside point of a face, the connected set of faces it sees
// beyond the tolerance, and that set's boundary (the horizon); when the
// horizon is not one simple cycle (which the tolerance can cause on
// near-degenerate input) or a new face would have no area, the point is
// skipped instead of inserted, so the structure stays a closed 2-manifold
// and every point is inserted or dropped at most once: at most n steps, the
// run cannot cycle. A skipped point lies within a few tolerances of the hull
// (it saw only faces it was at most that far beyond). The minimal box only
// takes directions from the hull and measures them on all points, so a
// point the hull misses by a tolerance cannot make the box miss it.
#include "core/convex_hull.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace bvkit::internal {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
/// Quickhull steps allowed per vertex of the bound (ComputeConvexHull).
constexpr size_t kInsertionsPerVertex = 64;

struct Face {
  uint32_t v[3];
  uint32_t nbr[3];  // nbr[k]: the face across edge (v[k], v[k + 1])
  Vec3 n;
  double offset = 0;
  std::vector<uint32_t> outside;
  uint32_t mark = 0;
  bool alive = true;
};

Vec3 Unit(const Vec3& v) {
  const double l = Length(v);
  return Vec3(v.x / l, v.y / l, v.z / l);
}

class Quickhull {
 public:
  Quickhull(const std::vector<Vec3>& q, double eps) : q_(q), eps_(eps) {}

  double Distance(const Face& f, uint32_t i) const { return Dot(f.n, q_[i]) - f.offset; }

  /// A face (a, b, c) with its plane; false when it has no area.
  bool Plane(uint32_t a, uint32_t b, uint32_t c, Vec3& n, double& offset) const {
    const Vec3 cr = Cross(q_[b] - q_[a], q_[c] - q_[a]);
    const double l = Length(cr);
    if (!(l > 1e-300)) return false;
    n = cr * (1.0 / l);
    offset = Dot(n, q_[a]);
    return true;
  }

  uint32_t NewFace(uint32_t a, uint32_t b, uint32_t c, const Vec3& n, double offset) {
    uint32_t id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
    } else {
      id = static_cast<uint32_t>(faces_.size());
      faces_.emplace_back();
    }
    Face& f = faces_[id];
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    f.nbr[0] = f.nbr[1] = f.nbr[2] = kNone;
    f.n = n, f.offset = offset;
    f.outside.clear();
    f.mark = 0, f.alive = true;
    return id;
  }

  /// The tetrahedron of four affinely independent points, outward.
  void Start(const uint32_t s[4]) {
    uint32_t ids[4];
    for (int omit = 0; omit < 4; ++omit) {
      uint32_t t[3];
      int k = 0;
      for (int j = 0; j < 4; ++j) {
        if (j != omit) t[k++] = s[j];
      }
      Vec3 n;
      double off;
      Plane(t[0], t[1], t[2], n, off);
      if (Dot(n, q_[s[omit]]) - off > 0) std::swap(t[1], t[2]), n = n * -1.0, off = -off;
      ids[omit] = NewFace(t[0], t[1], t[2], n, off);
    }
    for (uint32_t f : ids) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = faces_[f].v[k], b = faces_[f].v[(k + 1) % 3];
        for (uint32_t g : ids) {
          for (int m = 0; m < 3; ++m) {
            if (faces_[g].v[m] == b && faces_[g].v[(m + 1) % 3] == a) faces_[f].nbr[k] = g;
          }
        }
      }
    }
  }

  /// Puts point i in the outside set of the first face it lies beyond.
  void Assign(uint32_t i, const uint32_t* candidates, size_t count) {
    for (size_t c = 0; c < count; ++c) {
      Face& f = faces_[candidates[c]];
      if (Distance(f, i) > eps_) {
        f.outside.push_back(i);
        return;
      }
    }
  }

  void Run(size_t max_vertices, size_t& vertex_count, size_t& skipped, bool& truncated) {
    const size_t max_insertions =
        max_vertices > SIZE_MAX / kInsertionsPerVertex ? SIZE_MAX : kInsertionsPerVertex * max_vertices;
    size_t insertions = 0;
    std::vector<uint32_t> vertex_mark(q_.size(), 0);
    std::vector<uint32_t> pending;
    for (uint32_t f = 0; f < faces_.size(); ++f) {
      if (faces_[f].alive && !faces_[f].outside.empty()) pending.push_back(f);
    }
    std::vector<uint32_t> visible, stack, fresh, moved;
    struct Edge {
      uint32_t a, b, across;
    };
    std::vector<Edge> horizon;
    std::vector<uint32_t> next_of;  // horizon edge starting at a vertex (per step, sparse)
    uint32_t mark = 0;
    while (!pending.empty()) {
      const uint32_t f0 = pending.back();
      Face& start = faces_[f0];
      if (!start.alive || start.outside.empty()) {
        pending.pop_back();
        continue;
      }
      // The bound is on the hull's vertices now (what the box search pays
      // for), not on insertions: on golfball and hand more than 8192
      // insertions leave 1,344 and 6,002 vertices. Insertions are bounded too
      // (kInsertionsPerVertex per allowed vertex), for the run time.
      if (vertex_count >= max_vertices || insertions >= max_insertions) {
        truncated = true;
        return;
      }
      size_t best = 0;
      double far = -1;
      for (size_t j = 0; j < start.outside.size(); ++j) {
        const double d = Distance(start, start.outside[j]);
        if (d > far) far = d, best = j;
      }
      const uint32_t eye = start.outside[best];
      // The faces the eye sees beyond the tolerance, connected to f0.
      ++mark;
      visible.clear(), stack.assign(1, f0);
      faces_[f0].mark = mark;
      while (!stack.empty()) {
        const uint32_t f = stack.back();
        stack.pop_back();
        visible.push_back(f);
        for (uint32_t g : faces_[f].nbr) {
          if (faces_[g].mark == mark) continue;
          if (Distance(faces_[g], eye) > eps_) faces_[g].mark = mark, stack.push_back(g);
        }
      }
      horizon.clear();
      for (uint32_t f : visible) {
        for (int k = 0; k < 3; ++k) {
          const uint32_t g = faces_[f].nbr[k];
          if (faces_[g].mark != mark) horizon.push_back({faces_[f].v[k], faces_[f].v[(k + 1) % 3], g});
        }
      }
      // One simple cycle, and every new face with area; else skip the eye.
      bool ok = !horizon.empty();
      std::vector<uint32_t> order;
      if (ok) {
        std::sort(horizon.begin(), horizon.end(), [](const Edge& x, const Edge& y) { return x.a < y.a; });
        for (size_t j = 1; ok && j < horizon.size(); ++j) ok = horizon[j].a != horizon[j - 1].a;
      }
      if (ok) {
        auto find = [&](uint32_t a) -> size_t {
          const auto it =
              std::lower_bound(horizon.begin(), horizon.end(), a, [](const Edge& e, uint32_t v) { return e.a < v; });
          return it != horizon.end() && it->a == a ? static_cast<size_t>(it - horizon.begin()) : horizon.size();
        };
        size_t j = 0;
        do {
          order.push_back(static_cast<uint32_t>(j));
          j = find(horizon[j].b);
        } while (j < horizon.size() && j != 0 && order.size() <= horizon.size());
        ok = j == 0 && order.size() == horizon.size();
      }
      std::vector<Vec3> normals(horizon.size());
      std::vector<double> offsets(horizon.size());
      for (size_t j = 0; ok && j < order.size(); ++j) {
        const Edge& e = horizon[order[j]];
        ok = Plane(e.a, e.b, eye, normals[j], offsets[j]);
      }
      if (!ok) {
        start.outside.erase(start.outside.begin() + static_cast<std::ptrdiff_t>(best));
        ++skipped;
        continue;
      }
      // The visible faces form a disk bounded by the horizon (one simple
      // cycle): its vertices off the horizon leave the hull, the eye joins.
      for (const Edge& e : horizon) vertex_mark[e.a] = mark;
      for (uint32_t f : visible) {
        for (uint32_t v : faces_[f].v) {
          if (vertex_mark[v] != mark) vertex_mark[v] = mark, --vertex_count;
        }
      }
      ++insertions;
      moved.clear();
      for (uint32_t f : visible) {
        for (uint32_t i : faces_[f].outside) {
          if (i != eye) moved.push_back(i);
        }
        faces_[f].outside.clear();
        faces_[f].outside.shrink_to_fit();
        faces_[f].alive = false;
      }
      fresh.clear();
      for (size_t j = 0; j < order.size(); ++j) {
        const Edge& e = horizon[order[j]];
        fresh.push_back(NewFace(e.a, e.b, eye, normals[j], offsets[j]));
      }
      for (size_t j = 0; j < order.size(); ++j) {
        const Edge& e = horizon[order[j]];
        Face& f = faces_[fresh[j]];
        f.nbr[0] = e.across;
        f.nbr[1] = fresh[(j + 1) % fresh.size()];
        f.nbr[2] = fresh[(j + fresh.size() - 1) % fresh.size()];
        Face& g = faces_[e.across];
        for (int k = 0; k < 3; ++k) {
          if (g.v[k] == e.b && g.v[(k + 1) % 3] == e.a) g.nbr[k] = fresh[j];
        }
      }
      for (uint32_t f : visible) free_.push_back(f);
      for (uint32_t i : moved) Assign(i, fresh.data(), fresh.size());
      ++vertex_count;
      for (uint32_t f : fresh) {
        if (!faces_[f].outside.empty()) pending.push_back(f);
      }
    }
  }

  const std::vector<Face>& faces() const { return faces_; }

 private:
  const std::vector<Vec3>& q_;
  double eps_;
  std::vector<Face> faces_;
  std::vector<uint32_t> free_;
};

}  // namespace

ConvexHull ComputeConvexHull(const std::vector<Vec3>& points, double tolerance, size_t max_vertices) {
  ConvexHull hull;
  const size_t n = points.size();
  if (n == 0) return hull;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  }
  Vec3 mid;
  double range = 0;
  for (int c = 0; c < 3; ++c) {
    mid[c] = 0.5 * lo[c] + 0.5 * hi[c];
    range = std::max({range, hi[c] - mid[c], mid[c] - lo[c]});
  }
  if (!(range > 0) || !std::isfinite(range)) {
    hull.vertices.push_back(points[0]);
    return hull;
  }
  int e;
  std::frexp(range, &e);
  std::vector<Vec3> q(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 d = points[i] - mid;
    q[i] = Vec3(std::ldexp(d.x, -e), std::ldexp(d.y, -e), std::ldexp(d.z, -e));
  }
  const double eps = tolerance;
  // The initial simplex: the farthest pair among the axis extremes, the point
  // farthest from their line, the point farthest from their plane.
  uint32_t ext[6] = {0, 0, 0, 0, 0, 0};
  for (uint32_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      if (q[i][c] < q[ext[2 * c]][c]) ext[2 * c] = i;
      if (q[i][c] > q[ext[2 * c + 1]][c]) ext[2 * c + 1] = i;
    }
  }
  uint32_t s[4] = {ext[0], ext[1], 0, 0};
  double d2 = -1;
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) {
      const double d = LengthSquared(q[ext[b]] - q[ext[a]]);
      if (d > d2) d2 = d, s[0] = ext[a], s[1] = ext[b];
    }
  }
  if (!(std::sqrt(d2) > eps)) {
    hull.vertices.push_back(points[s[0]]);
    return hull;
  }
  const Vec3 u = Unit(q[s[1]] - q[s[0]]);
  double line = -1;
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3 d = q[i] - q[s[0]];
    const double l = Length(d - u * Dot(d, u));
    if (l > line) line = l, s[2] = i;
  }
  if (!(line > eps)) {
    hull.dimension = 1;
    hull.vertices = {points[s[0]], points[s[1]]};
    return hull;
  }
  const Vec3 normal = Unit(Cross(q[s[1]] - q[s[0]], q[s[2]] - q[s[0]]));
  double plane = -1;
  for (uint32_t i = 0; i < n; ++i) {
    const double d = std::fabs(Dot(normal, q[i] - q[s[0]]));
    if (d > plane) plane = d, s[3] = i;
  }
  if (!(plane > eps)) {
    hull.dimension = 2;
    hull.vertices = points;
    hull.normals = {normal};
    return hull;
  }
  Quickhull qh(q, eps);
  qh.Start(s);
  uint32_t first[4];
  {
    uint32_t k = 0;
    for (uint32_t f = 0; f < qh.faces().size(); ++f) first[k++] = f;
  }
  for (uint32_t i = 0; i < n; ++i) {
    if (i != s[0] && i != s[1] && i != s[2] && i != s[3]) qh.Assign(i, first, 4);
  }
  size_t vertex_count = 4;
  qh.Run(max_vertices, vertex_count, hull.skipped, hull.truncated);
  hull.dimension = 3;
  std::vector<uint32_t> remap(n, kNone);
  for (const Face& f : qh.faces()) {
    if (!f.alive) continue;
    std::array<uint32_t, 3> tri;
    for (int k = 0; k < 3; ++k) {
      if (remap[f.v[k]] == kNone) {
        remap[f.v[k]] = static_cast<uint32_t>(hull.vertices.size());
        hull.vertices.push_back(points[f.v[k]]);
      }
      tri[k] = remap[f.v[k]];
    }
    hull.faces.push_back(tri);
    hull.normals.push_back(f.n);
  }
  return hull;
}

}  // namespace bvkit::internal
