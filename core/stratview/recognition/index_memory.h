// Internal (not installed): the allocator of the invariant index's large arrays
// (index_internal.h).
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace stratview {
namespace index_internal {
// The allocator of the index's large arrays (codes, boxes): on Linux, blocks of ≥ 4 MiB are
// aligned to 2 MiB and marked MADV_HUGEPAGE, so that transparent huge pages back them where the
// system allows it ("madvise" or "always"): a look-up at 10⁷ codes touches ≈ 85 scattered 4 KiB
// pages, each a page-table walk. Elsewhere, and for smaller blocks, plain operator new.
template <class T>
struct LargeAllocator {
  using value_type = T;
  static constexpr size_t kHuge = size_t{2} << 20, kThreshold = size_t{4} << 20;
  LargeAllocator() = default;
  template <class U>
  LargeAllocator(const LargeAllocator<U>&) {}  // NOLINT: allocator conversion
  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kThreshold) {
      const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
      void* p = std::aligned_alloc(kHuge, rounded);
      if (p == nullptr) throw std::bad_alloc();
      madvise(p, rounded, MADV_HUGEPAGE);  // advice only: no error is fatal
      return static_cast<T*>(p);
    }
#endif
    return static_cast<T*>(::operator new(bytes));
  }
  void deallocate(T* p, size_t n) {
#if defined(__linux__)
    if (n * sizeof(T) >= kThreshold) return std::free(p);
#endif
    ::operator delete(p);
  }
  template <class U>
  bool operator==(const LargeAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const LargeAllocator<U>&) const {
    return false;
  }
};
template <class T>
using LargeVector = std::vector<T, LargeAllocator<T>>;
}  // namespace index_internal
}  // namespace stratview
