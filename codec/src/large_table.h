// LargeTable: a std::vector whose big allocations ask the kernel for transparent huge pages.
// The mixed method's front keeps several tables of tens to hundreds of bytes a vertex, read at
// addresses that jump (a hashed search grid, edges by vertex): at 10^7 triangles they exceed the
// TLB's reach many times over, and on 4 KiB pages every first touch is a page fault (a third of
// a 10^7-triangle decode was in the kernel's fault path). Allocations of 2 MiB or more are
// aligned to 2 MiB and marked MADV_HUGEPAGE, so one fault maps 2 MiB and one TLB entry covers
// it. Only where the memory comes from changes: contents, sizes and limits are the vector's.
// Elsewhere than Linux (WebAssembly included) it is std::vector itself.
#pragma once

#include <vector>

#if defined(__linux__) && !defined(__EMSCRIPTEN__)
#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

namespace gencode {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kHugePage = size_t(2) << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    if (n < kHugePage / sizeof(T)) return std::allocator<T>().allocate(n);
    const size_t bytes = (n * sizeof(T) + kHugePage - 1) & ~(kHugePage - 1);
    void* p = std::aligned_alloc(kHugePage, bytes);
    if (p == nullptr) throw std::bad_alloc();
    madvise(p, bytes, MADV_HUGEPAGE);  // advice: when refused, the pages are ordinary ones
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    if (n < kHugePage / sizeof(T)) return std::allocator<T>().deallocate(p, n);
    std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const {
    return false;
  }
};

template <class T>
using LargeTable = std::vector<T, HugePageAllocator<T>>;

}  // namespace gencode

#else

namespace gencode {
// The plain vector: no second instantiation of the vector operations (the WebAssembly decoder's
// code size).
template <class T>
using LargeTable = std::vector<T>;
}  // namespace gencode

#endif
