// bvkit's BVH build beside a C++ peer's, in one process, interleaved
// (docs/bvh.md, "Measurements"). Compiled once per peer that CMake finds
// (bench/CMakeLists.txt): BVKIT_PEER_EMBREE (Embree 3's rtcBuildBVH, binned
// SAH, RTC_BUILD_QUALITY_MEDIUM, one thread), BVKIT_PEER_FCL (FCL 0.7) or
// BVKIT_PEER_COAL (Coal 3, from its PyPI wheel). One peer a binary: FCL and
// Coal link different octomap versions, which must not meet in one process.
//
//   bvh_peers_{embree,fcl,coal} [--reps 5] [--meshes frog,hand,...|none] [--no-ico]
//
// Prints CSV: one row per mesh and tree, medians of --reps runs of process
// CPU time (and wall time), the spread (max - min) / median of the CPU times,
// bytes per triangle and the SAH cost where the tree has boxes. Every round
// runs every tree once, so the peer and bvkit see the same machine state.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bvkit/bvkit.h"
#include "testing/bvh_meshes.h"
#include "testing/meshes.h"

#if defined(BVKIT_PEER_EMBREE)
#include <embree3/rtcore.h>
#include <embree3/rtcore_builder.h>
#define PEER_NAME "embree"
#elif defined(BVKIT_PEER_FCL)
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/AABB.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/math/bv/kDOP.h>
#include <fcl/math/bv/utility.h>  // fit(), which BVH_model-inl.h calls
#define PEER_NAME "fcl"
#elif defined(BVKIT_PEER_COAL)
#include <coal/BV/AABB.h>
#include <coal/BV/OBB.h>
#include <coal/BV/OBBRSS.h>
#include <coal/BV/kDOP.h>
#include <coal/BVH/BVH_model.h>
#define PEER_NAME "coal"
#else
#error "define one of BVKIT_PEER_EMBREE, BVKIT_PEER_FCL, BVKIT_PEER_COAL"
#endif

namespace {

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
double Spread(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
  return (*mx - *mn) / Median(v);
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

/// One tree of one system: what to time and what to report of it.
struct Entry {
  std::string system, tree, split;
  std::function<void()> build, refit;  ///< refit may be empty
  std::function<double()> bytes, sah;  ///< after a build; may be empty
  std::vector<double> build_cpu, build_wall, refit_cpu, refit_wall;
};

void Timed(const std::function<void()>& f, std::vector<double>& cpu, std::vector<double>& wall) {
  const double c = CpuSeconds(), w = WallSeconds();
  f();
  cpu.push_back(CpuSeconds() - c);
  wall.push_back(WallSeconds() - w);
}

struct Mesh {
  std::string name;
  bvkit::testing::TriangleMesh m;
  std::vector<float> xyz32, moved32;  ///< the stored vertices and a deformation of them
  bvkit::PointsView view() const { return bvkit::PointsView::Interleaved(xyz32.data(), m.vertex_count()); }
  bvkit::PointsView moved() const { return bvkit::PointsView::Interleaved(moved32.data(), m.vertex_count()); }
};

void AddBvkit(std::vector<Entry>& out, const Mesh& mesh, const std::string& bv, const std::string& split) {
  auto tree = std::make_shared<bvkit::Bvh>();
  bvkit::BvhOptions o;
  o.volume = bvkit::BvhVolume::Parse(bv);
  o.split = bvkit::ParseBvhSplit(split);
  o.options.threads = 1;
  Entry e;
  e.system = "bvkit", e.tree = bv, e.split = split;
  e.build = [&mesh, tree, o] {
    *tree = bvkit::Bvh::BuildTriangles(mesh.view(), mesh.m.faces.data(), mesh.m.face_count(), o);
  };
  e.refit = [&mesh, tree] { tree->Refit(mesh.moved(), bvkit::Options{"", 1}); };
  e.bytes = [&mesh, tree] { return double(tree->TreeBytes()) / double(mesh.m.face_count()); };
  if (o.volume.kind == bvkit::BvhVolume::Kind::kAabb || o.volume.kind == bvkit::BvhVolume::Kind::kKdop) {
    e.sah = [tree] { return tree->SahCost(); };
  }
  out.push_back(std::move(e));
}

#if defined(BVKIT_PEER_EMBREE)
// The user-callback tree of Embree's rtcBuildBVH (its tutorial's layout):
// binary inner nodes holding their children's bounds, leaves their own.
struct ENode {
  bool leaf;
  float lo[3], hi[3];
};
struct EInner : ENode {
  ENode* child[2];
};
struct ELeaf : ENode {
  unsigned count;
};

void* CreateNode(RTCThreadLocalAllocator alloc, unsigned int, void*) {
  void* p = rtcThreadLocalAlloc(alloc, sizeof(EInner), 16);
  EInner* n = new (p) EInner;
  n->leaf = false;
  return n;
}
void SetChildren(void* node, void** children, unsigned int count, void*) {
  for (unsigned i = 0; i < count; ++i) static_cast<EInner*>(node)->child[i] = static_cast<ENode*>(children[i]);
}
void SetBounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
  EInner* n = static_cast<EInner*>(node);
  for (int c = 0; c < 3; ++c) n->lo[c] = INFINITY, n->hi[c] = -INFINITY;
  for (unsigned i = 0; i < count; ++i) {
    const RTCBounds& b = *bounds[i];
    n->lo[0] = std::min(n->lo[0], b.lower_x), n->hi[0] = std::max(n->hi[0], b.upper_x);
    n->lo[1] = std::min(n->lo[1], b.lower_y), n->hi[1] = std::max(n->hi[1], b.upper_y);
    n->lo[2] = std::min(n->lo[2], b.lower_z), n->hi[2] = std::max(n->hi[2], b.upper_z);
  }
}
void* CreateLeaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
  void* p = rtcThreadLocalAlloc(alloc, sizeof(ELeaf), 16);
  ELeaf* n = new (p) ELeaf;
  n->leaf = true, n->count = static_cast<unsigned>(count);
  for (int c = 0; c < 3; ++c) n->lo[c] = INFINITY, n->hi[c] = -INFINITY;
  for (size_t i = 0; i < count; ++i) {
    const RTCBuildPrimitive& b = prims[i];
    n->lo[0] = std::min(n->lo[0], b.lower_x), n->hi[0] = std::max(n->hi[0], b.upper_x);
    n->lo[1] = std::min(n->lo[1], b.lower_y), n->hi[1] = std::max(n->hi[1], b.upper_y);
    n->lo[2] = std::min(n->lo[2], b.lower_z), n->hi[2] = std::max(n->hi[2], b.upper_z);
  }
  return n;
}

