// FrontQueue: the advancing front of the connectivity stage (Lewiner et al., GEncode, section 5,
// "Traversal strategy": the front is a priority queue ordered by the volume of its cells, so
// that the normalisation of the geometric range is the largest available). Faces are keyed by
// a 64-bit monotone image of their exact squared volume; equal keys pop in push order, which
// both the encoder and the decoder reproduce, so the traversal is deterministic. Faces are
// pushed in increasing id order (when they are created), so push order is id order: an entry
// is just (key, face), and sifts with a hole instead of swaps.
#pragma once

#include <cstdint>
#include <vector>

namespace gencode {

class FrontQueue {
 public:
  void clear() {
    packed_.clear();
    wide_.clear();
    hot_count_ = 0;
  }
  void reserve(size_t n) { packed_.reserve(n); }
  bool empty() const { return hot_count_ == 0 && packed_.empty() && wide_.empty(); }
  size_t size() const { return hot_count_ + packed_.size() + wide_.size(); }

  // face must exceed every face pushed before.
  void push(uint64_t key, uint32_t face) {
    if (hot_count_ == kHot) {
      push_heap(hot_[0]);
      for (uint32_t i = 1; i < kHot; ++i) hot_[i - 1] = hot_[i];
      --hot_count_;
    }
    hot_[hot_count_++] = {key, face};
  }

  // The face at the heap's top (not counting the newest pushes), UINT32_MAX when it is empty:
  // the next pop unless a newer face beats it.
  uint32_t heap_top() const { return heap_empty() ? UINT32_MAX : heap_top_entry().face; }

  // The face with the largest key; among equal keys, the one pushed first.
  uint32_t pop() {
    // The advancing front mostly pops a face its last cell has just created (on the corpus
    // surfaces more than half the pops take the newest face): the last kHot pushes wait outside
    // the heap, and one that beats the heap's top leaves without a sift through it (at 10^6
    // triangles each level of the heap is a cache miss).
    if (hot_count_ > 0) {
      uint32_t best = 0;
      for (uint32_t i = 1; i < hot_count_; ++i) best = before(hot_[i], hot_[best]) ? i : best;
      if (heap_empty() || before(hot_[best], heap_top_entry())) {
        const uint32_t face = hot_[best].face;
        for (uint32_t i = best + 1; i < hot_count_; ++i) hot_[i - 1] = hot_[i];
        --hot_count_;
        return face;
      }
    }
    return wide_.empty() ? unpack_face(pop_top(packed_)) : pop_top(wide_).face;
  }

 private:
  // Keys below 2^40 (monotone_key's: a bit length, then 32 bits) and faces below 2^24 (meshes
  // up to about 5 million triangles) pack into one 64-bit number, key * 2^24 + (2^24 - 1 -
  // face), larger first: the same order as (key descending, face ascending), in one comparison
  // and half the memory. Beyond, the heap turns into (key, face) pairs, entry by entry (the
  // order is the same, so the heap stays a heap), and stays so. At most one heap is non-empty.
  static constexpr uint32_t kFaceBits = 24;
  static constexpr uint64_t kPackedFaces = uint64_t(1) << kFaceBits, kPackedKeys = uint64_t(1) << 40;
  static uint64_t pack(uint64_t key, uint32_t face) { return key << kFaceBits | (kPackedFaces - 1 - face); }
  static uint32_t unpack_face(uint64_t p) { return uint32_t(kPackedFaces - 1 - (p & (kPackedFaces - 1))); }
  struct Entry {
    uint64_t key;
    uint32_t face;
  };
  // The newest pushes, oldest first; any order would pop the same faces (the order is total).
  static constexpr uint32_t kHot = 2;
  Entry hot_[kHot];
  uint32_t hot_count_ = 0;
  bool heap_empty() const { return packed_.empty() && wide_.empty(); }
  Entry heap_top_entry() const {
    return wide_.empty() ? Entry{packed_[0] >> kFaceBits, unpack_face(packed_[0])} : wide_[0];
  }
  void push_heap(const Entry& e) {
    if (wide_.empty() && e.key < kPackedKeys && e.face < kPackedFaces) {
      packed_.push_back(pack(e.key, e.face));
      sift_up(packed_, packed_.size() - 1);
      return;
    }
    if (!packed_.empty()) unpack();
    wide_.push_back(e);
    sift_up(wide_, wide_.size() - 1);
  }
  static bool before(uint64_t a, uint64_t b) { return a > b; }
  static bool before(const Entry& a, const Entry& b) { return a.key != b.key ? a.key > b.key : a.face < b.face; }
  void unpack() {
    wide_.reserve(packed_.size() + 1);
    for (uint64_t p : packed_) wide_.push_back({p >> kFaceBits, unpack_face(p)});
    packed_.clear();
  }
  template <class T>
  static void sift_up(std::vector<T>& heap, size_t i) {
    const T e = heap[i];
    while (i > 0) {
      const size_t parent = (i - 1) / 2;
      if (!before(e, heap[parent])) break;
      heap[i] = heap[parent];
      i = parent;
    }
    heap[i] = e;
  }
  // Removes and returns the top. The root's hole first goes down to a leaf along the larger
  // children (one comparison a level), then the former last entry rises from there. The last
  // entry is a leaf's, so it nearly always belongs near the bottom: about half the comparisons
  // of sifting it down from the root. (before is a strict total order, so the heap comes out
  // the same either way.)
  template <class T>
  static T pop_top(std::vector<T>& heap) {
    const T top = heap[0];
    const T last = heap.back();
    heap.pop_back();
    const size_t n = heap.size();
    if (n == 0) return top;
    size_t i = 0;
    // While both children exist, the larger one, without a branch (the choice is a coin toss
    // for the predictor); then a lone last child.
    for (size_t child = 1; child + 1 < n; child = 2 * i + 1) {
      child += size_t(before(heap[child + 1], heap[child]));
      heap[i] = heap[child];
      i = child;
    }
    if (2 * i + 1 < n) {
      heap[i] = heap[2 * i + 1];
      i = 2 * i + 1;
    }
    heap[i] = last;
    sift_up(heap, i);
    return top;
  }
  std::vector<uint64_t> packed_;
  std::vector<Entry> wide_;
};

}  // namespace gencode
