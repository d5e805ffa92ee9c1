// PointsView: a read-only view of the caller's points, never copied.
//
// One description covers every layout a caller has: packed xyz, an
// interleaved vertex buffer (position first, normals and UVs after it), three
// separate arrays (SoA), and any numpy (n, 3) array with arbitrary strides.
// Coordinate c of point i lives at  base[c] + i * stride  bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace bvkit {

enum class ScalarType : uint8_t { kFloat32, kFloat64 };
enum class IndexType : uint8_t { kNone, kUint32, kInt64 };

struct PointsView {
  const void* base[3] = {nullptr, nullptr, nullptr};  ///< x, y, z of point 0
  size_t count = 0;                                   ///< number of points in the buffer
  ptrdiff_t stride = 0;                               ///< bytes from point i to point i+1
  ScalarType type = ScalarType::kFloat32;
  /// Optional subset: when set, the view holds points[indices[0..index_count)].
  const void* indices = nullptr;
  size_t index_count = 0;
  IndexType index_type = IndexType::kNone;

  /// Number of points the algorithms see (index_count with an index list).
  size_t size() const { return index_type == IndexType::kNone ? count : index_count; }
  bool indexed() const { return index_type != IndexType::kNone; }
  size_t ScalarSize() const { return type == ScalarType::kFloat32 ? 4 : 8; }

  /// Position in the buffer of the k-th point the algorithms see.
  size_t BufferIndex(size_t k) const {
    switch (index_type) {
      case IndexType::kUint32: return static_cast<const uint32_t*>(indices)[k];
      case IndexType::kInt64: return static_cast<size_t>(static_cast<const int64_t*>(indices)[k]);
      default: return k;
    }
  }
  /// Coordinate c (0..2) of buffer point i, widened exactly to double.
  double Coord(size_t i, int c) const {
    const char* p = static_cast<const char*>(base[c]) + static_cast<ptrdiff_t>(i) * stride;
    // memcpy: any alignment is allowed (a dereference of a misaligned double is UB).
    if (type == ScalarType::kFloat32) {
      float f;
      std::memcpy(&f, p, sizeof f);
      return static_cast<double>(f);
    }
    double d;
    std::memcpy(&d, p, sizeof d);
    return d;
  }

  /// Interleaved xyz (packed when stride == 3 * sizeof(T), else a vertex buffer).
  static PointsView Interleaved(const float* xyz, size_t n, ptrdiff_t stride_bytes = 12) {
    return Make(xyz, xyz + 1, xyz + 2, n, stride_bytes, ScalarType::kFloat32);
  }
  static PointsView Interleaved(const double* xyz, size_t n, ptrdiff_t stride_bytes = 24) {
    return Make(xyz, xyz + 1, xyz + 2, n, stride_bytes, ScalarType::kFloat64);
  }
  /// Three separate, contiguous coordinate arrays.
  static PointsView Soa(const float* x, const float* y, const float* z, size_t n) {
    return Make(x, y, z, n, sizeof(float), ScalarType::kFloat32);
  }
  static PointsView Soa(const double* x, const double* y, const double* z, size_t n) {
    return Make(x, y, z, n, sizeof(double), ScalarType::kFloat64);
  }
  /// The same view restricted to points[indices[0..m)]; indices are not copied.
  PointsView WithIndices(const uint32_t* idx, size_t m) const {
    PointsView v = *this;
    v.indices = idx, v.index_count = m, v.index_type = IndexType::kUint32;
    return v;
  }
  PointsView WithIndices(const int64_t* idx, size_t m) const {
    PointsView v = *this;
    v.indices = idx, v.index_count = m, v.index_type = IndexType::kInt64;
    return v;
  }

 private:
  static PointsView Make(const void* x, const void* y, const void* z, size_t n, ptrdiff_t stride, ScalarType t) {
    PointsView v;
    v.base[0] = x, v.base[1] = y, v.base[2] = z;
    v.count = n, v.stride = stride, v.type = t;
    return v;
  }
};

}  // namespace bvkit