double HalfArea(const ENode* n) {
  const double dx = double(n->hi[0]) - n->lo[0], dy = double(n->hi[1]) - n->lo[1], dz = double(n->hi[2]) - n->lo[2];
  return dx * dy + dy * dz + dz * dx;
}
/// bvkit's Bvh::SahCost formula: inner nodes' area plus leaves' area times count, over the root's.
void SahSum(const ENode* n, double& sum, size_t& nodes) {
  ++nodes;
  if (n->leaf) {
    sum += HalfArea(n) * static_cast<const ELeaf*>(n)->count;
    return;
  }
  sum += HalfArea(n);
  SahSum(static_cast<const EInner*>(n)->child[0], sum, nodes);
  SahSum(static_cast<const EInner*>(n)->child[1], sum, nodes);
}

struct EmbreeState {
  RTCDevice device = nullptr;
  RTCBVH bvh = nullptr;
  std::vector<RTCBuildPrimitive> prims;
  ENode* root = nullptr;
  size_t nodes = 0;
  ~EmbreeState() {
    if (bvh) rtcReleaseBVH(bvh);
    if (device) rtcReleaseDevice(device);
  }
};

void AddPeers(std::vector<Entry>& out, const Mesh& mesh) {
  auto st = std::make_shared<EmbreeState>();
  st->device = rtcNewDevice("threads=1");  // Embree's own thread limit: one worker, as bvkit's threads=1
  Entry e;
  e.system = "embree", e.tree = "aabb", e.split = "binned sah (medium)";
  // The primitive boxes from the triangles count as part of the build (bvkit's build does the same).
  e.build = [&mesh, st] {
    const size_t n = mesh.m.face_count();
    st->prims.resize(n);
    const float* v = mesh.xyz32.data();
    const uint32_t* f = mesh.m.faces.data();
    for (size_t j = 0; j < n; ++j) {
      const float* a = v + 3 * f[3 * j];
      const float* b = v + 3 * f[3 * j + 1];
      const float* c = v + 3 * f[3 * j + 2];
      RTCBuildPrimitive& p = st->prims[j];
      p.lower_x = std::min({a[0], b[0], c[0]}), p.upper_x = std::max({a[0], b[0], c[0]});
      p.lower_y = std::min({a[1], b[1], c[1]}), p.upper_y = std::max({a[1], b[1], c[1]});
      p.lower_z = std::min({a[2], b[2], c[2]}), p.upper_z = std::max({a[2], b[2], c[2]});
      p.geomID = 0, p.primID = static_cast<unsigned>(j);
    }
    if (st->bvh) rtcReleaseBVH(st->bvh);
    st->bvh = rtcNewBVH(st->device);
    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;
    args.maxBranchingFactor = 2;
    args.maxDepth = 1024;
    args.minLeafSize = 1;
    args.maxLeafSize = 4;  // bvkit's leaf_size
    args.traversalCost = 1.0f, args.intersectionCost = 1.0f;
    args.bvh = st->bvh;
    args.primitives = st->prims.data();
    args.primitiveCount = n;
    args.primitiveArrayCapacity = n;
    args.createNode = CreateNode, args.setNodeChildren = SetChildren, args.setNodeBounds = SetBounds;
    args.createLeaf = CreateLeaf;
    st->root = static_cast<ENode*>(rtcBuildBVH(&args));
  };
  e.sah = [st] {
    double sum = 0.0;
    st->nodes = 0;
    SahSum(st->root, sum, st->nodes);
    return sum / HalfArea(st->root);
  };
  e.bytes = [st, &mesh] {  // the callback tree's nodes (allocator pages not counted) and the primitive array
    return (double(st->nodes) * sizeof(EInner) + double(st->prims.size() * sizeof(RTCBuildPrimitive))) /
           double(mesh.m.face_count());
  };
  out.push_back(std::move(e));
}

