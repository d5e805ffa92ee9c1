#include "collide/collide_frame.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "bvkit/errors.h"

namespace bvkit::internal {
namespace {

double MaxAbs(const Vec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

bool IsSignedPermutation(const RigidMotion& m) {
  for (int i = 0; i < 3; ++i) {
    int nonzero = 0;
    for (int j = 0; j < 3; ++j) {
      const double v = m.r[i][j];
      if (v != 0.0 && v != 1.0 && v != -1.0) return false;
      nonzero += v != 0.0;
    }
    if (nonzero != 1) return false;
  }
  return true;
}

double Norm1(const Vec3& v) { return std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z); }

/// Weights of d in the basis (p, q, r) by Cramer's rule, clamped at 0;
/// false if the basis is nearly flat or the residual exceeds 2^-40.
bool Solve(const Vec3& d, const Vec3& p, const Vec3& q, const Vec3& r, double lam[3]) {
  const double det = Dot(p, Cross(q, r));
  if (!(std::fabs(det) > 1e-3)) return false;
  // max(0, x) by a comparison (std::fmax is a libm call here; NaN gives 0 either way).
  auto clamp = [](double x) { return x > 0.0 ? x : 0.0; };
  lam[0] = clamp(Dot(d, Cross(q, r)) / det);
  lam[1] = clamp(Dot(p, Cross(d, r)) / det);
  lam[2] = clamp(Dot(p, Cross(q, d)) / det);
  const Vec3 e = d - (p * lam[0] + q * lam[1] + r * lam[2]);
  // The computed residual plus a bound on its own rounding (4 roundings a term).
  const double bound = Norm1(e) + 0x1p-50 * (Norm1(d) + lam[0] * Norm1(p) + lam[1] * Norm1(q) + lam[2] * Norm1(r));
  return bound <= 0x1p-40;
}

void AddCone(const Cone& c, int dir, double t, int k_other, SlabPlan::Cones& out) {
  out.dir.push_back(dir);
  out.t.push_back(t);
  for (int e = 0; e < 3; ++e) {
    // (neg ? -lo : hi) for the upper end, (neg ? -hi : lo) for the lower.
    out.ih.push_back(c.neg[e] ? c.idx[e] : k_other + c.idx[e]);
    out.il.push_back(c.neg[e] ? k_other + c.idx[e] : c.idx[e]);
    out.w.push_back(c.neg[e] ? -c.lam[e] : c.lam[e]);
  }
}

void MakeSlabPlan(CollideFrame& f, size_t ka, size_t kb) {
  SlabPlan& p = f.plan;
  p.ka = ka, p.kb = kb;
  p.identity = ka == kb;
  // Sized once: growing a dozen vectors by doubling was a hundred
  // allocations, a visible part of a first-hit query.
  const size_t matched =
      static_cast<size_t>(std::count_if(f.a_match.begin(), f.a_match.end(), [](int i) { return i >= 0; }));
  p.match_a.reserve(matched), p.match_b.reserve(matched), p.match_t.reserve(matched);
  for (auto [c, k] : {std::pair<SlabPlan::Cones*, size_t>{&p.a, ka - matched}, {&p.b, kb - matched}}) {
    c->dir.reserve(k), c->t.reserve(k), c->ih.reserve(3 * k), c->il.reserve(3 * k), c->w.reserve(3 * k);
  }
  for (size_t j = 0; j < ka; ++j) {
    const int i = f.a_match[j];
    p.identity = p.identity && i == int(j);
    if (i >= 0) {
      p.match_a.push_back(int(j));
      p.match_b.push_back(i);
      p.match_t.push_back(f.a_dir_t[j]);
    } else {
      AddCone(f.a_dir_cone[j], int(j), f.a_dir_t[j], int(kb), p.a);
    }
  }
  for (size_t i = 0; i < kb; ++i) {
    if (!f.b_matched[i]) AddCone(f.b_dir_cone[i], int(i), f.b_dir_t[i], int(ka), p.b);
  }
}

/// The facet triangles of the hull of a slab normal set and its negations:
/// the cone of the smallest weight sum that holds d is spanned by the facet
/// the ray d meets (that sum is the hull's gauge at d, the largest g . d over
/// facets with g = n / h), so a direction costs one dot a facet and a solve
/// or two, where searching the 56 triples of its 8 nearest normals cost 56
/// solves (most of a rotated first-hit query).
struct ConeTable {
  std::vector<Vec3> normals;
  std::vector<double> gx, gy, gz;  ///< per facet triangle: its plane's n / h (n . x <= h on the hull), by coordinate
  std::vector<int> tri;            ///< 3 signed indices per triangle (2 i: +normal i, 2 i + 1: -normal i)
  std::vector<Vec3> point;         ///< the signed normals
};

std::shared_ptr<const ConeTable> MakeConeTable(const std::vector<Vec3>& normals) {
  auto t = std::make_shared<ConeTable>();
  t->normals = normals;
  for (const Vec3& n : normals) t->point.push_back(n), t->point.push_back(n * -1.0);
  const std::vector<Vec3>& p = t->point;
  const int m = static_cast<int>(p.size());
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      for (int k = j + 1; k < m; ++k) {
        Vec3 n = Cross(p[j] - p[i], p[k] - p[i]);
        const double len = Norm1(n);
        if (!(len > 1e-9)) continue;  // collinear
        double h = Dot(n, p[i]);
        if (h < 0) n = n * -1.0, h = -h;
        if (!(h > 1e-9 * len)) continue;  // a plane through the origin is no facet
        bool facet = true;
        for (int e = 0; e < m && facet; ++e) facet = Dot(n, p[e]) <= h + 1e-9 * len * (1.0 + Norm1(p[e]));
        if (!facet) continue;
        const Vec3 g = n * (1.0 / h);
        t->gx.push_back(g.x), t->gy.push_back(g.y), t->gz.push_back(g.z);
        t->tri.insert(t->tri.end(), {i, j, k});
      }
    }
  }
  return t;
}

