// Dispatch a view's runtime layout (scalar type, index list) to a loop
// templated on it, so that reference loops carry no per-point switch.
#pragma once

#include <cstdint>
#include <cstring>

#include "bvkit/points.h"

namespace bvkit::reference {

struct DirectIndex {
  size_t operator()(size_t k) const { return k; }
};
template <typename I>
struct ListIndex {
  const I* list;
  size_t operator()(size_t k) const { return static_cast<size_t>(list[k]); }
};

/// Typed access to coordinate c of the k-th point of a view.
template <typename T, typename Index>
struct TypedPoints {
  const char* base[3];
  ptrdiff_t stride;
  Index index;
  size_t size;
  T Get(size_t k, int c) const {
    // memcpy: views may be misaligned (packed doubles at a 4-byte offset), where
    // a dereference is undefined behaviour (UBSan); it compiles to one load.
    T v;
    std::memcpy(&v, base[c] + static_cast<ptrdiff_t>(index(k)) * stride, sizeof(T));
    return v;
  }
  size_t BufferIndex(size_t k) const { return index(k); }
};

/// Calls f(TypedPoints<T, Index>) for the view's scalar type and indexing.
template <typename F>
decltype(auto) Visit(const PointsView& v, F&& f) {
  auto with_type = [&](auto tag) -> decltype(auto) {
    using T = decltype(tag);
    const char* b[3] = {static_cast<const char*>(v.base[0]), static_cast<const char*>(v.base[1]),
                        static_cast<const char*>(v.base[2])};
    switch (v.index_type) {
      case IndexType::kUint32:
        return f(TypedPoints<T, ListIndex<uint32_t>>{
            {b[0], b[1], b[2]}, v.stride, {static_cast<const uint32_t*>(v.indices)}, v.size()});
      case IndexType::kInt64:
        return f(TypedPoints<T, ListIndex<int64_t>>{
            {b[0], b[1], b[2]}, v.stride, {static_cast<const int64_t*>(v.indices)}, v.size()});
      default: return f(TypedPoints<T, DirectIndex>{{b[0], b[1], b[2]}, v.stride, {}, v.size()});
    }
  };
  return v.type == ScalarType::kFloat32 ? with_type(float{}) : with_type(double{});
}

}  // namespace bvkit::reference
