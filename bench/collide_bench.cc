// Mesh-mesh collision times per volume type (docs/collide.md, "Speed"):
// a shared mesh against a copy of itself shifted by 10% of its largest
// extent along x, all pairs, median of 5 single calls (thread CPU time on one
// thread; wall time for the 2-thread column). Three ways to give the copy:
//   shifted  - b's tree built on the shifted vertices, no motion;
//   translate - b's tree on the original vertices, motion (I, shift);
//   rotate   - b's tree on the vertices rotated by R^T (a random rotation),
//              motion (R, shift): the same configuration up to rounding,
//              so the ratio to "translate" is what a rotation costs.
// Usage: collide_bench [mesh ...] [volume ...]  (default: hand, every volume; BVKIT_MESHES finds the meshes)
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bvkit/bvh.h"
#include "bvkit/collide.h"
#include "testing/bvh_meshes.h"
#include "testing/point_sets.h"

namespace {

using bvkit::Bvh;
using bvkit::CollideStats;
using bvkit::PointsView;
using bvkit::RigidMotion;

double ThreadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Rotated first-hit calls per timed sample (one call is microseconds).
constexpr int kFirstBatch = 20;

struct Timing {
  double median, lo, hi;
};

template <typename F>
Timing Time(int reps, bool wall, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const double a = wall ? WallSeconds() : ThreadSeconds();
    f();
    t.push_back((wall ? WallSeconds() : ThreadSeconds()) - a);
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.front(), t.back()};
}

RigidMotion RandomRotation(uint64_t seed, const double shift[3]) {
  bvkit::testing::Rng rng(seed);
  const std::array<double, 9> r = bvkit::testing::RandomRotation(rng);
  return RigidMotion::FromRt(r.data(), shift);
}

