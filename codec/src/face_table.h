// FaceTable: the (n-1)-faces of a simplicial complex, identified by their vertex sets. An
// open-addressing hash table over flat arrays: no allocation per face, ids in creation order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace gencode {

class FaceTable {
 public:
  // Faces of `face_size` vertices; `expected` faces (a hint, the table grows as needed).
  void reset(uint32_t face_size, size_t expected) {
    k_ = face_size;
    count_ = 0;
    vertices_.clear();
    vertices_.reserve(expected * k_);
    size_t cap = 16;
    while (cap < expected * 2) cap <<= 1;
    slots_.assign(cap, kEmpty);
  }

  // The id of the face with these vertices (any order; `sorted` receives them sorted), created
  // when new; `created` says which.
  uint32_t find_or_insert(const uint32_t* face, uint32_t* sorted, bool& created) {
    std::copy(face, face + k_, sorted);
    std::sort(sorted, sorted + k_);
    if ((count_ + 1) * 2 > slots_.size()) grow();
    size_t i = hash(sorted) & (slots_.size() - 1);
    while (slots_[i] != kEmpty) {
      if (std::equal(sorted, sorted + k_, vertices_.data() + size_t(slots_[i]) * k_)) {
        created = false;
        return slots_[i];
      }
      i = (i + 1) & (slots_.size() - 1);
    }
    created = true;
    slots_[i] = count_;
    vertices_.insert(vertices_.end(), sorted, sorted + k_);
    return count_++;
  }

  // The id of the face with these sorted vertices, or UINT32_MAX.
  uint32_t find_sorted(const uint32_t* sorted) const {
    size_t i = hash(sorted) & (slots_.size() - 1);
    while (slots_[i] != kEmpty) {
      if (std::equal(sorted, sorted + k_, vertices_.data() + size_t(slots_[i]) * k_)) return slots_[i];
      i = (i + 1) & (slots_.size() - 1);
    }
    return kEmpty;
  }

  uint32_t size() const { return count_; }
  const uint32_t* sorted_vertices(uint32_t face) const { return vertices_.data() + size_t(face) * k_; }

 private:
  static constexpr uint32_t kEmpty = 0xFFFFFFFFu;
  size_t hash(const uint32_t* v) const {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (uint32_t i = 0; i < k_; ++i) h = (h ^ v[i]) * 0xFF51AFD7ED558CCDull;
    return size_t(h ^ (h >> 29));
  }
  void grow() {
    std::vector<uint32_t> old;
    old.swap(slots_);
    slots_.assign(old.size() * 2, kEmpty);
    for (uint32_t id : old) {
      if (id == kEmpty) continue;
      size_t i = hash(vertices_.data() + size_t(id) * k_) & (slots_.size() - 1);
      while (slots_[i] != kEmpty) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = id;
    }
  }
  uint32_t k_ = 0, count_ = 0;
  std::vector<uint32_t> vertices_;
  std::vector<uint32_t> slots_;
};

}  // namespace gencode
