// Bvh: validation, the build's steps in order, refit and the accessors.
#include "bvkit/bvh.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bvh/bvh_parallel.h"
#include "bvh/bvh_state.h"
#include "bvkit/errors.h"
#include "core/validate.h"

namespace bvkit {

using bvh_internal::SplitInput;

BvhVolume BvhVolume::Parse(const std::string& name) {
  BvhVolume v;
  if (name == "aabb") {
    v.kind = Kind::kAabb, v.k = 6;
    return v;
  }
  for (int k : kFixedSetKs) {
    if (name == "kdop" + std::to_string(k)) {
      v.kind = Kind::kKdop, v.k = k;
      return v;
    }
  }
  if (name == "sphere" || name.rfind("sphere:", 0) == 0) {
    v.kind = Kind::kSphere;
    v.sphere = name == "sphere" ? SphereMethod::kEpos26 : ParseSphereMethod(name.substr(7));
    return v;
  }
  if (name == "obb" || name.rfind("obb:", 0) == 0) {
    v.kind = Kind::kObb;
    v.obb = name == "obb" ? ObbMethod::kDito26 : ParseObbMethod(name.substr(4));
    if (v.obb == ObbMethod::kAabb) throw InputError("bv 'obb:aabb': use bv='aabb'");
    return v;
  }
  throw InputError("unknown bv '" + name +
                   "': expected aabb, kdop6, kdop14, kdop18, kdop26, kdop98, sphere:ritter|epos6|epos14|epos26|"
                   "epos98|exact or obb:dito26|dito14|pca");
}

BvhVolume BvhVolume::Custom(const Vec3* directions, size_t count) {
  NormalSet::Custom(directions, count);  // validates
  BvhVolume v;
  v.kind = Kind::kKdop, v.k = 0;
  v.normals.assign(directions, directions + count);
  return v;
}

std::string BvhVolume::Name() const {
  switch (kind) {
    case Kind::kAabb: return "aabb";
    case Kind::kKdop: return k == 0 ? "kdop" : "kdop" + std::to_string(k);
    case Kind::kSphere: return std::string("sphere:") + SphereMethodName(sphere);
    case Kind::kObb: return std::string("obb:") + ObbMethodName(obb);
  }
  return "";
}

BvhSplit ParseBvhSplit(const std::string& name) {
  if (name == "sah") return BvhSplit::kSah;
  if (name == "median") return BvhSplit::kMedian;
  throw InputError("unknown split '" + name + "': expected 'sah' or 'median'");
}

namespace {

using State = Bvh::State;

/// The largest count a uint32 node range holds (3 corners per triangle).
constexpr size_t kMaxPrimitives = (size_t{1} << 31) - 1;

internal::Exec Prepare(const PointsView& vertices, const Options& options, const char* what) {
  if (vertices.indexed()) throw InputError(std::string(what) + " must be a plain view (no index list)");
  internal::ValidateStructure(vertices, options);
  if (vertices.count > 0xFFFFFFFFull) throw InputError(std::string(what) + ": more than 2^32 - 1 points");
  return internal::Exec{internal::ResolveTarget(options.target), options.threads};
}

void CheckOptions(const BvhOptions& options) {
  if (options.leaf_size < 1) throw InputError("leaf_size must be >= 1");
  if (options.volume.kind == BvhVolume::Kind::kKdop && options.volume.k != 0 &&
      FixedSetForK(options.volume.k).table == nullptr) {
    throw InputError("kdop k must be 6, 14, 18, 26 or 98");
  }
}

/// Round-to-nearest box center, then to the input precision: the tree-wide
/// origin of the k-DOP projections (representable, as KdopPassAt requires).
Vec3 OriginOf(const Aabb& box, ScalarType type) {
  Vec3 o;
  for (int c = 0; c < 3; ++c) {
    const double mid = 0.5 * box.lo[c] + 0.5 * box.hi[c];
    o[c] = type == ScalarType::kFloat32 ? double(static_cast<float>(mid)) : mid;
  }
  return o;
}

void SetUpVolume(State& s, const BvhOptions& options) {
  s.volume = options.volume;
  s.split = options.split;
  s.leaf_size = options.leaf_size;
  const BvhVolume& v = s.volume;
  if (v.kind == BvhVolume::Kind::kAabb) {
    s.normals = NormalSet::Fixed(6);
    s.slab_count = 3;
  } else if (v.kind == BvhVolume::Kind::kKdop) {
    s.normals = v.k == 0 ? NormalSet::Custom(v.normals.data(), v.normals.size()) : NormalSet::Fixed(v.k);
    s.slab_count = s.normals.size();
    s.plan32 = internal::MakeFinishPlan(s.normals, ScalarType::kFloat32);
    s.plan64 = internal::MakeFinishPlan(s.normals, ScalarType::kFloat64);
  }
  if (v.kind == BvhVolume::Kind::kAabb || v.kind == BvhVolume::Kind::kKdop) s.slab_normals = s.normals.unit();
}

/// Split input from per-primitive corner lists: corners(j, f) calls f(vertex)
/// for each. Only what `split` reads: boxes for SAH, centroids for the median.
template <typename Corners>
SplitInput MakeSplitInput(const PointsView& v, size_t count, const Aabb& box, BvhSplit split, int threads,
                          Corners&& corners) {
  double m = 0.0;
  for (int c = 0; c < 3; ++c) m = std::max({m, std::fabs(box.lo[c]), std::fabs(box.hi[c])});
  const int scale = m > 0.0 ? std::ilogb(m) : 0;  // coordinates * 2^-scale lie within [-2, 2]
  const double factor = std::ldexp(1.0, -std::max(-1000, std::min(1000, scale)));
  const bool boxes = split == BvhSplit::kSah;
  SplitInput in;
  in.count = count;
  for (int c = 0; c < 3; ++c) {
    if (boxes) {
      in.lo[c].resize(count), in.hi[c].resize(count);
    } else {
      in.centroid[c].resize(count);
    }
  }
  // Chunks of 64k primitives (256 KiB of each output array), not smaller:
  // threads that fault in the same huge page (LargeVector) wait for each other.
  constexpr size_t kGrain = 1 << 16;
  const bool parallel = bvh_internal::UseThreads(threads, count, 2 * kGrain);
  bvh_internal::ForChunks(threads, parallel, count, kGrain, [&](size_t, size_t begin, size_t end) {
    for (size_t j = begin; j < end; ++j) {
      double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
      corners(j, [&](size_t i) {
        for (int c = 0; c < 3; ++c) {
          const double x = v.Coord(i, c);
          lo[c] = std::min(lo[c], x), hi[c] = std::max(hi[c], x);
        }
      });
      for (int c = 0; c < 3; ++c) {
        const float l = static_cast<float>(lo[c] * factor);
        const float h = static_cast<float>(hi[c] * factor);
        if (boxes) {
          in.lo[c][j] = l, in.hi[c][j] = h;
        } else {
          in.centroid[c][j] = 0.5f * l + 0.5f * h;
        }
      }
    }
  });
  return in;
}

/// The faces as uint32 corner indices, checked against the vertex count in
/// parallel chunks; the error names the first bad entry, as a serial check would.
template <typename Index>
internal::LargeVector<uint32_t> CheckedCorners(const Index* faces, size_t face_count, size_t n, int threads) {
  const size_t total = 3 * face_count;
  internal::LargeVector<uint32_t> corners(total);
  constexpr size_t kGrain = 1 << 19;  // 2 MiB of output a chunk (see MakeSplitInput)
  const size_t chunks = (total + kGrain - 1) / kGrain;
  std::vector<size_t> first_bad(chunks, total);
  const bool parallel = bvh_internal::UseThreads(threads, total, 2 * kGrain);
  bvh_internal::ForChunks(threads, parallel, total, kGrain, [&](size_t c, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      const int64_t i = static_cast<int64_t>(faces[k]);
      if (i < 0 || static_cast<uint64_t>(i) >= n) {
        first_bad[c] = k;
        return;
      }
      corners[k] = static_cast<uint32_t>(i);
    }
  });
  for (const size_t k : first_bad) {
    if (k == total) continue;
    const int64_t i = static_cast<int64_t>(faces[k]);
    throw InputError("faces[" + std::to_string(k / 3) + ", " + std::to_string(k % 3) + "] = " + std::to_string(i) +
                     (i < 0 ? " is negative" : " is out of range for " + std::to_string(n) + " vertices"));
  }
  return corners;
}

void ComputeVolumes(State& s, const PointsView& vertices, const internal::Exec& exec, const Options& options,
                    const Aabb& box) {
  if (s.volume.kind == BvhVolume::Kind::kAabb || s.volume.kind == BvhVolume::Kind::kKdop) {
    bvh_internal::ComputeSlabVolumes(s, vertices, exec, box);
  } else {
    bvh_internal::ComputeFittedVolumes(s, vertices, options);
  }
}

template <typename Index>
Bvh BuildTrianglesImpl(const PointsView& vertices, const Index* faces, size_t face_count, const BvhOptions& options) {
  const internal::Exec exec = Prepare(vertices, options.options, "vertices");
  CheckOptions(options);
  if (face_count == 0) throw InputError("faces is empty");
  if (faces == nullptr) throw InputError("faces is null");
  if (face_count > kMaxPrimitives / 3) throw InputError("more than 2^31 / 3 faces");
  const size_t n = vertices.count;
  const internal::LargeVector<uint32_t> corners = CheckedCorners(faces, face_count, n, exec.threads);
  const Aabb box = internal::AabbPass(vertices, exec);  // throws on a NaN or infinite vertex
  Bvh tree;
  State& s = const_cast<State&>(tree.state());
  s.triangles = true;
  s.vertex_count = n;
  SetUpVolume(s, options);
  s.origin = OriginOf(box, vertices.type);
  const SplitInput in = MakeSplitInput(vertices, face_count, box, options.split, exec.threads, [&](size_t j, auto&& f) {
    f(corners[3 * j]), f(corners[3 * j + 1]), f(corners[3 * j + 2]);
  });
  bvh_internal::BuildTopology(in, options.split, options.leaf_size, exec.threads, s);
  internal::ResizeLarge(s.faces, 3 * face_count);
  constexpr size_t kGrain = 1 << 16;
  const bool parallel = bvh_internal::UseThreads(exec.threads, face_count, 2 * kGrain);
  bvh_internal::ForChunks(exec.threads, parallel, face_count, kGrain, [&](size_t, size_t begin, size_t end) {
    for (size_t p = begin; p < end; ++p) {
      const size_t j = s.primitives[p];
      for (int c = 0; c < 3; ++c) s.faces[3 * p + c] = corners[3 * j + c];
    }
  });
  ComputeVolumes(s, vertices, exec, options.options, box);
  return tree;
}

}  // namespace