void AddBvkitEntries(std::vector<Entry>& out, const Mesh& mesh) {
  AddBvkit(out, mesh, "aabb", "sah");
  AddBvkit(out, mesh, "kdop26", "sah");
}
#else  // FCL and Coal: the same API (Coal is FCL's fork)

#if defined(BVKIT_PEER_FCL)
namespace peer = fcl;
using Vec3 = fcl::Vector3d;
using Tri = fcl::Triangle;
template <int N>
using Kdop = fcl::KDOP<double, N>;
using PeerAabb = fcl::AABB<double>;
using PeerObb = fcl::OBB<double>;
using PeerObbRss = fcl::OBBRSS<double>;
#else
namespace peer = coal;
using Vec3 = coal::Vec3s;
using Tri = coal::Triangle;
template <int N>
using Kdop = coal::KDOP<N>;
using PeerAabb = coal::AABB;
using PeerObb = coal::OBB;
using PeerObbRss = coal::OBBRSS;
#endif

struct PeerInput {
  std::vector<Vec3> points, moved;
  std::vector<Tri> tris;
};

template <typename BV>
void AddPeer(std::vector<Entry>& out, const Mesh& mesh, std::shared_ptr<const PeerInput> in, const char* name) {
  auto model = std::make_shared<std::unique_ptr<peer::BVHModel<BV>>>();
  Entry e;
  e.system = PEER_NAME, e.tree = name, e.split = "mean";  // their default: the mean along the longest axis
  e.build = [in, model] {
    auto m = std::make_unique<peer::BVHModel<BV>>();
    m->beginModel(static_cast<int>(in->tris.size()), static_cast<int>(in->points.size()));
    m->addSubModel(in->points, in->tris);
    m->endModel();
    *model = std::move(m);
  };
  e.refit = [in, model] {  // bottom-up refit, as Coal's and FCL's default
    (*model)->beginUpdateModel();
    (*model)->updateSubModel(in->moved);
    (*model)->endUpdateModel(true, true);
  };
#if defined(BVKIT_PEER_FCL)
  // FCL 0.7's memUsage prints its total and returns BVH_OK (0): its formula, here.
  e.bytes = [model, &mesh] {
    const auto& m = **model;
    const double bytes = double(sizeof(BV)) * m.getNumBVs() + double(sizeof(Tri)) * m.num_tris +
                         double(sizeof(Vec3)) * m.num_vertices + double(sizeof(m));
    return bytes / double(mesh.m.face_count());
  };
#else
  e.bytes = [model, &mesh] { return double((*model)->memUsage(false)) / double(mesh.m.face_count()); };
#endif
  out.push_back(std::move(e));
}

