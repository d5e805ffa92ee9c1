// The byte form of a Bvh (docs/bvh.md, "File format"): a header with magic,
// version and sizes, the arrays, and an FNV-1a checksum of everything before
// it. The loader checks the sizes before reading, the checksum, and then the
// structure itself (child indices, ranges, permutation, face indices, bound
// order), so a file that passes describes a valid tree: no later query can
// read out of bounds because of a crafted file.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "base/fnv1a.h"
#include "bvh/bvh_state.h"
#include "bvkit/bvh.h"
#include "bvkit/errors.h"

namespace bvkit {
namespace {

constexpr char kMagic[8] = {'B', 'V', 'K', 'I', 'T', 'B', 'V', 'H'};
constexpr uint32_t kVersion = 1;

class Writer {
 public:
  template <typename T>
  void Put(const T& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
  template <typename T>
  void PutArray(const std::vector<T>& v) {
    Put<uint64_t>(v.size());
    const auto* p = reinterpret_cast<const uint8_t*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(T));
  }
  std::vector<uint8_t> out;
};

class Reader {
 public:
  Reader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, data_ + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <typename T>
  void GetArray(std::vector<T>& v, uint64_t expected, const char* what) {
    const uint64_t n = Get<uint64_t>();
    if (n != expected) {
      throw InputError(std::string("not a valid bvkit BVH: ") + what + " has " + std::to_string(n) +
                       " entries, expected " + std::to_string(expected));
    }
    if (n > (size_ - at_) / sizeof(T)) Need(size_ + 1);
    v.resize(n);
    if (n != 0) std::memcpy(v.data(), data_ + at_, n * sizeof(T));  // an empty vector's data() may be null
    at_ += n * sizeof(T);
  }
  size_t at() const { return at_; }

