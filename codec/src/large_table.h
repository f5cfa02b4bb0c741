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
#include <cstdint>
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

// A plain std::vector (an API's output) resized to n with huge pages where it can have them:
// reserved first, the 2 MiB-aligned part of its buffer marked MADV_HUGEPAGE, then filled. On
// this kind of machine a 4 KiB page fault costs microseconds: a 10^7-triangle decode's outputs
// (cells, grid coordinates, positions: 240 MB) were 60,000 of them.
template <class V>
void resize_with_huge_pages(V& v, size_t n) {
  constexpr size_t kHugePage = size_t(2) << 20;
  if (v.capacity() < n && n * sizeof(typename V::value_type) >= 2 * kHugePage) {
    v.reserve(n);
    const uintptr_t begin = reinterpret_cast<uintptr_t>(v.data());
    const uintptr_t end = begin + n * sizeof(typename V::value_type);
    const uintptr_t first = (begin + kHugePage - 1) & ~uintptr_t(kHugePage - 1), last = end & ~uintptr_t(kHugePage - 1);
    if (first < last) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);  // advice only
  }
  v.resize(n);
}

}  // namespace gencode

#else

namespace gencode {
// The plain vector: no second instantiation of the vector operations (the WebAssembly decoder's
// code size).
template <class T>
using LargeTable = std::vector<T>;
template <class V>
void resize_with_huge_pages(V& v, size_t n) {
  v.resize(n);
}
}  // namespace gencode

#endif