/// The cone of the octant's three axis normals, which holds every direction:
/// where the searches start.
Cone OctantCone(const Vec3& d, const int axis[3]) {
  Cone cone;
  for (int c = 0; c < 3; ++c) {
    cone.idx[c] = axis[c];
    cone.lam[c] = std::fabs(d[c]);
    cone.neg[c] = d[c] < 0;
  }
  return cone;
}

/// A set with more than this many normals is searched per direction (the
/// triples of the 8 nearest signed normals) instead: the facet table's
/// brute force grows as the fourth power of the set.
constexpr size_t kMaxTableNormals = 64;

Cone DecomposeNearest(const Vec3& d, const std::vector<Vec3>& normals, const int axis[3]) {
  Cone best = OctantCone(d, axis);
  double best_sum = best.lam[0] + best.lam[1] + best.lam[2];
  constexpr int kTop = 8;
  struct Cand {
    double dot;
    int idx;
    bool neg;
  };
  std::vector<Cand> cand;
  for (size_t i = 0; i < normals.size(); ++i) {
    const double dot = Dot(d, normals[i]);
    cand.push_back({dot, int(i), false});
    cand.push_back({-dot, int(i), true});
  }
  const size_t top = std::min<size_t>(kTop, cand.size());
  std::partial_sort(cand.begin(), cand.begin() + top, cand.end(), [](const Cand& x, const Cand& y) {
    return x.dot != y.dot ? x.dot > y.dot : (x.idx != y.idx ? x.idx < y.idx : x.neg < y.neg);
  });
  auto vec = [&](const Cand& c) { return c.neg ? normals[c.idx] * -1.0 : normals[c.idx]; };
  for (size_t i = 0; i < top; ++i) {
    for (size_t j = i + 1; j < top; ++j) {
      for (size_t k = j + 1; k < top; ++k) {
        double lam[3];
        if (!Solve(d, vec(cand[i]), vec(cand[j]), vec(cand[k]), lam)) continue;
        const double sum = lam[0] + lam[1] + lam[2];
        if (sum < best_sum) {
          best_sum = sum;
          const Cand* cs[3] = {&cand[i], &cand[j], &cand[k]};
          for (int c = 0; c < 3; ++c) best.idx[c] = cs[c]->idx, best.lam[c] = lam[c], best.neg[c] = cs[c]->neg;
        }
      }
    }
  }
  return best;
}

/// The table of a normal set, made once per distinct set (a few sets in practice).
/// nullptr for a set above kMaxTableNormals.
std::shared_ptr<const ConeTable> ConeTableFor(const std::vector<Vec3>& normals) {
  if (normals.size() > kMaxTableNormals) return nullptr;
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const ConeTable>> tables;
  constexpr size_t kMaxTables = 64;
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& t : tables) {
      if (t->normals == normals) return t;
    }
  }
  std::shared_ptr<const ConeTable> made = MakeConeTable(normals);
  std::lock_guard<std::mutex> lock(mutex);
  if (tables.size() < kMaxTables) tables.push_back(made);
  return made;
}