Bvh::Bvh() : state_(std::make_unique<State>()) {}
Bvh::~Bvh() = default;
Bvh::Bvh(Bvh&&) noexcept = default;
Bvh& Bvh::operator=(Bvh&&) noexcept = default;
Bvh::Bvh(const Bvh& o) : state_(std::make_unique<State>(*o.state_)) {}
Bvh& Bvh::operator=(const Bvh& o) {
  if (this != &o) state_ = std::make_unique<State>(*o.state_);
  return *this;
}

Bvh Bvh::BuildTriangles(const PointsView& vertices, const uint32_t* faces, size_t face_count,
                        const BvhOptions& options) {
  return BuildTrianglesImpl(vertices, faces, face_count, options);
}
Bvh Bvh::BuildTriangles(const PointsView& vertices, const int64_t* faces, size_t face_count,
                        const BvhOptions& options) {
  return BuildTrianglesImpl(vertices, faces, face_count, options);
}

Bvh Bvh::BuildPoints(const PointsView& points, const BvhOptions& options) {
  const internal::Exec exec = Prepare(points, options.options, "points");
  CheckOptions(options);
  if (points.count > kMaxPrimitives) throw InputError("more than 2^31 - 1 points");
  const Aabb box = internal::AabbPass(points, exec);
  Bvh tree;
  State& s = *tree.state_;
  s.triangles = false;
  s.vertex_count = points.count;
  SetUpVolume(s, options);
  s.origin = OriginOf(box, points.type);
  const SplitInput in =
      MakeSplitInput(points, points.count, box, options.split, exec.threads, [](size_t j, auto&& f) { f(j); });
  bvh_internal::BuildTopology(in, options.split, options.leaf_size, exec.threads, s);
  ComputeVolumes(s, points, exec, options.options, box);
  return tree;
}

