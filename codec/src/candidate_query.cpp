#include "candidate_query.h"

#include <algorithm>

namespace gencode {

namespace {

// The kd level at which points p and q are first separated: the highest differing bit, the
// lower axis first among equal bits (the geometry coder's level order). UINT32_MAX if equal.
uint32_t split_level(const uint32_t* p, const uint32_t* q, uint32_t d, uint32_t bits) {
  uint32_t best = UINT32_MAX;
  for (uint32_t a = 0; a < d; ++a) {
    const uint32_t x = p[a] ^ q[a];
    if (x == 0) continue;
    const uint32_t bit = 31u - uint32_t(__builtin_clz(x));
    const uint32_t level = (bits - 1 - bit) * d + a;
    if (level < best) best = level;
  }
  return best;
}

}  // namespace

void CandidateQuery::build(const uint32_t* grid_coords, size_t n, uint32_t d, uint32_t bits) {
  coords_ = grid_coords;
  d_ = d;
  bits_ = bits;
  nodes_.clear();
  boxes_.clear();
  if (n == 0) return;
  // A binary tree over n points with leaves of up to kLeafSize points has fewer than 2n nodes.
  nodes_.reserve(2 * (n / kLeafSize + 1));
  boxes_.reserve(nodes_.capacity() * 2 * d);
  build_node(0, uint32_t(n));
}

uint32_t CandidateQuery::build_node(uint32_t begin, uint32_t end) {
  const uint32_t id = uint32_t(nodes_.size());
  nodes_.push_back({begin, end, 0});
  boxes_.resize(boxes_.size() + 2 * size_t(d_));
  const uint32_t* first = coords_ + size_t(begin) * d_;
  const uint32_t* last = coords_ + size_t(end - 1) * d_;
  const uint32_t level = split_level(first, last, d_, bits_);
  if (end - begin <= kLeafSize || level == UINT32_MAX) {
    uint32_t* box = boxes_.data() + size_t(id) * 2 * d_;
    std::copy(first, first + d_, box);
    std::copy(first, first + d_, box + d_);
    for (uint32_t i = begin + 1; i < end; ++i)
      for (uint32_t a = 0; a < d_; ++a) {
        const uint32_t x = coords_[size_t(i) * d_ + a];
        box[a] = std::min(box[a], x);
        box[d_ + a] = std::max(box[d_ + a], x);
      }
    return id;
  }
  // Sorted by key and sharing every bit above `level`: the split bit is monotone in the range.
  const uint32_t axis = level % d_, bit = bits_ - 1 - level / d_;
  uint32_t lo = begin, hi = end;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if ((coords_[size_t(mid) * d_ + axis] >> bit) & 1)
      hi = mid;
    else
      lo = mid + 1;
  }
  const uint32_t left = build_node(begin, lo);
  const uint32_t right = build_node(lo, end);
  nodes_[id].right = right;
  uint32_t* box = boxes_.data() + size_t(id) * 2 * d_;
  const uint32_t* lb = boxes_.data() + size_t(left) * 2 * d_;
  const uint32_t* rb = boxes_.data() + size_t(right) * 2 * d_;
  for (uint32_t a = 0; a < d_; ++a) {
    box[a] = std::min(lb[a], rb[a]);
    box[d_ + a] = std::max(lb[d_ + a], rb[d_ + a]);
  }
  return id;
}

}  // namespace gencode
