// The WebAssembly modules' allocator (linked with -sMALLOC=none, web/CMakeLists.txt): an arena
// that gc_input (gencode_wasm.cpp) empties at the start of each call, since nothing the decoder
// allocates outlives the call but its outputs, which the glue copies out before the next one.
// malloc is a bump of a pointer; free gives back only the last block (a vector's scratch freed in
// turn), realloc grows the last block in place. Against emmalloc: no free lists to search, no
// block merging (an allocation and a free were about a twentieth of a small stream's decode in
// node), and a few hundred bytes less code; the price is that the blocks freed in the middle of a
// decode stay used until its end (the high-water mark of a decode: at most 2.6 times its peak on
// the corpus, the attribute-heavy assets, and the same on the large surfaces).
#include <cstddef>
#include <cstdint>
#include <cstring>

extern "C" char __heap_base;

namespace {
// 16: alignof(max_align_t) in wasm32; each block is preceded by 16 bytes that hold its size.
constexpr size_t kAlign = 16;
uint8_t* g_begin = nullptr;  // the arena's first byte (16-aligned)
uint8_t* g_top = nullptr;    // its first free byte
uint8_t* g_end = nullptr;    // the end of the memory
uint8_t* g_last = nullptr;   // the last block handed out (its payload), null after a free of it

size_t& block_size(void* p) { return *reinterpret_cast<size_t*>(static_cast<uint8_t*>(p) - kAlign); }

// Makes room for `n` more bytes at g_top; false when the memory cannot grow so far.
bool room(size_t n) {
  if (!g_begin) {
    // From the linker's heap start to the end of the memory.
    const uintptr_t b = (reinterpret_cast<uintptr_t>(&__heap_base) + kAlign - 1) & ~uintptr_t(kAlign - 1);
    g_begin = g_top = reinterpret_cast<uint8_t*>(b);
    g_end = reinterpret_cast<uint8_t*>(__builtin_wasm_memory_size(0) * 65536);
  }
  if (n <= size_t(g_end - g_top)) return true;
  // Grown by at least a quarter of what it has, so that the memory grows a few times only.
  size_t more = n - size_t(g_end - g_top);
  const size_t quarter = size_t(g_end - g_begin) / 4;
  if (more < quarter) more = quarter;
  // In pages; the memory stays below 4 GB, whose end a 32-bit pointer cannot hold.
  more = more / 65536 + 1;
  if (more > 65535 - __builtin_wasm_memory_size(0) || __builtin_wasm_memory_grow(0, more) == size_t(-1)) return false;
  g_end += more * 65536;
  return true;
}
}  // namespace

// Empties the arena (gc_input, before a new call).
void arena_reset() { g_top = g_begin, g_last = nullptr; }

extern "C" {

void* malloc(size_t n) {
  if (n > SIZE_MAX - 2 * kAlign) return nullptr;
  const size_t total = kAlign + ((n + kAlign - 1) & ~(kAlign - 1));
  if (!room(total)) return nullptr;
  uint8_t* p = g_top + kAlign;
  g_top += total;
  block_size(p) = n;
  return g_last = p;
}

void free(void* p) {
  if (p && p == g_last) g_top = static_cast<uint8_t*>(p) - kAlign, g_last = nullptr;
}

void* calloc(size_t count, size_t size) {
  if (size && count > SIZE_MAX / size) return nullptr;
  void* p = malloc(count * size);
  if (p) std::memset(p, 0, count * size);
  return p;
}

void* realloc(void* p, size_t n) {
  if (!p) return malloc(n);
  const size_t old = block_size(p);
  if (p == g_last) {
    const size_t total = (n + kAlign - 1) & ~(kAlign - 1), have = size_t(g_top - static_cast<uint8_t*>(p));
    if (n <= SIZE_MAX - kAlign && (total <= have || room(total - have))) {
      g_top = static_cast<uint8_t*>(p) + total;
      block_size(p) = n;
      return p;
    }
    return nullptr;
  }
  void* q = malloc(n);
  if (q) std::memcpy(q, p, old < n ? old : n);
  return q;
}

// Alignments above 16 (none in the codec): a block large enough to hold an aligned one.
void* aligned_alloc(size_t alignment, size_t n) {
  if (alignment <= kAlign) return malloc(n);
  if (n > SIZE_MAX - alignment) return nullptr;
  uint8_t* p = static_cast<uint8_t*>(malloc(n + alignment));
  if (!p) return nullptr;
  uint8_t* q = reinterpret_cast<uint8_t*>((reinterpret_cast<uintptr_t>(p) + alignment - 1) & ~(alignment - 1));
  if (q != p) block_size(q) = n, g_last = nullptr;
  return q;
}
void* memalign(size_t alignment, size_t n) { return aligned_alloc(alignment, n); }
int posix_memalign(void** out, size_t alignment, size_t n) {
  void* p = aligned_alloc(alignment, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}

}  // extern "C"
