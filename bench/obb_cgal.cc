// obb_cgal: bvkit's minimal box against CGAL's oriented_bounding_box (Chang,
// Gorissen and Melchior's evolutionary search on the convex hull, CGAL's
// Optimal_bounding_box package) on the shared meshes, float64, one thread,
// interleaved in one process (docs/obb.md, "The minimal box"). Each round
// times one call of each on every mesh, in CPU seconds of the process; the
// table gives the medians and the median of the per-round ratios. Both boxes
// are measured the same way: the points' extents along the returned axes
// (for CGAL the rows of its rotation), multiplied in double. CGAL's search
// is randomised: round r seeds it with r, so the volume column is the median
// over the rounds and the range says how much it moves.
//
//   build/cpp/bench/obb_cgal [rounds=5]
//
// Built only where CMake finds CGAL and Eigen (Debian libcgal-dev,
// libeigen3-dev: `make peers`); bvkit itself never depends on CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include "bvkit/bvkit.h"
#include "testing/meshes.h"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// The volume of the points' box along three directions (rows of a[3][3]):
/// the extents' product over |det a|, the box's volume also for rows that
/// are unit and orthogonal only up to rounding (docs/obb.md, "The minimal box").
double BoxVolume(const std::vector<double>& xyz, const double a[3][3]) {
  double volume = 1.0;
  for (int i = 0; i < 3; ++i) {
    double lo = 0, hi = 0;
    for (size_t k = 0; k < xyz.size() / 3; ++k) {
      const double t = a[i][0] * xyz[3 * k] + a[i][1] * xyz[3 * k + 1] + a[i][2] * xyz[3 * k + 2];
      lo = k == 0 ? t : std::min(lo, t), hi = k == 0 ? t : std::max(hi, t);
    }
    volume *= hi - lo;
  }
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  return volume / std::fabs(det);
}

int Run(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  bvkit::Options opt;
  opt.threads = 1;
  std::printf("obb_cgal: %d rounds, float64, one thread; CPU seconds (medians), volumes along each box's axes\n\n",
              rounds);
  std::printf(
      "| mesh | n | minimal s | CGAL s | CGAL / minimal time | CGAL / minimal volume (median) "
      "| (min, max over the rounds) |\n|---|---|---|---|---|---|---|\n");
  for (const std::string& name : bvkit::testing::MeshNames()) {
    const std::vector<double>& xyz = bvkit::testing::LoadMesh(name).xyz64;
    const size_t n = xyz.size() / 3;
    std::vector<K::Point_3> points(n);
    for (size_t k = 0; k < n; ++k) points[k] = K::Point_3(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
    const bvkit::PointsView view = bvkit::PointsView::Interleaved(xyz.data(), n);
    std::vector<double> t_ours, t_cgal, time_ratio, volume_ratio;
    double ours_volume = 0;
    for (int r = 0; r < rounds; ++r) {
      double c0 = CpuSeconds();
      const bvkit::Obb box = bvkit::ComputeObb(view, bvkit::ObbMethod::kMinimal, opt);
      t_ours.push_back(CpuSeconds() - c0);
      double a[3][3];
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) a[i][j] = box.axes[i][j];
      }
      ours_volume = BoxVolume(xyz, a);

      K::Aff_transformation_3 rotation;
      c0 = CpuSeconds();
      CGAL::oriented_bounding_box(points, rotation, CGAL::parameters::random_seed(static_cast<unsigned>(r)));
      t_cgal.push_back(CpuSeconds() - c0);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) a[i][j] = CGAL::to_double(rotation.m(i, j));
      }
      volume_ratio.push_back(BoxVolume(xyz, a) / ours_volume);
      time_ratio.push_back(t_cgal.back() / t_ours.back());
    }
    std::printf("| %s | %zu | %.3f | %.3f | %.1f | %.8f | (%.8f, %.8f) |\n", name.c_str(), n, Median(t_ours),
                Median(t_cgal), Median(time_ratio), Median(volume_ratio),
                *std::min_element(volume_ratio.begin(), volume_ratio.end()),
                *std::max_element(volume_ratio.begin(), volume_ratio.end()));
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "obb_cgal: %s\n", error.what());
    return 1;
  }
}
