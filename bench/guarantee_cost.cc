// guarantee_cost: what the containment guarantee costs, per algorithm, on the
// shared meshes (docs/guarantees.md, "Cost of the guarantee").
//
// Method. The AABB needs no rounding at all (min/max are exact): cost 0 by
// construction. A k-DOP's guarantee is the a-priori error bound applied once
// per call in the finishing step (O(k), after the O(n k) pass). So the
// guaranteed time is the public ComputeKdop, and the unguaranteed time is the
// same call minus (finish with the bound - finish without it), where "finish
// without" is the same conversion (u.o + f / s) with no slack, timed here
// alongside. Each time is the median of `reps` runs, all in one process on
// the same warm data.
//
// EPOS spheres: the guarantee lives in the growth pass (the filter threshold
// shrunk by 2^-48 and the rigorous update GrowToContain on each point that
// passes it). The bench runs that pass over the mesh in double from the same
// initial sphere twice, once as bvkit does it (GrowthPass) and once with a
// plain r^2 threshold and the textbook Ritter update; both do the same
// per-point work otherwise, so their difference is the guarantee's cost, and
// the unguaranteed time is the public call minus it. The exact sphere's
// radius is the maximum of proven distances that its last pass computes
// anyway: nothing to separate.
//
//   build/cpp/bench/guarantee_cost [reps=51] [target=""] [threads=1]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "base/kdop_raw.h"
#include "base/sphere_growth.h"
#include "bvkit/bvkit.h"
#include "core/algorithms.h"
#include "core/engine.h"
#include "testing/meshes.h"
#include "timing.h"

