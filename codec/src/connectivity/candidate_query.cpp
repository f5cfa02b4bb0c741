#include "connectivity/candidate_query.h"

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
  build_grid();
}

void CandidateQuery::build_grid() {
  cells_.clear();
  lanes_.clear();
  lane_stride_ = 0;
  cell_hash_shift_ = 64;
  const size_t n = nodes_[0].end;
  if (d_ > 3 || n < 2) return;
  // The cell side: the power of two at or above kGridSpacings times the typical nearest-neighbour
  // distance (the median over a sample), so between 6 and 12 spacings. A face's ball is about
  // four edge lengths wide. With the points tested 8 at a time (scan_lanes) a cell costs more
  // than its points, in instructions and in mispredicted branches (each cell is a loop with
  // its own trip count): 6 measured best with both counted (session 6, decode of stanford-bunny
  // 513 M instructions and 4.67 M mispredicts at 4.5, 502 M and 3.85 M at 6; rocker-arm 159 M
  // and 1.73 M, 147 M and 1.24 M; horse and the height fields the same cells at both; 3
  // spacings worse everywhere, 8 worse on the height fields). Only speed depends on it.
  constexpr uint32_t kSamples = 255;
  constexpr double kGridSpacings = 6.0;
  std::vector<uint64_t> nn;
  for (uint32_t s = 0; s < kSamples && s < n; ++s) {
    const uint32_t i = uint32_t((uint64_t(s) * 2 + 1) * n / (2 * std::min<size_t>(kSamples, n)));
    int64_t centre[3];
    for (uint32_t a = 0; a < d_; ++a) centre[a] = coords_[size_t(i) * d_ + a];
    nearest_first(centre, 1, 1, ~u128(0), [&](u128 g, uint32_t) {
      nn.push_back(uint64_t(std::min<u128>(g, ~uint64_t(0))));
      return false;
    });
  }
  if (nn.empty()) return;
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  const double side = kGridSpacings * std::sqrt(double(nn[nn.size() / 2]));
  shift_ = 0;
  while (shift_ < bits_ && double(uint64_t(1) << shift_) < side) ++shift_;
  if (bits_ - shift_ > kCellBits) return;
  // The occupied cells, in point order: a new cell wherever the key changes.
  std::vector<Cell> list;
  for (uint32_t i = 0; i < n; ++i) {
    uint64_t key = 0;
    for (uint32_t a = 0; a < d_; ++a) key |= uint64_t(coords_[size_t(i) * d_ + a] >> shift_) << (a * kCellBits);
    if (list.empty() || list.back().key != key) list.push_back({key, i, i});
    list.back().end = i + 1;
  }
  size_t cap = 16;
  uint32_t log_cap = 4;
  while (cap < 2 * list.size()) cap <<= 1, ++log_cap;
  cells_.assign(cap, Cell{kNoCell, 0, 0});
  cell_hash_shift_ = 64 - log_cap;
  for (const Cell& c : list) {
    uint64_t i = cell_slot(c.key);
    while (cells_[i].key != kNoCell) i = (i + 1) & (cap - 1);
    cells_[i] = c;
  }
  if (bits_ <= 16) {
    lane_stride_ = n + 8;
    lanes_.assign(3 * lane_stride_, 0);
    for (uint32_t a = 0; a < d_; ++a)
      for (size_t i = 0; i < n; ++i) lanes_[a * lane_stride_ + i] = uint16_t(coords_[i * d_ + a]);
  }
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
    if ((coords_[size_t(mid) * d_ + axis] >> bit) & 1) hi = mid;
    else lo = mid + 1;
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
