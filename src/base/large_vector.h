// LargeVector: the hierarchy build's big arrays (a few bytes to a few dozen
// per primitive), allocated so that filling them in parallel is parallel.
//
// A std::vector's resize writes every element on the calling thread, and the
// first write to each 4 KiB page is a page fault: for a 1.3M-triangle tree,
// tens of milliseconds that no second thread could share. The allocator
// below leaves trivial elements uninitialised on resize (the parallel loops
// that fill them touch their pages first, on their own threads) and asks
// Linux for huge pages over large blocks (one fault per 2 MiB). Use it only
// for arrays whose every element is written before it is read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace bvkit::internal {

/// A hint to back the 2 MiB-aligned interior of [p, p + bytes) with huge
/// pages; blocks under 4 MiB are left alone. Changes nothing else.
inline void AdviseHugePages(void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  if (bytes < 2 * kHuge) return;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

/// std::allocator with huge pages for large blocks and default (for trivial
/// types: no) initialisation of the elements a resize adds.
template <typename T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() = default;
  template <typename U>
  LargeAllocator(const LargeAllocator<U>&) noexcept {}

  T* allocate(size_t n) {
    T* p = std::allocator<T>().allocate(n);
    AdviseHugePages(p, n * sizeof(T));
    return p;
  }
  void deallocate(T* p, size_t n) noexcept { std::allocator<T>().deallocate(p, n); }

  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <typename T, typename U>
bool operator==(const LargeAllocator<T>&, const LargeAllocator<U>&) {
  return true;
}
template <typename T, typename U>
bool operator!=(const LargeAllocator<T>&, const LargeAllocator<U>&) {
  return false;
}

template <typename T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

/// v.resize(n) for the arrays that stay std::vector (a public accessor returns
/// them): huge pages for a new large block; resize still zeroes it.
template <typename T, typename A>
void ResizeLarge(std::vector<T, A>& v, size_t n) {
  if (n > v.capacity()) {
    v.reserve(n);
    AdviseHugePages(v.data(), n * sizeof(T));
  }
  v.resize(n);
}

}  // namespace bvkit::internal
