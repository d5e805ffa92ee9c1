// Collide, CollideAny and SelfCollide: validation, the dispatch over the
// volume types of both trees, and the parallel split of the descent.
#include "bvkit/collide.h"

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "bvh/bvh_parallel.h"
#include "bvkit/errors.h"
#include "collide/collide_frame.h"
#include "collide/node_tests.h"
#include "collide/traversal.h"

namespace bvkit {
namespace internal {

namespace {

/// GatherLeaf for one coordinate type, with or without an index list and a
/// motion: the per-vertex branches of PointsView hoisted out of the loop.
template <class T, bool kIndexed, bool kMoved>
void GatherTyped(const MeshSide& side, const uint32_t* faces, size_t count, LeafTriangles& out) {
  const PointsView& v = side.vertices;
  const char* base[3] = {static_cast<const char*>(v.base[0]), static_cast<const char*>(v.base[1]),
                         static_cast<const char*>(v.base[2])};
  const ptrdiff_t stride = v.stride;
  for (size_t p = 0; p < count; ++p) {
    Vec3* c = &out.corners[3 * p];
    bool finite = true;
    for (int k = 0; k < 3; ++k) {
      const uint32_t idx = faces[3 * p + k];
      const size_t buf = kIndexed ? v.BufferIndex(idx) : idx;
      const ptrdiff_t off = static_cast<ptrdiff_t>(buf) * stride;
      T xyz[3];
      for (int d = 0; d < 3; ++d) std::memcpy(&xyz[d], base[d] + off, sizeof(T));  // any alignment
      Vec3 x{static_cast<double>(xyz[0]), static_cast<double>(xyz[1]), static_cast<double>(xyz[2])};
      if (kMoved) x = Apply(*side.move, x);
      finite = finite && std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z);
      c[k] = x;
      out.verts[3 * p + k] = idx;
    }
    if (!finite) {
      for (int k = 0; k < 3; ++k) {
        const Vec3& x = c[k];
        if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z))) {
          throw InputError(std::string(side.name) + ": vertex " + std::to_string(faces[3 * p + k]) +
                           (kMoved ? " is not finite under the transform" : " is not finite"));
        }
      }
    }
    double* b = &out.boxes[6 * p];
    for (int d = 0; d < 3; ++d) {
      // Plain comparisons: the corners are finite (std::fmin is a libm call here).
      const double x = c[0][d], y = c[1][d], z = c[2][d];
      const double lo = x < y ? x : y, hi = x < y ? y : x;
      b[d] = z < lo ? z : lo;
      b[3 + d] = z > hi ? z : hi;
    }
  }
}

template <class T>
void GatherType(const MeshSide& side, const uint32_t* faces, size_t count, LeafTriangles& out) {
  const bool indexed = side.vertices.indexed(), moved = side.move != nullptr;
  if (indexed) {
    moved ? GatherTyped<T, true, true>(side, faces, count, out) : GatherTyped<T, true, false>(side, faces, count, out);
  } else {
    moved ? GatherTyped<T, false, true>(side, faces, count, out)
          : GatherTyped<T, false, false>(side, faces, count, out);
  }
}

}  // namespace

void GatherLeaf(const MeshSide& side, uint32_t node, LeafTriangles& out) {
  const Bvh& t = *side.tree;
  const BvhNode& n = t.nodes()[node];
  const size_t count = n.count;
  out.node = node;
  out.count = count;
  out.corners.resize(3 * count);
  out.boxes.resize(6 * count);
  out.ids.resize(count);
  out.verts.resize(3 * count);
  out.planes.resize(count);
  out.plane_made.assign(count, 0);  // made when a pair first needs it (most leaves' boxes miss)
  const uint32_t* faces = t.faces().data() + 3 * size_t(n.first);
  if (side.vertices.type == ScalarType::kFloat32) {
    GatherType<float>(side, faces, count, out);
  } else {
    GatherType<double>(side, faces, count, out);
  }
  const uint32_t* prims = t.primitives().data() + n.first;
  for (size_t p = 0; p < count; ++p) out.ids[p] = prims[p];
}