void Bvh::Refit(const PointsView& vertices, const Options& options) {
  State& s = *state_;
  if (vertices.count != s.vertex_count && !vertices.indexed()) {
    throw InputError("refit: " + std::to_string(vertices.count) + " vertices given, the tree has " +
                     std::to_string(s.vertex_count));
  }
  const internal::Exec exec = Prepare(vertices, options, "vertices");
  const Aabb box = internal::AabbPass(vertices, exec);  // validates before anything changes
  s.origin = OriginOf(box, vertices.type);
  ComputeVolumes(s, vertices, exec, options, box);
}

bool Bvh::triangles() const { return state_->triangles; }
const BvhVolume& Bvh::volume() const { return state_->volume; }
BvhSplit Bvh::split() const { return state_->split; }
size_t Bvh::leaf_size() const { return state_->leaf_size; }
size_t Bvh::vertex_count() const { return state_->vertex_count; }
size_t Bvh::primitive_count() const { return state_->primitives.size(); }
const std::vector<BvhNode>& Bvh::nodes() const { return state_->nodes; }
const std::vector<uint32_t>& Bvh::primitives() const { return state_->primitives; }
const std::vector<uint32_t>& Bvh::faces() const { return state_->faces; }
const std::vector<Vec3>& Bvh::slab_normals() const { return state_->slab_normals; }
Vec3 Bvh::origin() const { return state_->origin; }
size_t Bvh::slab_count() const { return state_->slab_count; }
const std::vector<float>& Bvh::slab_lo() const { return state_->lo; }
const std::vector<float>& Bvh::slab_hi() const { return state_->hi; }
const std::vector<Sphere>& Bvh::spheres() const { return state_->spheres; }
const std::vector<Obb>& Bvh::obbs() const { return state_->obbs; }

