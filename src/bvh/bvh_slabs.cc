// AABB and k-DOP node volumes: raw extents merged bottom-up, then finished.
//
// Every vertex is projected once, relative to one tree-wide origin, with the
// expression the k-DOP kernels evaluate (reference/kdop_reference.cc:
// fl(fl(a x + b y) + c z) in the input precision, zero terms skipped for the
// fixed sets). A leaf's raw extents are the minima and maxima of its
// vertices' projections and an inner node's those of its children: min and
// max do not round, so every node's raw k-DOP is bit for bit what the k-DOP
// pass over that node's vertices computes at the same origin (KdopPassAt),
// and the library's outward rounding (FinishKdopInto; on SIMD targets
// FinishTreeRows, one direction per lane, or for the wide fallback and very
// large sets FinishKdopBatch, one node per lane) turns it into the same
// bounds. The stored float32 bounds are those rounded outward once more.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "base/kdop_raw.h"
#include "bvh/bvh_parallel.h"
#include "bvh/bvh_state.h"

namespace bvkit::bvh_internal {
namespace {

template <int A, typename T>
inline T Scaled(T q) {
  if constexpr (A == 1) return q;
  if constexpr (A == -1) return -q;
  if constexpr (A == 2) return q + q;
  return -(q + q);
}

/// The reference's projection onto integer normal (A, B, C), x then y then z.
template <int A, int B, int C, typename T>
inline T ProjectInt(T x, T y, T z) {
  if constexpr (A != 0 && B != 0 && C != 0) return (Scaled<A>(x) + Scaled<B>(y)) + Scaled<C>(z);
  if constexpr (A != 0 && B != 0 && C == 0) return Scaled<A>(x) + Scaled<B>(y);
  if constexpr (A != 0 && B == 0 && C != 0) return Scaled<A>(x) + Scaled<C>(z);
  if constexpr (A == 0 && B != 0 && C != 0) return Scaled<B>(y) + Scaled<C>(z);
  if constexpr (A != 0 && B == 0 && C == 0) return Scaled<A>(x);
  if constexpr (A == 0 && B != 0 && C == 0) return Scaled<B>(y);
  if constexpr (A == 0 && B == 0 && C != 0) return Scaled<C>(z);
}

/// Where and how vertices are read: T the arithmetic type, `scale_exp` the
/// wide mode's scaling (points times 2^-scale_exp before projecting).
template <typename T>
struct Frame {
  T ox, oy, oz;   ///< the origin in T (scaled in the wide mode)
  int scale_exp;  ///< 0 except in the wide mode for float64 input
  size_t width;   ///< row width: directions, then x, y, z, then padding
  size_t directions;
};

template <typename T>
inline void ReadVertex(const PointsView& v, size_t i, int scale_exp, T& x, T& y, T& z, T& rx, T& ry, T& rz) {
  rx = T(v.Coord(i, 0)), ry = T(v.Coord(i, 1)), rz = T(v.Coord(i, 2));
  if (scale_exp == 0) {
    x = rx, y = ry, z = rz;
  } else {
    x = T(std::ldexp(double(rx), -scale_exp)), y = T(std::ldexp(double(ry), -scale_exp));
    z = T(std::ldexp(double(rz), -scale_exp));
  }
}

template <const IntNormal* kTable, typename T, size_t... D>
void ProjectFixed(const PointsView& v, size_t begin, size_t end, const Frame<T>& f, T* out, std::index_sequence<D...>) {
  for (size_t i = begin; i < end; ++i) {
    T x, y, z, rx, ry, rz;
    ReadVertex(v, i, f.scale_exp, x, y, z, rx, ry, rz);
    const T qx = x - f.ox, qy = y - f.oy, qz = z - f.oz;
    T* row = out + i * f.width;
    ((row[D] = D < 3 ? ProjectInt<kTable[D].x, kTable[D].y, kTable[D].z>(x, y, z)
                     : ProjectInt<kTable[D].x, kTable[D].y, kTable[D].z>(qx, qy, qz)),
     ...);
    const size_t m = sizeof...(D);
    row[m] = rx, row[m + 1] = ry, row[m + 2] = rz;
    for (size_t w = m + 3; w < f.width; ++w) row[w] = T(0);
  }
}

template <typename T>
void ProjectCustom(const PointsView& v, size_t begin, size_t end, const Frame<T>& f, const NormalSet& normals, T* out) {
  const size_t m = f.directions;
  for (size_t i = begin; i < end; ++i) {
    T x, y, z, rx, ry, rz;
    ReadVertex(v, i, f.scale_exp, x, y, z, rx, ry, rz);
    const T qx = x - f.ox, qy = y - f.oy, qz = z - f.oz;
    T* row = out + i * f.width;
    for (size_t d = 0; d < m; ++d) {
      const Vec3& n = normals.eval()[d];
      const T a = T(n.x), b = T(n.y), c = T(n.z);
      row[d] = internal::IsAxis(n) ? (a * x + b * y) + c * z : (a * qx + b * qy) + c * qz;
    }
    row[m] = rx, row[m + 1] = ry, row[m + 2] = rz;
    for (size_t w = m + 3; w < f.width; ++w) row[w] = T(0);
  }
}

template <typename T>
void Project(const PointsView& v, size_t begin, size_t end, const Frame<T>& f, const BvhVolume& volume,
             const NormalSet& normals, T* out) {
  if (volume.kind == BvhVolume::Kind::kAabb) {
    return ProjectFixed<kNormals98>(v, begin, end, f, out, std::make_index_sequence<0>());
  }
  if (!normals.is_fixed()) return ProjectCustom(v, begin, end, f, normals, out);
  switch (normals.fixed_k()) {
    case 6: return ProjectFixed<kNormals98>(v, begin, end, f, out, std::make_index_sequence<3>());
    case 14: return ProjectFixed<kNormals98>(v, begin, end, f, out, std::make_index_sequence<7>());
    case 18: return ProjectFixed<kNormals18>(v, begin, end, f, out, std::make_index_sequence<9>());
    case 26: return ProjectFixed<kNormals98>(v, begin, end, f, out, std::make_index_sequence<13>());
    default: return ProjectFixed<kNormals98>(v, begin, end, f, out, std::make_index_sequence<49>());
  }
}

/// 16-byte vectors of T (GCC/Clang vector extension: SSE on x86, NEON on
/// Arm); rows are whole vectors (the width is a multiple of 4 floats, 8 for k-DOPs, or 4
/// doubles) and 16-byte aligned. Lane-wise b < a ? b : a is std::min.
typedef float VecF __attribute__((vector_size(16), may_alias));
typedef double VecD __attribute__((vector_size(16), may_alias));
template <typename T>
using Vec = std::conditional_t<sizeof(T) == 4, VecF, VecD>;
template <typename V>
inline V VMin(V a, V b) {
  return b < a ? b : a;
}
template <typename V>
inline V VMax(V a, V b) {
  return a < b ? b : a;
}

/// Node i's raw row pair: minima at raw[2 W i], maxima at raw[2 W i + W].
template <size_t W, typename T>
void NodeRaw(const Bvh::State& s, size_t i, const T* proj, T* raw, size_t width) {
  using V = Vec<T>;
  constexpr size_t kLanes = sizeof(V) / sizeof(T);
  const size_t w = W != 0 ? W : width;
  const size_t vectors = w / kLanes;
  V* mn = reinterpret_cast<V*>(raw + 2 * w * i);
  V* mx = mn + vectors;
  const BvhNode& n = s.nodes[i];
  if (!n.leaf()) {
    const V* l = reinterpret_cast<const V*>(raw + 2 * w * (i + 1));
    const V* r = reinterpret_cast<const V*>(raw + 2 * w * n.right);
    for (size_t d = 0; d < vectors; ++d) {
      mn[d] = VMin(l[d], r[d]);
      mx[d] = VMax(l[vectors + d], r[vectors + d]);
    }
    return;
  }
  constexpr size_t kFixed = W != 0 ? W / kLanes : 1;
  V lo_local[kFixed], hi_local[kFixed];
  V* a = W != 0 ? lo_local : mn;
  V* b = W != 0 ? hi_local : mx;
  for (size_t d = 0; d < vectors; ++d) {
    for (size_t k = 0; k < kLanes; ++k) a[d][k] = std::numeric_limits<T>::infinity(), b[d][k] = -a[d][k];
  }
  s.ForEachVertex(i, [&](uint32_t v) {
    const V* row = reinterpret_cast<const V*>(proj + size_t(v) * w);
    for (size_t d = 0; d < vectors; ++d) a[d] = VMin(a[d], row[d]), b[d] = VMax(b[d], row[d]);
  });
  if constexpr (W != 0) {
    for (size_t d = 0; d < vectors; ++d) mn[d] = a[d], mx[d] = b[d];
  }
}

template <typename T>
void AllNodeRaws(const Bvh::State& s, int threads, const T* proj, T* raw, size_t width) {
  auto run = [&](auto fixed) {
    constexpr size_t W = decltype(fixed)::value;
    ForEachNodeBottomUp(s, threads, [&](size_t i) { NodeRaw<W>(s, i, proj, raw, width); });
  };
  switch (width) {
    case 4: return run(std::integral_constant<size_t, 4>());
    case 8: return run(std::integral_constant<size_t, 8>());
    case 12: return run(std::integral_constant<size_t, 12>());
    case 16: return run(std::integral_constant<size_t, 16>());
    default: return run(std::integral_constant<size_t, 0>());
  }
}

/// Nodes finished per FinishKdopBatch call (columns stay in the L1/L2 cache).
constexpr size_t kFinishBlock = 64;
/// Nodes finished per FinishTreeRows call (a parallel task).
constexpr size_t kTreeFinishBlock = 256;

struct FinishScratch {
  std::vector<double> min, max, box, origin, lo, hi;  ///< FinishBlock's columns
  std::vector<double> tree;                           ///< FinishTreeRows' doubles
  internal::KdopRaw raw;
};

FinishScratch& ThreadFinishScratch() {
  thread_local FinishScratch scratch;
  return scratch;
}

/// Double bounds -> the stored float bounds, rounded outward.
inline void Store(Bvh::State& s, size_t node, size_t d, double lo, double hi) {
  s.lo[node * s.slab_count + d] = RoundDown(lo + 0.0);
  s.hi[node * s.slab_count + d] = RoundUp(hi + 0.0);
}

template <typename T>
void FinishBlock(Bvh::State& s, const internal::FinishPlan& plan, const T* raw, size_t width, size_t b, size_t e,
                 const Frame<T>& f, bool wide, int64_t hwy_target) {
  const size_t m = f.directions;
  const size_t count = e - b;
  if (s.volume.kind == BvhVolume::Kind::kAabb) {
    for (size_t i = b; i < e; ++i) {
      const T* mn = raw + 2 * width * i;
      for (size_t c = 0; c < 3; ++c) Store(s, i, c, double(mn[c]), double(mn[width + c]));
    }
    return;
  }
  FinishScratch& fs = ThreadFinishScratch();
  const double origin[3] = {std::ldexp(double(f.ox), f.scale_exp), std::ldexp(double(f.oy), f.scale_exp),
                            std::ldexp(double(f.oz), f.scale_exp)};
  if (wide) {  // the wide fallback's raws finish one by one (FinishKdopBatch takes plain raws only)
    internal::KdopRaw& r = fs.raw;
    r.min.resize(m), r.max.resize(m);
    r.in_double = true, r.scale_exp = f.scale_exp;
    r.origin = Vec3(double(f.ox), double(f.oy), double(f.oz));
    fs.lo.resize(m), fs.hi.resize(m);
    for (size_t i = b; i < e; ++i) {
      const T* mn = raw + 2 * width * i;
      const T* mx = mn + width;
      for (size_t d = 0; d < m; ++d) r.min[d] = double(mn[d]), r.max[d] = double(mx[d]);
      for (int c = 0; c < 3; ++c) {
        r.exact_box.lo[c] = double(mn[m + c]), r.exact_box.hi[c] = double(mx[m + c]);
        r.box.lo[c] = std::ldexp(r.exact_box.lo[c], -f.scale_exp);
        r.box.hi[c] = std::ldexp(r.exact_box.hi[c], -f.scale_exp);
      }
      internal::FinishKdopInto(r, plan, fs.lo.data(), fs.hi.data());
      for (size_t d = 0; d < m; ++d) Store(s, i, d, fs.lo[d], fs.hi[d]);
    }
    return;
  }
  fs.min.resize(m * kFinishBlock), fs.max.resize(m * kFinishBlock);
  fs.box.resize(6 * kFinishBlock), fs.origin.resize(3 * kFinishBlock);
  fs.lo.resize(m * kFinishBlock), fs.hi.resize(m * kFinishBlock);
  for (size_t j = 0; j < count; ++j) {
    const T* mn = raw + 2 * width * (b + j);
    const T* mx = mn + width;
    for (size_t d = 0; d < m; ++d) fs.min[d * count + j] = double(mn[d]), fs.max[d * count + j] = double(mx[d]);
    for (size_t c = 0; c < 3; ++c) {
      fs.box[c * count + j] = double(mn[m + c]);
      fs.box[(3 + c) * count + j] = double(mx[m + c]);
      fs.origin[c * count + j] = origin[c];
    }
  }
  internal::KdopRawColumns cols;
  cols.count = count;
  cols.min = fs.min.data(), cols.max = fs.max.data(), cols.stride = count;
  for (int c = 0; c < 3; ++c) {
    cols.box_lo[c] = fs.box.data() + c * count;
    cols.box_hi[c] = fs.box.data() + (3 + c) * count;
    cols.origin[c] = fs.origin.data() + c * count;
  }
  internal::FinishKdopBatch(plan, cols, fs.lo.data(), fs.hi.data(), m, hwy_target);
  float* out_lo = s.lo.data() + b * m;
  float* out_hi = s.hi.data() + b * m;
  for (size_t k = 0; k < count * m; ++k) {
    out_lo[k] = RoundDown(fs.lo[k] + 0.0);
    out_hi[k] = RoundUp(fs.hi[k] + 0.0);
  }
}

template <typename T>
void Compute(Bvh::State& s, const PointsView& vertices, const internal::Exec& exec, const Aabb& box,
             internal::LargeVector<T>& proj, internal::LargeVector<T>& raw) {
  const ScalarType type = vertices.type;
  const bool wide = s.volume.kind != BvhVolume::Kind::kAabb && internal::NeedsWidePass(box, type);
  const size_t m = s.volume.kind == BvhVolume::Kind::kAabb ? 0 : s.normals.size();
  // Rows of whole 16-byte vectors; k-DOP rows of float in pairs of them (AABB rows: one).
  const size_t lanes = sizeof(T) == 4 && m > 0 ? 8 : 4;
  Frame<T> f;
  f.directions = m;
  f.width = (m + 3 + lanes - 1) / lanes * lanes;
  f.scale_exp = wide && type == ScalarType::kFloat64 ? 8 : 0;
  // s.origin is representable in the input precision (Bvh::Refit rounds it).
  f.ox = T(std::ldexp(s.origin.x, -f.scale_exp));
  f.oy = T(std::ldexp(s.origin.y, -f.scale_exp));
  f.oz = T(std::ldexp(s.origin.z, -f.scale_exp));

  const size_t n = vertices.size();
  proj.resize(n * f.width);
  raw.resize(2 * f.width * s.nodes.size());
  internal::ResizeLarge(s.lo, s.nodes.size() * s.slab_count);
  internal::ResizeLarge(s.hi, s.nodes.size() * s.slab_count);
  constexpr size_t kGrain = 4096;
  ForChunks(exec.threads, UseThreads(exec.threads, n, 16 * kGrain), n, kGrain, [&](size_t, size_t begin, size_t end) {
    Project(vertices, begin, end, f, s.volume, s.normals, proj.data());
  });
  AllNodeRaws(s, exec.threads, proj.data(), raw.data(), f.width);
  const internal::FinishPlan& plan = wide || type == ScalarType::kFloat64 ? s.plan64 : s.plan32;
  const size_t nodes = s.nodes.size();
  const int64_t hwy_target = exec.target.scalar ? 0 : exec.target.hwy_target;
  if (m > 0 && !wide && hwy_target != 0 && m <= internal::kTreeRowsMaxDirections) {
    // One direction per lane, straight from the raw rows into the float slabs.
    const double origin[3] = {double(f.ox), double(f.oy), double(f.oz)};
    const size_t tree_blocks = (nodes + kTreeFinishBlock - 1) / kTreeFinishBlock;
    ForRange(exec.threads, UseThreads(exec.threads, nodes, 4 * kTreeFinishBlock), tree_blocks, 1, [&](size_t c) {
      std::vector<double>& scratch = ThreadFinishScratch().tree;  // grows once per thread
      scratch.resize(2 * (kTreeFinishBlock * m + 16));
      internal::FinishTreeRows(plan, origin, raw.data(), f.width, c * kTreeFinishBlock,
                               std::min(nodes, (c + 1) * kTreeFinishBlock), s.lo.data(), s.hi.data(), scratch.data(),
                               hwy_target);
    });
    return;
  }
  const size_t blocks = (nodes + kFinishBlock - 1) / kFinishBlock;
  ForRange(exec.threads, UseThreads(exec.threads, nodes, 16 * kFinishBlock), blocks, 1, [&](size_t c) {
    FinishBlock(s, plan, raw.data(), f.width, c * kFinishBlock, std::min(nodes, (c + 1) * kFinishBlock), f, wide,
                hwy_target);
  });
}

}  // namespace

void ComputeSlabVolumes(Bvh::State& s, const PointsView& vertices, const internal::Exec& exec, const Aabb& box) {
  BvhWorkspace& ws = s.workspace;
  const bool wide = s.volume.kind != BvhVolume::Kind::kAabb && internal::NeedsWidePass(box, vertices.type);
  if (vertices.type == ScalarType::kFloat32 && !wide) {
    Compute<float>(s, vertices, exec, box, ws.proj32, ws.raw32);
  } else {
    Compute<double>(s, vertices, exec, box, ws.proj64, ws.raw64);
  }
}

}  // namespace bvkit::bvh_internal
