// SmallBuffer: scratch space that lives on the stack when it is small.
#pragma once

#include <cstddef>
#include <vector>

namespace bvkit::internal {

/// n elements of T, in the object itself when n <= kInline, else on the
/// heap. For the small solves that run once per call (EPOS's initial sphere
/// on the 6 to 98 extremal points), where heap allocations were a visible
/// part of the cost (docs/tuning.md).
template <typename T, size_t kInline>
class SmallBuffer {
 public:
  explicit SmallBuffer(size_t n) : size_(n) {
    if (n > kInline) heap_.resize(n);
  }
  SmallBuffer(const SmallBuffer&) = delete;
  SmallBuffer& operator=(const SmallBuffer&) = delete;

  T* data() { return size_ > kInline ? heap_.data() : inline_; }
  const T* data() const { return size_ > kInline ? heap_.data() : inline_; }
  size_t size() const { return size_; }
  T& operator[](size_t i) { return data()[i]; }
  const T& operator[](size_t i) const { return data()[i]; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }

 private:
  size_t size_;
  T inline_[kInline];
  std::vector<T> heap_;
};

}  // namespace bvkit::internal
