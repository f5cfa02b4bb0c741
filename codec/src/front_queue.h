// FrontQueue: the advancing front of the connectivity stage (Lewiner et al., GEncode, section 5,
// "Traversal strategy": the front is a priority queue ordered by the volume of its cells, so
// that the normalisation of the geometric range is the largest available). Faces are keyed by
// a 64-bit monotone image of their exact squared volume; equal keys pop in push order, which
// both the encoder and the decoder reproduce, so the traversal is deterministic.
#pragma once

#include <cstdint>
#include <vector>

namespace gencode {

class FrontQueue {
 public:
  void clear() { heap_.clear(); sequence_ = 0; }
  void reserve(size_t n) { heap_.reserve(n); }
  bool empty() const { return heap_.empty(); }
  size_t size() const { return heap_.size(); }

  void push(uint64_t key, uint32_t face) {
    heap_.push_back({key, sequence_++, face});
    sift_up(heap_.size() - 1);
  }

  // The face with the largest key; among equal keys, the one pushed first.
  uint32_t pop() {
    const uint32_t face = heap_[0].face;
    heap_[0] = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) sift_down(0);
    return face;
  }

 private:
  struct Entry {
    uint64_t key;
    uint64_t sequence;
    uint32_t face;
  };
  static bool before(const Entry& a, const Entry& b) {
    return a.key != b.key ? a.key > b.key : a.sequence < b.sequence;
  }
  void sift_up(size_t i) {
    while (i > 0) {
      const size_t parent = (i - 1) / 2;
      if (!before(heap_[i], heap_[parent])) break;
      std::swap(heap_[i], heap_[parent]);
      i = parent;
    }
  }
  void sift_down(size_t i) {
    const size_t n = heap_.size();
    for (;;) {
      size_t best = i;
      const size_t l = 2 * i + 1, r = l + 1;
      if (l < n && before(heap_[l], heap_[best])) best = l;
      if (r < n && before(heap_[r], heap_[best])) best = r;
      if (best == i) return;
      std::swap(heap_[i], heap_[best]);
      i = best;
    }
  }
  std::vector<Entry> heap_;
  uint64_t sequence_ = 0;
};

}  // namespace gencode
