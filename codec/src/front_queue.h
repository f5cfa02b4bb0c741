// FrontQueue: the advancing front of the connectivity stage (Lewiner et al., GEncode, section 5,
// "Traversal strategy": the front is a priority queue ordered by the volume of its cells, so
// that the normalisation of the geometric range is the largest available). Faces are keyed by
// a 64-bit monotone image of their exact squared volume; equal keys pop in push order, which
// both the encoder and the decoder reproduce, so the traversal is deterministic. Faces are
// pushed in increasing id order (when they are created), so push order is id order: the heap
// entries are just (key, face), 16 bytes, and sift with a hole instead of swaps.
#pragma once

#include <cstdint>
#include <vector>

namespace gencode {

class FrontQueue {
 public:
  void clear() { heap_.clear(); }
  void reserve(size_t n) { heap_.reserve(n); }
  bool empty() const { return heap_.empty(); }
  size_t size() const { return heap_.size(); }

  // face must exceed every face pushed before.
  void push(uint64_t key, uint32_t face) {
    heap_.push_back({key, face});
    sift_up(heap_.size() - 1);
  }

  // The face with the largest key; among equal keys, the one pushed first.
  uint32_t pop() {
    const uint32_t face = heap_[0].face;
    const Entry last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) sift_last(last);
    return face;
  }

 private:
  struct Entry {
    uint64_t key;
    uint32_t face;
  };
  static bool before(const Entry& a, const Entry& b) {
    return a.key != b.key ? a.key > b.key : a.face < b.face;
  }
  void sift_up(size_t i) {
    const Entry e = heap_[i];
    while (i > 0) {
      const size_t parent = (i - 1) / 2;
      if (!before(e, heap_[parent])) break;
      heap_[i] = heap_[parent];
      i = parent;
    }
    heap_[i] = e;
  }
  // Refills the root's hole with e (the former last entry): the hole first goes down to a leaf
  // along the larger children (one comparison a level), then e rises from there. The last
  // entry is a leaf's, so it nearly always belongs near the bottom: about half the comparisons
  // of sifting e down from the root. (before is a strict total order, so the heap comes out
  // the same either way.)
  void sift_last(const Entry& e) {
    const size_t n = heap_.size();
    size_t i = 0;
    for (size_t child = 1; child < n; child = 2 * i + 1) {
      if (child + 1 < n && before(heap_[child + 1], heap_[child])) ++child;
      heap_[i] = heap_[child];
      i = child;
    }
    heap_[i] = e;
    sift_up(i);
  }
  std::vector<Entry> heap_;
};

}  // namespace gencode