namespace {

/// Below this many triangles in both trees together one thread wins (automatic mode).
constexpr size_t kSerialBelow = 4096;
/// Pairs of fewer primitives together are not handed to another task.
constexpr size_t kDonateFrom = 64;

template <class GA, class GB>
void RunTyped(const QueryShared& q, const GA& ga, const GB& gb, const Faces& faces, int threads, TaskResult& total) {
  const size_t n = q.a.tree->primitive_count() + (q.self ? 0 : q.b.tree->primitive_count());
  if (!bvh_internal::UseThreads(threads, n, kSerialBelow)) {
    Traversal<GA, GB>(q, ga, gb, faces).Run(0, 0, total);
    return;
  }
  // Depth-first tasks that hand their oldest pending pairs to new tasks
  // while fewer tasks wait than half the threads (at least one): the work
  // goes where the trees overlap, which no split fixed in advance can know.
  // The pairs are sorted afterwards, so which task found one does not matter.
  std::mutex slots_mutex;
  std::deque<TaskResult> slots;  // one per task; a deque keeps the references valid
  std::atomic<int> waiting{1};
  bvh_internal::InArena(threads, [&](TsanHandoff& handoff) {
    const int queue_limit = std::max(1, tbb::this_task_arena::max_concurrency() / 2);
    tbb::task_group group;
    std::function<void(NodePair)> task = [&](NodePair start) {
      handoff.TaskBegin();
      waiting.fetch_sub(1, std::memory_order_relaxed);
      TaskResult* result;
      {
        std::lock_guard<std::mutex> lock(slots_mutex);
        result = &slots.emplace_back();
      }
      Traversal<GA, GB>(q, ga, gb, faces).RunDonating(start.a, start.b, kDonateFrom, *result, [&](NodePair p) {
        if (waiting.load(std::memory_order_relaxed) >= queue_limit) return false;
        waiting.fetch_add(1, std::memory_order_relaxed);
        handoff.BeforeFork();
        group.run([&task, p] { task(p); });
        return true;
      });
      handoff.TaskEnd();
    };
    handoff.BeforeFork();
    group.run([&task] { task({0, 0}); });
    group.wait();
  });
  for (const TaskResult& r : slots) {
    total.pairs.insert(total.pairs.end(), r.pairs.begin(), r.pairs.end());
    total.stats.node_tests += r.stats.node_tests;
    total.stats.leaf_pairs += r.stats.leaf_pairs;
    total.stats.triangle_tests += r.stats.triangle_tests;
  }
}

template <class GA>
void DispatchB(const QueryShared& q, const CollideFrame& f, const GA& ga, const Faces& faces, int threads,
               TaskResult& out) {
  const Bvh& b = *q.b.tree;
  if (f.fb.slabs) {
    const SlabBGetter gb{b.slab_lo().data(), b.slab_hi().data(),
                         b.slab_count(),     {f.fb.axis[0], f.fb.axis[1], f.fb.axis[2]},
                         &f.motion,          !f.fa.slabs};
    RunTyped(q, ga, gb, faces, threads, out);
  } else if (f.fb.kind == BvhVolume::Kind::kSphere) {
    RunTyped(q, ga, BallGetter{b.spheres().data(), &f.motion, f.fb.magnitude}, faces, threads, out);
  } else {
    RunTyped(q, ga, BoxGetter{b.obbs().data(), &f.motion, f.fb.magnitude}, faces, threads, out);
  }
}

TaskResult Query(const QueryShared& q, const CollideFrame& f, int threads) {
  const Bvh& a = *q.a.tree;
  Faces faces{&a.slab_normals(), a.slab_count(), q.b.tree->slab_count()};
  TaskResult out;
  if (f.fa.slabs) {
    const SlabAGetter ga{a.slab_lo().data(),
                         a.slab_hi().data(),
                         a.slab_count(),
                         {f.fa.axis[0], f.fa.axis[1], f.fa.axis[2]},
                         !f.fb.slabs};
    DispatchB(q, f, ga, faces, threads, out);
  } else if (f.fa.kind == BvhVolume::Kind::kSphere) {
    DispatchB(q, f, BallGetter{a.spheres().data(), nullptr, f.fa.magnitude}, faces, threads, out);
  } else {
    DispatchB(q, f, BoxGetter{a.obbs().data(), nullptr, f.fa.magnitude}, faces, threads, out);
  }
  return out;
}

void CheckVertices(const Bvh& tree, const PointsView& v, const char* name) {
  if (v.size() != tree.vertex_count()) {
    throw InputError(std::string(name) + ": " + std::to_string(v.size()) +
                     " vertices given, but the tree was built on " + std::to_string(tree.vertex_count()));
  }
  if (v.size() > 0) {
    for (int c = 0; c < 3; ++c) {
      if (v.base[c] == nullptr) throw InputError(std::string(name) + ": vertices is null");
    }
  }
}

TaskResult RunPair(const Bvh& a, const PointsView& av, const Bvh& b, const PointsView& bv, const RigidMotion* b_to_a,
                   const Options& options, bool first) {
  if (options.threads < 0) throw InputError("threads must be >= 0, got " + std::to_string(options.threads));
  const CollideFrame frame = MakeCollideFrame(a, b, b_to_a);
  CheckVertices(a, av, "a");
  CheckVertices(b, bv, "b");
  std::atomic<bool> found{false};
  QueryShared q{&frame, {&a, av, nullptr, "a"}, {&b, bv, b_to_a, "b"}, first, false, &found};
  TaskResult r = Query(q, frame, options.threads);
  std::sort(r.pairs.begin(), r.pairs.end());
  return r;
}

void Report(const TaskResult& r, CollideStats* stats) {
  if (stats != nullptr) *stats = r.stats;
}

}  // namespace
}  // namespace internal

std::vector<TrianglePair> Collide(const Bvh& a, const PointsView& a_vertices, const Bvh& b,
                                  const PointsView& b_vertices, const RigidMotion* b_to_a, const Options& options,
                                  CollideStats* stats) {
  internal::TaskResult r = internal::RunPair(a, a_vertices, b, b_vertices, b_to_a, options, false);
  internal::Report(r, stats);
  return std::move(r.pairs);
}

bool CollideAny(const Bvh& a, const PointsView& a_vertices, const Bvh& b, const PointsView& b_vertices,
                const RigidMotion* b_to_a, const Options& options, CollideStats* stats) {
  internal::TaskResult r = internal::RunPair(a, a_vertices, b, b_vertices, b_to_a, options, true);
  internal::Report(r, stats);
  return !r.pairs.empty();
}

std::vector<TrianglePair> SelfCollide(const Bvh& tree, const PointsView& vertices, const Options& options,
                                      CollideStats* stats) {
  using namespace internal;
  if (options.threads < 0) throw InputError("threads must be >= 0, got " + std::to_string(options.threads));
  const CollideFrame frame = MakeCollideFrame(tree, tree, nullptr);
  CheckVertices(tree, vertices, "vertices");
  std::atomic<bool> found{false};
  QueryShared q{&frame, {&tree, vertices, nullptr, "vertices"}, {&tree, vertices, nullptr, "vertices"}, false, true,
                &found};
  TaskResult r = Query(q, frame, options.threads);
  std::sort(r.pairs.begin(), r.pairs.end());
  Report(r, stats);
  return std::move(r.pairs);
}

}  // namespace bvkit
