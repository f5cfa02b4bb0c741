// FaceTable: the (n-1)-faces of a simplicial complex, identified by their vertex sets. An
// open-addressing hash table over flat arrays: no allocation per face, ids in creation order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "exact/int128.h"

namespace gencode {

// v += p[0, n): for the short runs of cells and faces, without insert()'s library call.
template <class T>
inline void append(std::vector<T>& v, const T* p, size_t n) {
  for (size_t i = 0; i < n; ++i) v.push_back(p[i]);
}

class FaceTable {
 public:
  // Faces of `face_size` vertices; `expected` faces (a hint, the table grows as needed). With
  // vertex_count (the vertices numbered in a spatial order, as the kd-tree's are), a face's
  // first slots are near its smallest vertex's share of the table, so that the faces of nearby
  // vertices share cache lines.
  void reset(uint32_t face_size, size_t expected, size_t vertex_count = 0) {
    k_ = face_size;
    count_ = 0;
    vertex_count_ = vertex_count;
    vertices_.clear();
    vertices_.reserve(expected * k_);
    size_t cap = 16;
    while (cap * 3 < expected * 4) cap <<= 1;  // a load of at most 3/4 (see full())
    slots_.assign(cap, kEmptySlot);
    set_spread();
  }

  // The id of the face with these vertices (any order; `sorted` receives them sorted), created
  // when new; `created` says which.
  uint32_t find_or_insert(const uint32_t* face, uint32_t* sorted, bool& created) {
    return find_or_insert_sorted(sorted, prepare(face, sorted), created);
  }
  // K: the face size when known at compile time (0: face_size at run time), here and below.

  // The first half of find_or_insert: sorts face into `sorted`, returns its hash and prefetches
  // its slot, so that a cell's faces can be looked up with their cache misses overlapped.
  template <uint32_t K = 0>
  uint64_t prepare(const uint32_t* face, uint32_t* sorted) const {
    const uint32_t k = K ? K : k_;
    if (k == 2) {  // the edges of triangles: no library call for two values
      sorted[0] = std::min(face[0], face[1]);
      sorted[1] = std::max(face[0], face[1]);
    } else {
      std::copy(face, face + k, sorted);
      std::sort(sorted, sorted + k);
    }
    const uint64_t h = hash<K>(sorted);
    __builtin_prefetch(slots_.data() + (spread_ ? local_home(sorted) : h & (slots_.size() - 1)));
    return h;
  }

  // The second half: h = prepare(...) for these sorted vertices.
  template <uint32_t K = 0>
  uint32_t find_or_insert_sorted(const uint32_t* sorted, uint64_t h, bool& created) {
    if (full()) grow();
    size_t i = 0;
    const uint32_t id = probe<K>(sorted, h, i);
    if (id != kEmpty) {
      created = false;
      return id;
    }
    created = true;
    slots_[i] = slot(h, count_);
    append(vertices_, sorted, K ? K : k_);
    return count_++;
  }

  // The id of the face with these sorted vertices, or UINT32_MAX.
  uint32_t find_sorted(const uint32_t* sorted) const {
    const uint64_t h = hash(sorted);
    size_t i = 0;
    return probe(sorted, h, i);
  }

  uint32_t size() const { return count_; }
  const uint32_t* sorted_vertices(uint32_t face) const { return vertices_.data() + size_t(face) * k_; }

 private:
  // Linear probing up to a load of 3/4 (about 2.5 probes to find a face, 8.5 to find a slot
  // for a new one, nearly all in one or two cache lines): half the memory of a 1/2 load, whose
  // first touch (page faults) and cache misses cost more than the probes.
  bool full() const { return (size_t(count_) + 1) * 4 > slots_.size() * 3; }
  static constexpr uint32_t kEmpty = 0xFFFFFFFFu;
  static constexpr uint64_t kEmptySlot = ~uint64_t(0);
  // A slot holds a face id (low 32 bits) and the high 32 bits of its hash, so that probing
  // compares vertex lists only when the hashes agree.
  static uint64_t slot(uint64_t h, uint32_t id) { return (h & 0xFFFFFFFF00000000ull) | id; }
  template <uint32_t K = 0>
  uint64_t hash(const uint32_t* v) const {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (uint32_t i = 0; i < (K ? K : k_); ++i) h = (h ^ v[i]) * 0xFF51AFD7ED558CCDull;
    return h ^ (h >> 29);
  }
  template <uint32_t K = 0>
  bool same(const uint32_t* sorted, uint32_t id) const {
    const uint32_t k = K ? K : k_;
    const uint32_t* v = vertices_.data() + size_t(id) * k;
    for (uint32_t j = 0; j < k; ++j)
      if (v[j] != sorted[j]) return false;
    return true;
  }
  // With a spread, a face's slot is the first free one of the kLocalProbes from its local home,
  // or else (those all taken) the first free one from its hash's slot; without, the latter.
  // Slots are never freed, so a lookup that meets a free slot in the local run ends there, and
  // one that does not goes on from the hash's slot. A stream that piles faces on one vertex
  // (flooding) costs at most kLocalProbes extra probes per lookup: the rest is plain hashing.
  static constexpr uint32_t kLocalProbes = 16;
  void set_spread() {
    // local_home(v) = v * cap / vertex_count (below cap for v < vertex_count), in 32.32 fixed
    // point; clamped to 64 bits, as any spread gives correct lookups (only locality needs it).
    const u128 spread = vertex_count_ ? (u128(slots_.size()) << 32) / vertex_count_ : 0;
    spread_ = spread >> 64 ? ~uint64_t(0) : uint64_t(spread);
  }
  size_t local_home(const uint32_t* sorted) const {
    return size_t((u128(sorted[0]) * spread_) >> 32) & (slots_.size() - 1);
  }
  // The id of the face, or kEmpty with i at the free slot where it would go.
  template <uint32_t K = 0>
  uint32_t probe(const uint32_t* sorted, uint64_t h, size_t& i) const {
    const uint64_t tag = h & 0xFFFFFFFF00000000ull;
    if (spread_) {
      i = local_home(sorted);
      for (uint32_t step = 0; step < kLocalProbes; ++step, i = (i + 1) & (slots_.size() - 1)) {
        const uint64_t s = slots_[i];
        if (s == kEmptySlot) return kEmpty;
        if ((s & 0xFFFFFFFF00000000ull) == tag && same<K>(sorted, uint32_t(s))) return uint32_t(s);
      }
    }
    for (i = h & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
      const uint64_t s = slots_[i];
      if (s == kEmptySlot) return kEmpty;
      if ((s & 0xFFFFFFFF00000000ull) == tag && same<K>(sorted, uint32_t(s))) return uint32_t(s);
    }
  }
  void grow() {
    slots_.assign(slots_.size() * 2, kEmptySlot);
    set_spread();
    for (uint32_t id = 0; id < count_; ++id) {  // faces are distinct: probe finds each one's free slot
      const uint32_t* v = vertices_.data() + size_t(id) * k_;
      const uint64_t h = hash(v);
      size_t i = 0;
      probe(v, h, i);
      slots_[i] = slot(h, id);
    }
  }
  uint32_t k_ = 0, count_ = 0;
  size_t vertex_count_ = 0;
  uint64_t spread_ = 0;
  std::vector<uint32_t> vertices_;
  std::vector<uint64_t> slots_;
};

}  // namespace gencode