Cone DecomposeWith(const Vec3& d, const ConeTable& table, const int axis[3]) {
  Cone best = OctantCone(d, axis);
  double best_sum = best.lam[0] + best.lam[1] + best.lam[2];
  const size_t nt = table.gx.size();
  const double* gx = table.gx.data();
  const double* gy = table.gy.data();
  const double* gz = table.gz.data();
  auto dot = [&](size_t f) { return gx[f] * d.x + gy[f] * d.y + gz[f] * d.z; };
  // The largest g . d and its first facet, over four independent lanes (a
  // single running maximum was a chain of dependent compares, most of the
  // cost of a direction).
  double lane_top[4] = {-1, -1, -1, -1};
  size_t lane_arg[4] = {0, 0, 0, 0};
  size_t f = 0;
  for (; f + 4 <= nt; f += 4) {
    for (int l = 0; l < 4; ++l) {
      const double v = dot(f + l);
      const bool up = v > lane_top[l];
      lane_top[l] = up ? v : lane_top[l];
      lane_arg[l] = up ? f + l : lane_arg[l];
    }
  }
  for (; f < nt; ++f) {
    const double v = dot(f);
    if (v > lane_top[0]) lane_top[0] = v, lane_arg[0] = f;
  }
  double top = lane_top[0];
  size_t arg = lane_arg[0];
  for (int l = 1; l < 4; ++l) {
    if (lane_top[l] > top || (lane_top[l] == top && lane_arg[l] < arg)) top = lane_top[l], arg = lane_arg[l];
  }
  auto take = [&](size_t facet) {
    const int* s = &table.tri[3 * facet];
    double lam[3];
    if (!Solve(d, table.point[s[0]], table.point[s[1]], table.point[s[2]], lam)) return false;
    const double sum = lam[0] + lam[1] + lam[2];
    if (!(sum < best_sum)) return false;
    best_sum = sum;
    for (int c = 0; c < 3; ++c) best.idx[c] = s[c] / 2, best.lam[c] = lam[c], best.neg[c] = (s[c] & 1) != 0;
    return true;
  };
  // The facet the ray meets, almost always; where it does not solve (the
  // other half of a quad, a ray on an edge), every facet tied with it.
  if (nt == 0 || take(arg)) return best;
  // Facets within rounding of the largest: the ray meets one of them.
  const double floor = top - 1e-9 * (top + Norm1(d));
  for (size_t g = 0; g < nt; ++g) {
    if (dot(g) >= floor) take(g);
  }
  return best;
}

}  // namespace

Cone Decompose(const Vec3& d, const std::vector<Vec3>& normals, const int axis[3]) {
  const std::shared_ptr<const ConeTable> t = ConeTableFor(normals);
  return t ? DecomposeWith(d, *t, axis) : DecomposeNearest(d, normals, axis);
}

TreeFacts MakeTreeFacts(const Bvh& tree, const char* name) {
  if (!tree.triangles()) {
    throw InputError(std::string(name) + ": a Bvh of points; collision needs a Bvh of triangles");
  }
  TreeFacts f;
  f.kind = tree.volume().kind;
  f.slabs = f.kind == BvhVolume::Kind::kAabb || f.kind == BvhVolume::Kind::kKdop;
  double mag = 0;
  bool finite = true;
  if (f.slabs) {
    const std::vector<Vec3>& n = tree.slab_normals();
    for (int c = 0; c < 3; ++c) {
      Vec3 axis(0, 0, 0);
      axis[c] = 1.0;
      const auto it = std::find(n.begin(), n.end(), axis);
      if (it == n.end()) {
        throw InputError(std::string(name) + ": a custom k-DOP tree needs +x, +y and +z among its normals");
      }
      f.axis[c] = static_cast<int>(it - n.begin());
    }
    // Child boxes lie in the root's (min/max over fewer vertices, rounded
    // outward monotonically), so the root bounds every node's box.
    const size_t k = tree.slab_count();
    for (int c = 0; c < 3; ++c) {
      const double lo = tree.slab_lo()[f.axis[c]], hi = tree.slab_hi()[f.axis[c]];
      finite = finite && std::isfinite(lo) && std::isfinite(hi);
      mag = std::max({mag, std::fabs(lo), std::fabs(hi)});
    }
    (void)k;
  } else {
    // Spheres and OBBs do not nest, and scanning every node was most of a
    // first-hit query (3.3 ms for hand's OBB tree): the bound comes from the
    // root, and the getters mark any node above it, which is then never
    // pruned against (node_tests.h, Bounded).
    double m = 0;
    if (f.kind == BvhVolume::Kind::kSphere && !tree.spheres().empty()) m = VolumeMagnitude(tree.spheres()[0]);
    if (f.kind == BvhVolume::Kind::kObb && !tree.obbs().empty()) m = VolumeMagnitude(tree.obbs()[0]);
    finite = std::isfinite(m);
    mag = 4.0 * m;
  }
  f.magnitude = mag;
  f.finite = finite;
  return f;
}