void AddPeers(std::vector<Entry>& out, const Mesh& mesh) {
  auto in = std::make_shared<PeerInput>();  // converted once, outside the timing
  const size_t n = mesh.m.vertex_count();
  for (size_t i = 0; i < n; ++i) {
    in->points.emplace_back(mesh.xyz32[3 * i], mesh.xyz32[3 * i + 1], mesh.xyz32[3 * i + 2]);
    in->moved.emplace_back(mesh.moved32[3 * i], mesh.moved32[3 * i + 1], mesh.moved32[3 * i + 2]);
  }
  for (size_t j = 0; j < mesh.m.face_count(); ++j) {
    in->tris.emplace_back(mesh.m.faces[3 * j], mesh.m.faces[3 * j + 1], mesh.m.faces[3 * j + 2]);
  }
  AddPeer<PeerAabb>(out, mesh, in, "aabb");
  AddPeer<Kdop<24>>(out, mesh, in, "kdop24");
  AddPeer<PeerObb>(out, mesh, in, "obb");
  AddPeer<PeerObbRss>(out, mesh, in, "obbrss");
}

void AddBvkitEntries(std::vector<Entry>& out, const Mesh& mesh) {
  AddBvkit(out, mesh, "aabb", "median");
  AddBvkit(out, mesh, "kdop26", "median");
  AddBvkit(out, mesh, "obb:dito26", "median");
}
#endif

}  // namespace

int main(int argc, char** argv) {
  int reps = 5;
  std::vector<std::string> names = bvkit::testing::MeshNames();
  bool ico = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--reps") reps = std::atoi(next().c_str());
    else if (a == "--meshes") {
      const std::string m = next();
      names = m == "none" ? std::vector<std::string>{} : SplitList(m);
    } else if (a == "--no-ico") ico = false;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<std::unique_ptr<Mesh>> meshes;
  for (const std::string& n : names)
    meshes.push_back(std::make_unique<Mesh>(Mesh{n, bvkit::testing::LoadTriangleMesh(n), {}, {}}));
  if (ico)
    meshes.push_back(std::make_unique<Mesh>(Mesh{"icosphere_1.3M", bvkit::testing::Icosphere(8, 0.02, 1), {}, {}}));
  std::printf(
      "mesh,triangles,system,tree,split,build_cpu_ms,build_wall_ms,build_spread,refit_cpu_ms,refit_wall_ms,"
      "bytes_per_triangle,sah_cost,reps\n");
  for (auto& mp : meshes) {
    Mesh& mesh = *mp;
    // float32 for every system (the shared meshes store float; chair's doubles are rounded, the same input for all).
    mesh.xyz32.assign(mesh.m.xyz.begin(), mesh.m.xyz.end());
    mesh.moved32.resize(mesh.xyz32.size());
    for (size_t i = 0; i < mesh.xyz32.size(); ++i)
      mesh.moved32[i] = static_cast<float>(mesh.m.xyz[i] * 1.01 + 1e-3 * double(i % 7));
    std::vector<Entry> entries;
    AddBvkitEntries(entries, mesh);
    AddPeers(entries, mesh);
    for (Entry& e : entries) e.build();  // warm-up: first-touch, lazily built tables, thread start
    for (int r = 0; r < reps; ++r) {
      // Rotate the order each round so that no system always runs first.
      for (size_t k = 0; k < entries.size(); ++k) {
        Entry& e = entries[(k + size_t(r)) % entries.size()];
        Timed(e.build, e.build_cpu, e.build_wall);
      }
    }
    for (Entry& e : entries) {
      if (e.refit) e.refit();  // the first refit allocates its workspace
    }
    for (int r = 0; r < reps; ++r) {
      for (size_t k = 0; k < entries.size(); ++k) {
        Entry& e = entries[(k + size_t(r)) % entries.size()];
        if (e.refit) Timed(e.refit, e.refit_cpu, e.refit_wall);
      }
    }
    for (Entry& e : entries) {
      e.build();  // a fresh tree for the sizes and the cost (the refit moved the vertices)
      const double sah = e.sah ? e.sah() : NAN;
      const double bytes = e.bytes ? e.bytes() : NAN;
      std::printf("%s,%zu,%s,%s,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.1f,%.3f,%d\n", mesh.name.c_str(), mesh.m.face_count(),
                  e.system.c_str(), e.tree.c_str(), e.split.c_str(), 1e3 * Median(e.build_cpu),
                  1e3 * Median(e.build_wall), Spread(e.build_cpu), 1e3 * Median(e.refit_cpu),
                  1e3 * Median(e.refit_wall), bytes, sah, reps);
    }
    std::fflush(stdout);
  }
  return 0;
}