 private:
  void Need(size_t bytes) const {
    if (bytes > size_ - at_) throw InputError("not a valid bvkit BVH: the data is truncated");
  }
  const uint8_t* data_;
  size_t size_, at_ = 0;
};

[[noreturn]] void Corrupt(const std::string& what) { throw InputError("not a valid bvkit BVH: " + what); }

/// The structure a loaded tree must have for every accessor and query to be safe.
void CheckStructure(const Bvh::State& s) {
  const size_t n = s.nodes.size(), m = s.primitives.size();
  if (n == 0 || m == 0) Corrupt("no nodes");
  if (s.nodes[0].first != 0 || s.nodes[0].count != m) Corrupt("the root does not hold every primitive");
  for (size_t i = 0; i < n; ++i) {
    const BvhNode& node = s.nodes[i];
    if (node.count == 0 || size_t(node.first) + node.count > m) Corrupt("node " + std::to_string(i) + "'s range");
    if (node.leaf()) {
      if (node.count > s.leaf_size) Corrupt("leaf " + std::to_string(i) + " exceeds the leaf size");
      continue;
    }
    if (i + 1 >= n || node.right <= i + 1 || node.right >= n) Corrupt("node " + std::to_string(i) + "'s children");
    const BvhNode& l = s.nodes[i + 1];
    const BvhNode& r = s.nodes[node.right];
    if (l.first != node.first || size_t(l.first) + l.count != r.first || l.count + r.count != node.count) {
      Corrupt("node " + std::to_string(i) + "'s children do not split its range");
    }
  }
  // Depth-first order: the left subtree ends where the right one starts.
  for (size_t i = 0; i < n; ++i) {
    if (!s.nodes[i].leaf() && s.SubtreeEnd(i + 1) != s.nodes[i].right) Corrupt("nodes are not in depth-first order");
  }
  std::vector<uint8_t> seen(m, 0);
  for (uint32_t p : s.primitives) {
    if (p >= m || seen[p]) Corrupt("the primitive order is not a permutation");
    seen[p] = 1;
  }
  for (uint32_t v : s.faces) {
    if (v >= s.vertex_count) Corrupt("a face index is out of range");
  }
  if (!s.triangles && s.vertex_count != m) Corrupt("a point tree's vertex count");
  for (size_t k = 0; k < s.lo.size(); ++k) {
    if (!(s.lo[k] <= s.hi[k])) Corrupt("a node's bounds are not ordered");
  }
}

}  // namespace

std::vector<uint8_t> Bvh::ToBytes() const {
  const State& s = *state_;
  Writer w;
  for (char c : kMagic) w.Put(c);
  w.Put(kVersion);
  w.Put<uint8_t>(static_cast<uint8_t>(s.volume.kind));
  w.Put<uint8_t>(static_cast<uint8_t>(s.split));
  w.Put<uint8_t>(s.triangles ? 1 : 0);
  w.Put<uint8_t>(static_cast<uint8_t>(s.volume.sphere));
  w.Put<uint8_t>(static_cast<uint8_t>(s.volume.obb));
  w.Put<int32_t>(s.volume.k);
  w.Put<uint64_t>(s.leaf_size);
  w.Put<uint64_t>(s.vertex_count);
  w.Put<uint64_t>(s.primitives.size());
  w.Put<uint64_t>(s.nodes.size());
  w.Put<uint64_t>(s.slab_count);
  w.PutArray(s.volume.normals);
  w.Put(s.origin);
  w.PutArray(s.nodes);
  w.PutArray(s.primitives);
  w.PutArray(s.faces);
  w.PutArray(s.lo);
  w.PutArray(s.hi);
  w.PutArray(s.spheres);
  w.PutArray(s.obbs);
  w.Put<uint64_t>(internal::Fnv1a(w.out.data(), w.out.size()));
  return std::move(w.out);
}

Bvh Bvh::FromBytes(const uint8_t* data, size_t size) {
  if (data == nullptr || size < sizeof(kMagic) + 4 || std::memcmp(data, kMagic, sizeof(kMagic)) != 0) {
    throw InputError("not a bvkit BVH file (no BVKITBVH header)");
  }
  if (size < sizeof(kMagic) + 12) throw InputError("not a valid bvkit BVH: the data is truncated");
  uint64_t stored;
  std::memcpy(&stored, data + size - 8, 8);
  Reader r(data, size - 8);
  for (size_t i = 0; i < sizeof(kMagic); ++i) r.Get<char>();
  const uint32_t version = r.Get<uint32_t>();
  if (version != kVersion) {
    throw InputError("bvkit BVH format version " + std::to_string(version) + " is not supported (this bvkit reads " +
                     std::to_string(kVersion) + ")");
  }
  if (internal::Fnv1a(data, size - 8) != stored) Corrupt("the checksum does not match (truncated or corrupted)");
  Bvh tree;
  State& s = *tree.state_;
  const uint8_t kind = r.Get<uint8_t>(), split = r.Get<uint8_t>(), triangles = r.Get<uint8_t>();
  const uint8_t sphere = r.Get<uint8_t>(), obb = r.Get<uint8_t>();
  if (kind > 3 || split > 1 || triangles > 1 || sphere > uint8_t(SphereMethod::kExact) ||
      obb > uint8_t(ObbMethod::kAabb)) {
    Corrupt("unknown volume, split or primitive kind");
  }
  s.volume.kind = static_cast<BvhVolume::Kind>(kind);
  s.split = static_cast<BvhSplit>(split);
  s.triangles = triangles == 1;
  s.volume.sphere = static_cast<SphereMethod>(sphere);
  s.volume.obb = static_cast<ObbMethod>(obb);
  s.volume.k = r.Get<int32_t>();
  s.leaf_size = r.Get<uint64_t>();
  s.vertex_count = r.Get<uint64_t>();
  const uint64_t m = r.Get<uint64_t>(), n = r.Get<uint64_t>(), slabs = r.Get<uint64_t>();
  if (s.leaf_size == 0 || m == 0 || m > (uint64_t{1} << 31) || n > 2 * m || n == 0) Corrupt("sizes");
  const uint64_t normal_count = r.Get<uint64_t>();
  if (normal_count > 4096) Corrupt("normal count");
  s.volume.normals.resize(normal_count);
  for (auto& v : s.volume.normals) v = r.Get<Vec3>();
  s.origin = r.Get<Vec3>();
  const bool slab_tree = s.volume.kind == BvhVolume::Kind::kAabb || s.volume.kind == BvhVolume::Kind::kKdop;
  // The volume set-up: normals validated by NormalSet itself.
  try {
    if (s.volume.kind == BvhVolume::Kind::kAabb) {
      s.normals = NormalSet::Fixed(6);
      s.slab_count = 3;
    } else if (s.volume.kind == BvhVolume::Kind::kKdop) {
      if (s.volume.k == 0) {
        if (s.volume.normals.empty()) Corrupt("a custom k-DOP without normals");
        s.normals = NormalSet::Custom(s.volume.normals.data(), s.volume.normals.size());
      } else {
        if (!s.volume.normals.empty()) Corrupt("a fixed k-DOP with normals");
        s.normals = NormalSet::Fixed(s.volume.k);
      }
      s.slab_count = s.normals.size();
      s.plan32 = internal::MakeFinishPlan(s.normals, ScalarType::kFloat32);
      s.plan64 = internal::MakeFinishPlan(s.normals, ScalarType::kFloat64);
    }
  } catch (const InputError& e) { Corrupt(e.what()); }
  if (slab_tree) s.slab_normals = s.normals.unit();
  if (slabs != s.slab_count) Corrupt("slab count");
  r.GetArray(s.nodes, n, "nodes");
  r.GetArray(s.primitives, m, "primitives");
  r.GetArray(s.faces, s.triangles ? 3 * m : 0, "faces");
  r.GetArray(s.lo, slab_tree ? n * s.slab_count : 0, "lo");
  r.GetArray(s.hi, slab_tree ? n * s.slab_count : 0, "hi");
  r.GetArray(s.spheres, s.volume.kind == BvhVolume::Kind::kSphere ? n : 0, "spheres");
  r.GetArray(s.obbs, s.volume.kind == BvhVolume::Kind::kObb ? n : 0, "obbs");
  if (r.at() != size - 8) Corrupt("trailing bytes");
  CheckStructure(s);
  return tree;
}

}  // namespace bvkit
