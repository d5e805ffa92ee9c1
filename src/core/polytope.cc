// KdopPolytope: the vertices and triangles of a k-DOP, by brute force.
//
// Why brute force: a k-DOP has at most 98 planes here, so trying every plane
// triple (O(m^3) candidates, O(m) to check each) costs milliseconds and, unlike
// incremental clipping or a dual convex hull, keeps no state that rounding can
// corrupt. What makes it robust:
//  - The arithmetic runs on coordinates relative to a centre of the k-DOP, so
//    plane offsets are of the polytope's size, not of its distance to 0.
//  - A tight feasibility tolerance and a merge tolerance 100 times looser: a
//    k-DOP computed from points has many planes through each extreme point
//    (one vertex, many triples), and their slightly different intersection
//    points must collapse into one vertex.
//  - Which planes a vertex lies on is decided combinatorially (the planes of
//    the triples merged into it), not by a second distance test, so the faces
//    on both sides of an edge agree on its ends and the mesh closes.
// Degenerate k-DOPs (flat, segment, point) come out as what the triples give:
// a flat one as its polygon covered twice, once per side; a segment or point
// as its vertices and no triangles.
#include "bvkit/polytope.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace bvkit {
namespace {

// Triples of unit normals with |det| below this are treated as singular. For
// the fixed sets (integer normals with components in {0, 1, 2}) a non-zero
// determinant is at least 1/27, so this only ever drops custom-set triples
// that are coplanar within about 1e-6 radians.
constexpr double kMinDet = 1e-6;
constexpr double kUnitRoundoff = 0x1p-53;
// Tolerances relative to the polytope's size and, for rounding, to the
// magnitude of the stored bounds.
constexpr double kFeasibleRelScale = 1e-10;
constexpr double kFeasibleRelMagnitude = 1e-12;
constexpr double kMergeFactor = 100.0;

// The half-space Dot(normal, x) <= offset, x relative to the local origin.
struct Plane {
  Vec3 normal;  // unit, pointing out of the polytope
  double offset;
};

// A group of merged triple intersections: one output vertex.
struct Cluster {
  Vec3 representative;  // the first point, the one later points are compared with
  Vec3 sum;
  double count = 0.0;
  std::vector<char> on_plane;  // per plane: some triple merged here used it
  int merged_into = -1;        // -1 while live
};

bool IsFinite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Solves rows[k] . x = rhs[k] by Cramer's rule; false if singular.
bool Solve3(const Vec3 rows[3], const double rhs[3], Vec3* x) {
  const Vec3 c12 = Cross(rows[1], rows[2]);
  const double det = Dot(rows[0], c12);
  if (det == 0.0 || !std::isfinite(det)) return false;
  const Vec3 sum = c12 * rhs[0] + Cross(rows[2], rows[0]) * rhs[1] + Cross(rows[0], rows[1]) * rhs[2];
  *x = sum * (1.0 / det);
  return IsFinite(*x);
}

// A unit vector perpendicular to the unit vector n.
Vec3 Perpendicular(const Vec3& n) {
  const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  const Vec3 axis = (ax <= ay && ax <= az) ? Vec3{1, 0, 0} : (ay <= az) ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
  const Vec3 p = Cross(axis, n);
  return p * (1.0 / Length(p));
}

}  // namespace