void RunMesh(const std::string& name, const std::vector<std::string>& volumes) {
  const bvkit::testing::TriangleMesh& mesh = bvkit::testing::LoadTriangleMesh(name);
  const size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < nv; ++i) {
    for (int c = 0; c < 3; ++c)
      lo[c] = std::min(lo[c], mesh.xyz[3 * i + c]), hi[c] = std::max(hi[c], mesh.xyz[3 * i + c]);
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double shift[3] = {0.1 * extent, 0, 0};
  std::vector<double> shifted = mesh.xyz, rotated(mesh.xyz.size());
  for (size_t i = 0; i < nv; ++i) shifted[3 * i] += shift[0];
  const RigidMotion rot = RandomRotation(2026, shift);
  const double ident[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const RigidMotion translate = RigidMotion::FromRt(ident, shift);
  // The rotation about the mesh's box center, then the shift (t = c + shift - R c).
  double about[3];
  for (int r = 0; r < 3; ++r) {
    const double c = 0.5 * (lo[r] + hi[r]);
    about[r] = c + shift[r] -
               (rot.r[r][0] * 0.5 * (lo[0] + hi[0]) + rot.r[r][1] * 0.5 * (lo[1] + hi[1]) +
                rot.r[r][2] * 0.5 * (lo[2] + hi[2]));
  }
  const double rot_r[9] = {rot.r[0][0], rot.r[0][1], rot.r[0][2], rot.r[1][0], rot.r[1][1],
                           rot.r[1][2], rot.r[2][0], rot.r[2][1], rot.r[2][2]};
  RigidMotion centered = RigidMotion::FromRt(rot_r, about);
  if (const char* given = std::getenv("COLLIDE_FIRST_MOTION")) {
    // R row-major and t (12 numbers): e.g. bvkit bench --collide's rotation, which numpy draws.
    double v[12];
    const char* p = given;
    for (double& x : v) {
      char* end = nullptr;
      x = std::strtod(p, &end);
      p = end;
    }
    centered = RigidMotion::FromRt(v, v + 9);
  }
  for (size_t i = 0; i < nv; ++i) {  // R^T v: the motion R brings it back
    for (int r = 0; r < 3; ++r) {
      rotated[3 * i + r] =
          rot.r[0][r] * mesh.xyz[3 * i] + rot.r[1][r] * mesh.xyz[3 * i + 1] + rot.r[2][r] * mesh.xyz[3 * i + 2];
    }
  }
  const PointsView va = PointsView::Interleaved(mesh.xyz.data(), nv);
  const PointsView vs = PointsView::Interleaved(shifted.data(), nv);
  const PointsView vr = PointsView::Interleaved(rotated.data(), nv);
  std::printf("\n%s: %zu triangles, shift %.4g along x\n", name.c_str(), nf, shift[0]);
  std::printf("%-14s %-9s %9s %17s %7s %10s %9s %9s\n", "volume", "case", "ms", "(min-max)", "pairs", "nodes", "leaves",
              "tri");
  for (const std::string& bv_name : volumes) {
    const char* bv = bv_name.c_str();
    bvkit::BvhOptions o;
    o.volume = bvkit::BvhVolume::Parse(bv);
    const Bvh ta = Bvh::BuildTriangles(va, mesh.faces.data(), nf, o);
    const Bvh ts = Bvh::BuildTriangles(vs, mesh.faces.data(), nf, o);
    const Bvh tr = Bvh::BuildTriangles(vr, mesh.faces.data(), nf, o);
    bvkit::Options one;
    one.threads = 1;
    struct Case {
      const char* label;
      const Bvh* tree;
      PointsView v;
      const RigidMotion* m;
    } cases[] = {{"shifted", &ts, vs, nullptr}, {"translate", &ta, va, &translate}, {"rotate", &tr, vr, &rot}};
    for (const Case& c : cases) {
      CollideStats st;
      size_t pairs = 0;
      const Timing t = Time(5, false, [&] { pairs = bvkit::Collide(ta, va, *c.tree, c.v, c.m, one, &st).size(); });
      std::printf("%-14s %-9s %9.3f %8.3f-%-8.3f %7zu %10llu %9llu %9llu\n", bv, c.label, 1e3 * t.median, 1e3 * t.lo,
                  1e3 * t.hi, pairs, (unsigned long long)st.node_tests, (unsigned long long)st.leaf_pairs,
                  (unsigned long long)st.triangle_tests);
    }
    if (const char* profile = std::getenv("COLLIDE_PROFILE")) {
      // Repeat one case for a profiler: COLLIDE_PROFILE_CASE names it (default translate; "first" is CollideAny).
      const char* which = std::getenv("COLLIDE_PROFILE_CASE");
      const std::string w = which ? which : "translate";
      for (int r = 0; r < std::atoi(profile); ++r) {
        if (w == "first") {
          bvkit::CollideAny(ta, va, ts, vs, nullptr, one);
        } else if (w == "first-rot") {
          bvkit::CollideAny(ta, va, ta, va, &centered, one);
        } else {
          for (const Case& c : cases) {
            if (w == c.label) bvkit::Collide(ta, va, *c.tree, c.v, c.m, one);
          }
        }
      }
    }
    CollideStats first_stats, rot_stats;
    const Timing first = Time(5, false, [&] { bvkit::CollideAny(ta, va, ts, vs, nullptr, one, &first_stats); });
    // bvkit bench --collide's rotated first hit: one tree, b turned about its center and shifted.
    const Timing first_rot = Time(5, false, [&] {
      for (int r = 0; r < kFirstBatch; ++r) bvkit::CollideAny(ta, va, ta, va, &centered, one, &rot_stats);
    });
    bvkit::Options two;
    two.threads = 2;
    // One and two threads alternating, 21 calls each, so that the neighbours' load falls on both alike.
    std::vector<double> wall1, wall2;
    for (int i = 0; i < 21; ++i) {
      wall1.push_back(Time(1, true, [&] { bvkit::Collide(ta, va, ts, vs, nullptr, one); }).median);
      wall2.push_back(Time(1, true, [&] { bvkit::Collide(ta, va, ts, vs, nullptr, two); }).median);
    }
    std::sort(wall1.begin(), wall1.end()), std::sort(wall2.begin(), wall2.end());
    const Timing w1{wall1[10], wall1.front(), wall1.back()}, w2{wall2[10], wall2.front(), wall2.back()};
    std::printf(
        "%-14s first hit %.4f ms (%.4f-%.4f, %llu node tests, %llu triangle tests); wall 1 thread %.3f ms, "
        "2 threads %.3f ms (%.2fx)\n",
        bv, 1e3 * first.median, 1e3 * first.lo, 1e3 * first.hi, (unsigned long long)first_stats.node_tests,
        (unsigned long long)first_stats.triangle_tests, 1e3 * w1.median, 1e3 * w2.median, w1.median / w2.median);
    std::printf("%-14s rotated first hit %.4f ms (%.4f-%.4f, %llu node tests, %llu triangle tests)\n", bv,
                1e3 * first_rot.median / kFirstBatch, 1e3 * first_rot.lo / kFirstBatch,
                1e3 * first_rot.hi / kFirstBatch, (unsigned long long)rot_stats.node_tests,
                (unsigned long long)rot_stats.triangle_tests);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names, volumes;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool volume =
        arg == "aabb" || arg.rfind("kdop", 0) == 0 || arg.rfind("sphere", 0) == 0 || arg.rfind("obb", 0) == 0;
    (volume ? volumes : names).push_back(arg);
  }
  if (names.empty()) names.push_back("hand");
  if (volumes.empty()) volumes = {"aabb", "kdop14", "kdop18", "kdop26", "sphere:epos26", "obb:dito26"};
  for (const std::string& n : names) RunMesh(n, volumes);
  return 0;
}