CollideFrame MakeCollideFrame(const Bvh& a, const Bvh& b, const RigidMotion* b_to_a) {
  CollideFrame f;
  f.fa = MakeTreeFacts(a, "a");
  f.fb = MakeTreeFacts(b, "b");
  if (b_to_a != nullptr) f.motion = *b_to_a, f.moved = true;
  const RigidMotion& m = f.motion;
  f.permutation = IsSignedPermutation(m);

  // How far R is from orthonormal: the node tests use R^T as R's inverse.
  double w = 0;
  if (!f.permutation) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const double dot = m.r[0][i] * m.r[0][j] + m.r[1][i] * m.r[1][j] + m.r[2][i] * m.r[2][j];
        w = std::max(w, std::fabs(dot - (i == j ? 1.0 : 0.0)));
      }
    }
    w += 0x1p-48;  // the rounding of the check itself
  }
  const double t_mag = MaxAbs(Vec3(m.t[0], m.t[1], m.t[2]));
  const double s = f.fa.magnitude + 2.0 * f.fb.magnitude + t_mag;
  f.prune = f.fa.finite && f.fb.finite && std::isfinite(w) && std::isfinite(s) && s < 0x1p1000;
  f.tau = 4.0 * s * (0x1p-36 + 16.0 * w) + 0x1p-1000;

  const Vec3 t(m.t[0], m.t[1], m.t[2]);
  if (f.fa.slabs) {
    const std::vector<Vec3>& na = a.slab_normals();
    f.a_dir_in_b.resize(na.size());
    f.a_dir_t.resize(na.size());
    f.a_match.assign(na.size(), -1);
    for (size_t j = 0; j < na.size(); ++j) {
      f.a_dir_in_b[j] = TransposeApply(m, na[j]);
      f.a_dir_t[j] = Dot(na[j], t);
    }
    if (f.fb.slabs && f.permutation) {
      // Entries 0 and +-1 make R^T n exact: the matching b slab bounds b
      // along n_j without any box in between.
      const std::vector<Vec3>& nb = b.slab_normals();
      for (size_t j = 0; j < na.size(); ++j) {
        const auto it = std::find(nb.begin(), nb.end(), f.a_dir_in_b[j]);
        if (it != nb.end()) f.a_match[j] = static_cast<int>(it - nb.begin());
      }
    }
  }
  if (f.fb.slabs) {
    const std::vector<Vec3>& nb = b.slab_normals();
    f.b_dir_in_a.resize(nb.size());
    f.b_dir_t.resize(nb.size());
    f.b_matched.assign(nb.size(), 0);
    for (size_t i = 0; i < nb.size(); ++i) {
      f.b_dir_in_a[i] = RotateOnly(m, nb[i]);
      f.b_dir_t[i] = Dot(f.b_dir_in_a[i], t);
    }
    for (int i : f.a_match) {
      if (i >= 0) f.b_matched[i] = 1;
    }
  }
  if (f.fa.slabs && f.fb.slabs) {
    // Only the unmatched directions need a cone (Decompose is most of a
    // first-hit query's setup: 56 small solves a direction).
    // The tables only where some direction is unmatched (not for a translation).
    const bool cones = std::count(f.a_match.begin(), f.a_match.end(), -1) > 0 ||
                       std::count(f.b_matched.begin(), f.b_matched.end(), 0) > 0;
    const std::shared_ptr<const ConeTable> ta = cones ? ConeTableFor(a.slab_normals()) : nullptr;
    const std::shared_ptr<const ConeTable> tb =
        !cones || b.slab_normals() == a.slab_normals() ? ta : ConeTableFor(b.slab_normals());
    f.a_dir_cone.reserve(f.a_dir_in_b.size()), f.b_dir_cone.reserve(f.b_dir_in_a.size());
    auto cone = [](const Vec3& d, const ConeTable* t, const std::vector<Vec3>& n, const int axis[3]) {
      return t ? DecomposeWith(d, *t, axis) : DecomposeNearest(d, n, axis);
    };
    for (size_t j = 0; j < f.a_dir_in_b.size(); ++j) {
      f.a_dir_cone.push_back(f.a_match[j] >= 0 ? Cone{} : cone(f.a_dir_in_b[j], tb.get(), b.slab_normals(), f.fb.axis));
    }
    for (size_t i = 0; i < f.b_dir_in_a.size(); ++i) {
      f.b_dir_cone.push_back(f.b_matched[i] ? Cone{} : cone(f.b_dir_in_a[i], ta.get(), a.slab_normals(), f.fa.axis));
    }
    MakeSlabPlan(f, a.slab_count(), b.slab_count());
  }
  return f;
}

}  // namespace bvkit::internal