Polytope KdopPolytope(const Kdop& kdop) {
  Polytope result;
  const size_t m = kdop.normals.size();
  if (m == 0 || kdop.lo.size() != m || kdop.hi.size() != m) return result;

  // Unit normals and bounds in their units; a zero normal is no constraint
  // when its slab contains 0 and an empty set otherwise.
  std::vector<Vec3> unit;
  std::vector<double> lo, hi;
  for (size_t i = 0; i < m; ++i) {
    const Vec3& n = kdop.normals[i];
    if (!IsFinite(n) || !std::isfinite(kdop.lo[i]) || !std::isfinite(kdop.hi[i])) return result;
    const double big = std::max(std::fabs(n.x), std::max(std::fabs(n.y), std::fabs(n.z)));
    if (big == 0.0) {
      if (kdop.lo[i] <= 0.0 && 0.0 <= kdop.hi[i]) continue;
      return result;
    }
    const Vec3 scaled = n * (1.0 / big);  // avoids overflow in the length
    const double length = Length(scaled);
    unit.push_back(scaled * (1.0 / length));
    lo.push_back(kdop.lo[i] / big / length);
    hi.push_back(kdop.hi[i] / big / length);
    if (!std::isfinite(lo.back()) || !std::isfinite(hi.back())) return result;
  }
  const size_t dirs = unit.size();
  if (dirs < 3) return result;  // unbounded

  // Local origin: the least-squares point of the slab mid-planes. A singular
  // normal matrix means the normals do not span 3D: the k-DOP is unbounded.
  Vec3 rows[3] = {};
  double rhs[3] = {0.0, 0.0, 0.0};
  for (size_t i = 0; i < dirs; ++i) {
    const Vec3& n = unit[i];
    const double mid = 0.5 * lo[i] + 0.5 * hi[i];
    for (int r = 0; r < 3; ++r) {
      rows[r] = rows[r] + n * n[r];
      rhs[r] += n[r] * mid;
    }
  }
  const double trace_third = static_cast<double>(dirs) / 3.0;
  if (Dot(rows[0], Cross(rows[1], rows[2])) <= 1e-12 * trace_third * trace_third * trace_third) { return result; }
  Vec3 origin;
  if (!Solve3(rows, rhs, &origin)) return result;

  double scale = 0.0, magnitude = Length(origin);
  for (size_t i = 0; i < dirs; ++i) {
    scale = std::max(scale, hi[i] - lo[i]);
    magnitude = std::max(magnitude, std::max(std::fabs(lo[i]), std::fabs(hi[i])));
  }
  if (!std::isfinite(scale) || !std::isfinite(magnitude)) return result;
  const double feasible_tol =
      kFeasibleRelScale * scale + kFeasibleRelMagnitude * magnitude + std::numeric_limits<double>::min();
  const double merge_tol = kMergeFactor * feasible_tol;
  // Error of a triple's solution per unit of 1/|det| (Cramer's rule on offsets
  // of size scale + magnitude, a few roundings each).
  const double solve_error = 16.0 * kUnitRoundoff * (scale + magnitude);

  // Planes 2i (upper bound) and 2i + 1 (lower bound, normal flipped). Slightly
  // inverted slabs (lo > hi by rounding) are flat; clearly inverted is empty.
  std::vector<Plane> planes;
  planes.reserve(2 * dirs);
  for (size_t i = 0; i < dirs; ++i) {
    double l = lo[i], h = hi[i];
    if (l > h) {
      if (l - h > feasible_tol) return result;
      l = h = 0.5 * l + 0.5 * h;
    }
    const double center = Dot(unit[i], origin);
    planes.push_back({unit[i], h - center});
    planes.push_back({unit[i] * -1.0, center - l});
  }
  const size_t num_planes = planes.size();

  std::vector<Vec3> cross(num_planes * num_planes);
  for (size_t a = 0; a < num_planes; ++a) {
    for (size_t b = 0; b < num_planes; ++b) { cross[a * num_planes + b] = Cross(planes[a].normal, planes[b].normal); }
  }

  // Every non-singular triple whose intersection satisfies all half-spaces
  // gives a vertex; nearby ones merge (transitively, through representatives).
  std::vector<Cluster> clusters;
  std::vector<int> near;
  size_t last_violated = 0;
  for (size_t a = 0; a < num_planes; ++a) {
    for (size_t b = a + 1; b < num_planes; ++b) {
      if (a / 2 == b / 2) continue;
      const Vec3& ab = cross[a * num_planes + b];
      if (LengthSquared(ab) < kMinDet * kMinDet) continue;
      for (size_t c = b + 1; c < num_planes; ++c) {
        if (c / 2 == a / 2 || c / 2 == b / 2) continue;
        const double det = Dot(ab, planes[c].normal);
        if (!(std::fabs(det) >= kMinDet)) continue;
        const Vec3 sum = cross[b * num_planes + c] * planes[a].offset + cross[c * num_planes + a] * planes[b].offset +
                         ab * planes[c].offset;
        const Vec3 x = sum * (1.0 / det);
        const double tol = feasible_tol + solve_error / std::fabs(det);
        // The plane that rejected the last candidate is likely to reject this one.
        if (!(Dot(planes[last_violated].normal, x) - planes[last_violated].offset <= tol)) continue;
        bool feasible = true;
        for (size_t p = 0; p < num_planes; ++p) {
          if (!(Dot(planes[p].normal, x) - planes[p].offset <= tol)) {
            feasible = false;
            last_violated = p;
            break;
          }
        }
        if (!feasible) continue;

        near.clear();
        for (size_t k = 0; k < clusters.size(); ++k) {
          if (clusters[k].merged_into < 0 && LengthSquared(x - clusters[k].representative) <= merge_tol * merge_tol) {
            near.push_back(static_cast<int>(k));
          }
        }
        int target;
        if (near.empty()) {
          target = static_cast<int>(clusters.size());
          Cluster fresh;
          fresh.representative = x;
          fresh.on_plane.assign(num_planes, 0);
          clusters.push_back(std::move(fresh));
        } else {
          target = near[0];
          for (size_t k = 1; k < near.size(); ++k) {
            Cluster& other = clusters[near[k]];
            Cluster& into = clusters[target];
            into.sum = into.sum + other.sum;
            into.count += other.count;
            for (size_t p = 0; p < num_planes; ++p) into.on_plane[p] |= other.on_plane[p];
            other.merged_into = target;
            other.on_plane.clear();
          }
        }
        Cluster& cluster = clusters[target];
        cluster.sum = cluster.sum + x;
        cluster.count += 1.0;
        cluster.on_plane[a] = cluster.on_plane[b] = cluster.on_plane[c] = 1;
      }
    }
  }

  // Output vertices: live clusters in order of discovery.
  std::vector<int> index_of(clusters.size(), -1);
  std::vector<Vec3> local;  // vertex positions relative to the origin
  for (size_t k = 0; k < clusters.size(); ++k) {
    if (clusters[k].merged_into >= 0) continue;
    index_of[k] = static_cast<int>(local.size());
    local.push_back(clusters[k].sum * (1.0 / clusters[k].count));
    result.vertices.push_back(origin + local.back());
  }

  // Faces: each plane's vertices in counter-clockwise order seen from outside
  // (basis u, v with Cross(u, v) = normal), fanned from the vertex with the
  // smallest index on upper-bound planes and from the one after it on
  // lower-bound planes. A flat k-DOP's two coincident faces so use different
  // diagonals, and its double cover stays edge-manifold.
  std::vector<std::pair<double, uint32_t>> ring;
  for (size_t p = 0; p < num_planes; ++p) {
    ring.clear();
    Vec3 centroid;
    for (size_t k = 0; k < clusters.size(); ++k) {
      if (clusters[k].merged_into < 0 && clusters[k].on_plane[p]) {
        ring.push_back({0.0, static_cast<uint32_t>(index_of[k])});
        centroid = centroid + local[index_of[k]];
      }
    }
    if (ring.size() < 3) continue;
    centroid = centroid * (1.0 / static_cast<double>(ring.size()));
    const Vec3& normal = planes[p].normal;
    const Vec3 u = Perpendicular(normal);
    const Vec3 v = Cross(normal, u);
    for (auto& entry : ring) {
      const Vec3 w = local[entry.second] - centroid;
      entry.first = std::atan2(Dot(w, v), Dot(w, u));
    }
    std::sort(ring.begin(), ring.end());
    size_t start = 0;
    for (size_t k = 1; k < ring.size(); ++k) {
      if (ring[k].second < ring[start].second) start = k;
    }
    if (p % 2 == 1) start = (start + 1) % ring.size();
    std::rotate(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(start), ring.end());
    for (size_t k = 1; k + 1 < ring.size(); ++k) {
      result.triangles.push_back({ring[0].second, ring[k].second, ring[k + 1].second});
    }
  }
  return result;
}

}  // namespace bvkit
