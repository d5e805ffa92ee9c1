// BVH build and refit times (docs/bvh.md): every volume type and both
// splits on the shared meshes and a perturbed icosphere of 1.3M triangles,
// on one thread and on two; medians of --reps runs. Prints a Markdown table
// (or CSV with --csv) that bench/bvh_tables.py places into docs/bvh.md.
//
//   bvh_build [--reps N] [--meshes frog,hand,...|none] [--bv aabb,kdop26,...]
//             [--splits sah,median] [--threads 1,2] [--no-ico] [--csv]
//   bvh_build --obb-quality [--meshes ...]: the OBB trees' summed node volumes
//             against ComputeObb of every node's vertices (the same topology),
//             which is what the small nodes' cheap frames cost in fit.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bvkit/bvkit.h"
#include "testing/bvh_meshes.h"
#include "testing/meshes.h"
#include "timing.h"

namespace {

using bvkit::bench::MedianSeconds;

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

/// CPU seconds of the whole process (all threads): on a shared VM the
/// one-thread figure that the neighbours' load does not inflate.
double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Input {
  std::string name;
  bvkit::testing::TriangleMesh mesh;
};

}  // namespace

int main(int argc, char** argv) {
  int reps = 5;
  std::vector<std::string> meshes = bvkit::testing::MeshNames();
  std::vector<std::string> volumes = {"aabb",         "kdop6",         "kdop14",       "kdop18",
                                      "kdop26",       "sphere:ritter", "sphere:epos6", "sphere:epos26",
                                      "sphere:exact", "obb:dito26",    "obb:dito14",   "obb:pca"};
  std::vector<std::string> splits = {"median", "sah"};
  std::vector<int> threads = {1, 2};
  bool ico = true, csv = false, obb_quality = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--reps") reps = std::atoi(next().c_str());
    else if (a == "--meshes") {
      const std::string m = next();
      meshes = m == "none" ? std::vector<std::string>{} : SplitList(m);
    } else if (a == "--bv") volumes = SplitList(next());
    else if (a == "--splits") splits = SplitList(next());
    else if (a == "--threads") {
      threads.clear();
      for (auto& t : SplitList(next())) threads.push_back(std::atoi(t.c_str()));
    } else if (a == "--no-ico") ico = false;
    else if (a == "--csv") csv = true;
    else if (a == "--obb-quality") obb_quality = true;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<Input> inputs;
  for (const std::string& m : meshes) inputs.push_back({m, bvkit::testing::LoadTriangleMesh(m)});
  if (ico) inputs.push_back({"icosphere_1.3M", bvkit::testing::Icosphere(8, 0.02, 1)});

  if (obb_quality) {
    std::printf("mesh,triangles,bv,split,nodes,volume_ratio_all,volume_ratio_leaves\n");
    for (Input& in : inputs) {
      const bvkit::testing::TriangleMesh& mesh = in.mesh;
      const bvkit::PointsView v = bvkit::PointsView::Interleaved(mesh.xyz.data(), mesh.vertex_count());
      for (const std::string& bv : {"obb:dito26", "obb:pca"}) {
        bvkit::BvhOptions o;
        o.volume = bvkit::BvhVolume::Parse(bv);
        o.split = bvkit::BvhSplit::kMedian;
        const bvkit::Bvh tree = bvkit::Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), o);
        double tree_all = 0, ref_all = 0, tree_leaves = 0, ref_leaves = 0;
        std::vector<uint32_t> list;
        std::vector<char> seen(mesh.vertex_count(), 0);
        for (size_t i = 0; i < tree.nodes().size(); ++i) {
          const bvkit::BvhNode& n = tree.nodes()[i];
          list.clear();
          for (size_t k = 3 * size_t(n.first); k < 3 * size_t(n.first + n.count); ++k) {
            const uint32_t c = tree.faces()[k];
            if (!seen[c]) seen[c] = 1, list.push_back(c);
          }
          for (uint32_t c : list) seen[c] = 0;
          const double ref = bvkit::ComputeObb(v.WithIndices(list.data(), list.size()), o.volume.obb).Volume();
          const double got = tree.obbs()[i].Volume();
          tree_all += got, ref_all += ref;
          if (n.leaf()) tree_leaves += got, ref_leaves += ref;
        }
        std::printf("%s,%zu,%s,median,%zu,%.4f,%.4f\n", in.name.c_str(), mesh.face_count(), bv.c_str(),
                    tree.nodes().size(), tree_all / ref_all, tree_leaves / ref_leaves);
        std::fflush(stdout);
      }
    }
    return 0;
  }
  if (csv) {
    std::printf(
        "mesh,triangles,bv,split,threads,build_ms,build_cpu_ms,refit_ms,refit_cpu_ms,bytes_per_triangle,bytes_per_"
        "triangle_without_faces,nodes,sah_cost\n");
  } else {
    std::printf(
        "| mesh | triangles | bv | split | threads | build ms | build CPU ms | refit ms | refit CPU ms | bytes/tri | "
        "without faces | nodes | SAH cost |\n");
    std::printf("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  }
  for (Input& in : inputs) {
    bvkit::testing::TriangleMesh& mesh = in.mesh;
    if (mesh.xyz32.empty()) mesh.xyz32.assign(mesh.xyz.begin(), mesh.xyz.end()), mesh.float32 = true;
    const bvkit::PointsView v = mesh.float32 ? bvkit::PointsView::Interleaved(mesh.xyz32.data(), mesh.vertex_count())
                                             : bvkit::PointsView::Interleaved(mesh.xyz.data(), mesh.vertex_count());
    // A deformation for the refit: every vertex moved by a small fixed offset pattern.
    std::vector<float> moved32(mesh.xyz32.size());
    std::vector<double> moved64(mesh.xyz.size());
    for (size_t i = 0; i < moved64.size(); ++i) {
      moved64[i] = mesh.xyz[i] * 1.01 + 1e-3 * double(i % 7);
      moved32[i] = static_cast<float>(moved64[i]);
    }
    const bvkit::PointsView moved = mesh.float32 ? bvkit::PointsView::Interleaved(moved32.data(), mesh.vertex_count())
                                                 : bvkit::PointsView::Interleaved(moved64.data(), mesh.vertex_count());
    for (const std::string& bv : volumes) {
      const bool slow = bv.rfind("sphere", 0) == 0 || bv.rfind("obb", 0) == 0;
      const int r = slow && mesh.face_count() > 50000 ? 1 : reps;
      for (const std::string& split : splits) {
        for (int t : threads) {
          bvkit::BvhOptions o;
          o.volume = bvkit::BvhVolume::Parse(bv);
          o.split = bvkit::ParseBvhSplit(split);
          o.options.threads = t;
          bvkit::Bvh tree;
          std::vector<double> cpu;
          const double build = MedianSeconds(r, [&] {
            tree = bvkit::Bvh();  // the previous tree freed before the clock starts, as Python's loop does
            const double c0 = CpuSeconds();
            tree = bvkit::Bvh::BuildTriangles(v, mesh.faces.data(), mesh.face_count(), o);
            cpu.push_back(CpuSeconds() - c0);
          });
          const double build_cpu = bvkit::bench::Median(cpu);
          bvkit::Bvh refit_tree = tree;
          refit_tree.Refit(moved, bvkit::Options{"", t});  // the first refit allocates its workspace
          std::vector<double> refit_cpu;
          const double refit = MedianSeconds(r, [&] {
            const double c0 = CpuSeconds();
            refit_tree.Refit(moved, bvkit::Options{"", t});
            refit_cpu.push_back(CpuSeconds() - c0);
          });
          const double refit_cpu_median = bvkit::bench::Median(refit_cpu);
          const double bytes = double(tree.TreeBytes()) / double(mesh.face_count());
          const double bare = double(tree.TreeBytes() - 4 * tree.faces().size()) / double(mesh.face_count());
          const double sah = tree.slab_count() > 0 ? tree.SahCost() : 0.0;
          if (csv) {
            std::printf("%s,%zu,%s,%s,%d,%.3f,%.3f,%.3f,%.3f,%.1f,%.1f,%zu,%.2f\n", in.name.c_str(), mesh.face_count(),
                        bv.c_str(), split.c_str(), t, build * 1e3, build_cpu * 1e3, refit * 1e3, refit_cpu_median * 1e3,
                        bytes, bare, tree.nodes().size(), sah);
          } else {
            std::printf("| %s | %zu | %s | %s | %d | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f | %zu | %.2f |\n",
                        in.name.c_str(), mesh.face_count(), bv.c_str(), split.c_str(), t, build * 1e3, build_cpu * 1e3,
                        refit * 1e3, refit_cpu_median * 1e3, bytes, bare, tree.nodes().size(), sah);
          }
          std::fflush(stdout);
        }
      }
    }
  }
  return 0;
}