namespace {

using bvkit::bench::MedianSeconds;

/// The finishing step without the outward rounding: what an unguaranteed
/// k-DOP would store.
void UnroundedFinish(const bvkit::internal::KdopRaw& raw, const bvkit::NormalSet& normals, double* lo, double* hi) {
  for (size_t d = 0; d < normals.size(); ++d) {
    const bvkit::Vec3& u = normals.unit()[d];
    const double s = normals.eval_length()[d];
    const double o = u.x * raw.origin.x + u.y * raw.origin.y + u.z * raw.origin.z;
    lo[d] = o + raw.min[d] / s;
    hi[d] = o + raw.max[d] / s;
  }
}

/// The points of the growth pass (sphere_growth.h's GrowthPass, over an
/// array) that do not clear its threshold, in order: the ones that reach the
/// rigorous update.
std::vector<bvkit::Vec3> Violators(const std::vector<bvkit::Vec3>& pts, bvkit::Vec3 c, double r) {
  std::vector<bvkit::Vec3> out;
  double inside2 = bvkit::internal::CertainlyInsideSquared(r);
  for (const bvkit::Vec3& p : pts) {
    const bvkit::Vec3 d = p - c;
    if (d.x * d.x + d.y * d.y + d.z * d.z <= inside2) continue;
    out.push_back(p);
    if (bvkit::internal::GrowToContain(c, r, p)) inside2 = bvkit::internal::CertainlyInsideSquared(r);
  }
  return out;
}

/// The textbook Ritter update with no outward rounding: what an unguaranteed
/// EPOS would run on each violator.
void PlainUpdate(bvkit::Vec3& c, double& r, const bvkit::Vec3& p) {
  const bvkit::Vec3 d = p - c;
  const double d2 = d.x * d.x + d.y * d.y + d.z * d.z;
  if (d2 <= r * r) return;
  const double dist = std::sqrt(d2), grown = 0.5 * (r + dist);
  c = c + d * ((grown - r) / dist);
  r = grown;
}

volatile double g_sink;

void SphereRows(const std::string& name, const bvkit::PointsView& view, const bvkit::Options& options, int reps) {
  using bvkit::SphereMethod;
  const bvkit::internal::Exec exec = bvkit::internal::Prepare(view, options);
  std::vector<bvkit::Vec3> pts(view.size());
  for (size_t k = 0; k < pts.size(); ++k) pts[k] = bvkit::internal::PointAt(view, k);
  for (SphereMethod m : {SphereMethod::kEpos6, SphereMethod::kEpos14, SphereMethod::kEpos26}) {
    const int k = m == SphereMethod::kEpos6 ? 6 : m == SphereMethod::kEpos14 ? 14 : 26;
    const double api = MedianSeconds(reps, [&] { g_sink = bvkit::ComputeSphere(view, m, options).radius; });
    const bvkit::internal::KdopRaw raw = bvkit::internal::KdopPass(view, bvkit::NormalSet::Fixed(k), true, exec);
    const bvkit::Sphere initial = bvkit::internal::EposInitialSphere(view, raw);
    // Replay the violators through each update, 1000 times per sample (a
    // pass has tens of them, a few ns each).
    const std::vector<bvkit::Vec3> violators = Violators(pts, initial.center, initial.radius);
    auto replay = [&](auto update) {
      return MedianSeconds(reps,
                           [&] {
                             for (int i = 0; i < 1000; ++i) {
                               bvkit::Vec3 c = initial.center;
                               double r = initial.radius;
                               for (const bvkit::Vec3& p : violators) update(c, r, p);
                               g_sink = r;
                             }
                           }) /
             1000;
    };
    const double rigorous =
        replay([](bvkit::Vec3& c, double& r, const bvkit::Vec3& p) { bvkit::internal::GrowToContain(c, r, p); });
    const double plain = replay(PlainUpdate);
    const double unguaranteed = api - std::max(0.0, rigorous - plain);
    std::printf("%-9s %-6s %9.1f %11.3f %11.3f %9.4f %5zu\n", name.c_str(), bvkit::SphereMethodName(m), api * 1e6,
                rigorous * 1e6, plain * 1e6, api / unguaranteed, violators.size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 51;
  bvkit::Options options;
  options.target = argc > 2 ? argv[2] : "";
  options.threads = argc > 3 ? std::atoi(argv[3]) : 1;
  if (!bvkit::testing::MeshesDirExists()) {
    std::fprintf(stderr, "meshes not found in %s (set BVKIT_MESHES)\n", bvkit::testing::MeshesDir().c_str());
    return 1;
  }
  std::printf("target %s, threads %d, median of %d\n", options.target.empty() ? "(best)" : options.target.c_str(),
              options.threads, reps);
  std::printf("%-9s %-6s %9s %11s %11s %9s\n", "mesh", "kdop", "api_us", "finish_us", "unround_us", "ratio");
  for (const std::string& name : bvkit::testing::MeshNames()) {
    const bvkit::testing::Mesh& mesh = bvkit::testing::LoadMesh(name);
    const bvkit::PointsView view = bvkit::PointsView::Interleaved(mesh.xyz32.data(), mesh.size());
    for (int k : {14, 18, 26, 98}) {
      const bvkit::NormalSet set = bvkit::NormalSet::Fixed(k);
      const double api = MedianSeconds(reps, [&] { g_sink = bvkit::ComputeKdop(view, set, options).hi[0]; });
      const bvkit::internal::Exec exec = bvkit::internal::Prepare(view, options);
      const bvkit::internal::KdopRaw raw = bvkit::internal::KdopPass(view, set, false, exec);
      std::vector<double> lo(set.size()), hi(set.size());
      // The finish is a few hundred ns: time 1000 of them per sample.
      const double fin = MedianSeconds(reps,
                                       [&] {
                                         for (int i = 0; i < 1000; ++i) {
                                           bvkit::internal::FinishKdopInto(raw, set, view.type, lo.data(), hi.data());
                                           g_sink = hi[0];
                                         }
                                       }) /
                         1000;
      const double plain = MedianSeconds(reps,
                                         [&] {
                                           for (int i = 0; i < 1000; ++i) {
                                             UnroundedFinish(raw, set, lo.data(), hi.data());
                                             g_sink = hi[0];
                                           }
                                         }) /
                           1000;
      const double unguaranteed = api - std::max(0.0, fin - plain);
      std::printf("%-9s %-6d %9.1f %11.3f %11.3f %9.4f\n", name.c_str(), k, api * 1e6, fin * 1e6, plain * 1e6,
                  api / unguaranteed);
    }
  }
  std::printf("\n%-9s %-6s %9s %11s %11s %9s %5s\n", "mesh", "sphere", "api_us", "update_us", "plain_us", "ratio",
              "viol");
  for (const std::string& name : bvkit::testing::MeshNames()) {
    const bvkit::testing::Mesh& mesh = bvkit::testing::LoadMesh(name);
    SphereRows(name, bvkit::PointsView::Interleaved(mesh.xyz32.data(), mesh.size()), options, reps);
  }
  return 0;
}
