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

// One block for many tables whose sizes are known up front (the front's, from a header's
// counts): each table a slice of it, so that the tables together take huge pages even when none
// is 2 MiB alone. On this kind of machine a 4 KiB page fault costs microseconds, and a
// 40,000-vertex front's ten tables of 0.1 to 1.5 MB each were a fifth of its decode in faults;
// one 2 MiB fault maps 512 pages. Slices are never given back (the block goes at once); a
// table that outgrows its slice moves to memory of its own (HugePageAllocator), so sizes and
// limits stay the vector's.
class TableArena {
 public:
  TableArena() = default;
  TableArena(const TableArena&) = delete;
  TableArena& operator=(const TableArena&) = delete;
  ~TableArena() { std::free(block_); }
  // Room for `bytes` of slices (each rounded up to 64 bytes). Once only: the slices of a
  // block live as long as it does (a second call leaves the first block, and tables then take
  // memory of their own).
  // Below half a huge page the tables stay where the allocator puts them: a small front would
  // pay for zeroing 2 MiB.
  // Under AddressSanitizer neither: each table keeps its own allocation, so that an overrun
  // past one is reported instead of landing in the next slice.
  void reserve(size_t bytes) {
#if defined(__SANITIZE_ADDRESS__)
    return (void)bytes;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    return (void)bytes;
#endif
#endif
    if (block_ != nullptr || bytes < kHugePage / 2) return;
    size_ = (bytes + kHugePage - 1) & ~(kHugePage - 1);
    block_ = static_cast<unsigned char*>(std::aligned_alloc(kHugePage, size_));
    if (block_ == nullptr) throw std::bad_alloc();
    madvise(block_, size_, MADV_HUGEPAGE);  // advice: when refused, the pages are ordinary ones
  }
  void* take(size_t bytes) {
    bytes = (bytes + 63) & ~size_t(63);
    if (block_ == nullptr || bytes > size_ - used_) return nullptr;
    void* p = block_ + used_;
    used_ += bytes;
    return p;
  }
  bool owns(const void* p) const {
    const auto* q = static_cast<const unsigned char*>(p);
    return block_ != nullptr && q >= block_ && q < block_ + size_;
  }

 private:
  static constexpr size_t kHugePage = size_t(2) << 20;
  unsigned char* block_ = nullptr;
  size_t size_ = 0, used_ = 0;
};

template <class T>
struct ArenaAllocator {
  using value_type = T;
  TableArena* arena = nullptr;

  explicit ArenaAllocator(TableArena* a) : arena(a) {}
  template <class U>
  ArenaAllocator(const ArenaAllocator<U>& o) : arena(o.arena) {}

  T* allocate(size_t n) {
    if (void* p = arena->take(n * sizeof(T))) return static_cast<T*>(p);
    return HugePageAllocator<T>().allocate(n);
  }
  void deallocate(T* p, size_t n) {
    if (!arena->owns(p)) HugePageAllocator<T>().deallocate(p, n);
  }
  template <class U>
  bool operator==(const ArenaAllocator<U>& o) const {
    return arena == o.arena;
  }
  template <class U>
  bool operator!=(const ArenaAllocator<U>& o) const {
    return arena != o.arena;
  }
};

// A table whose memory is a slice of `arena` once it is reserved there (see TableArena).
template <class T>
using ArenaTable = std::vector<T, ArenaAllocator<T>>;
template <class T>
ArenaAllocator<T> arena_allocator(TableArena& arena) {
  return ArenaAllocator<T>(&arena);
}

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
// No huge pages to gain: the tables are plain vectors and the arena holds nothing.
struct TableArena {
  void reserve(size_t) {}
};
template <class T>
using ArenaTable = std::vector<T>;
template <class T>
std::allocator<T> arena_allocator(TableArena&) {
  return {};
}
}  // namespace gencode

#endif