Aabb Bvh::NodeAabb(size_t i) const {
  const State& s = *state_;
  if (s.slab_count == 0 || i >= s.nodes.size()) throw InputError("NodeAabb: no such node or not a slab tree");
  Aabb box;
  // The axis slabs come first in every fixed set; custom sets have no box.
  for (int c = 0; c < 3; ++c) {
    box.lo[c] = s.lo[i * s.slab_count + c];
    box.hi[c] = s.hi[i * s.slab_count + c];
  }
  return box;
}

Kdop Bvh::NodeKdop(size_t i) const {
  const State& s = *state_;
  if (s.slab_count == 0 || i >= s.nodes.size()) throw InputError("NodeKdop: no such node or not a slab tree");
  Kdop k;
  k.normals = s.slab_normals;
  for (size_t d = 0; d < s.slab_count; ++d) {
    k.lo.push_back(s.lo[i * s.slab_count + d]);
    k.hi.push_back(s.hi[i * s.slab_count + d]);
  }
  return k;
}

std::vector<uint32_t> Bvh::Depths() const {
  const State& s = *state_;
  std::vector<uint32_t> depth(s.nodes.size(), 0);
  for (size_t i = 0; i < s.nodes.size(); ++i) {
    if (s.nodes[i].leaf()) continue;
    depth[i + 1] = depth[i] + 1;
    depth[s.nodes[i].right] = depth[i] + 1;
  }
  return depth;
}

size_t Bvh::TreeBytes() const {
  const State& s = *state_;
  return s.nodes.size() * sizeof(BvhNode) + s.primitives.size() * 4 + s.faces.size() * 4 +
         (s.lo.size() + s.hi.size()) * sizeof(float) + s.spheres.size() * sizeof(Sphere) + s.obbs.size() * sizeof(Obb);
}

double Bvh::SahCost() const {
  const State& s = *state_;
  auto half_area = [&](size_t i) {
    const Aabb b = NodeAabb(i);
    const Vec3 d = b.Extent();
    return d.x * d.y + d.y * d.z + d.z * d.x;
  };
  if (s.slab_count == 0 || s.volume.k == 0) throw InputError("SahCost: AABB and fixed k-DOP trees only");
  const double root = half_area(0);
  double cost = 0.0;
  for (size_t i = 0; i < s.nodes.size(); ++i) {
    const double a = root > 0 ? half_area(i) / root : 1.0;
    cost += s.nodes[i].leaf() ? a * s.nodes[i].count : a;
  }
  return cost;
}

}  // namespace bvkit
