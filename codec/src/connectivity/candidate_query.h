// CandidateQuery: the spatial index of the connectivity stage (Lewiner et al., GEncode, section 4,
// "the binary space partition of the geometric encoding is used to accelerate the localisation
// of the candidates"). A static kd-tree over the decoded vertices, which the geometry stage
// already delivers in kd-tree order: the tree is the geometry coder's own partition with
// one-child chains collapsed, built in O(n) from the sorted points, with a tight integer box
// per node, and (d <= 3) a uniform grid whose cells are runs of that order (tested 8 points at
// a time from 16-bit copies of the coordinates when they fit). Queries are exact: squared
// distances are integers (32-bit lanes, 64-bit or 128-bit, each only where it provably holds
// them), so the encoder and every decoder find exactly the same candidates, whichever structure
// answers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "exact/int128.h"

namespace gencode {

class CandidateQuery {
 public:
  // grid_coords: n points of d coordinates (< 2^30), in kd-tree order (sorted by interleaved
  // key, as kdtree_decode outputs them). Referenced, not copied: they must outlive the query.
  void build(const uint32_t* grid_coords, size_t n, uint32_t d, uint32_t bits);

  // Calls visit(G, i) for every point i with lo <= G = |scale * p_i - centre|^2 < hi, in
  // increasing order of i, while visit returns true (a visitor that returns void visits them
  // all). centre has d entries; with centre = the sum of a face's k vertices and scale = k, G is
  // k^2 times the squared distance to the face's barycentre, exactly.
  // |centre[a]| and scale * 2^30 must stay below 2^40 (true for k <= 1024). When every G the
  // query can meet is below 2^64 (narrow_enough), the arithmetic is 64-bit, else 128-bit: the
  // same exact values either way.
  template <class Visit>
  void annulus(const int64_t* centre, int64_t scale, u128 lo, u128 hi, Visit&& visit) const {
    if (nodes_.empty() || lo >= hi) return;
    const bool narrow = narrow_enough(centre, scale);
    if (d_ == 3)
      narrow ? annulus_in<uint64_t, 3>(centre, scale, lo, hi, visit)
             : annulus_in<u128, 3>(centre, scale, lo, hi, visit);
    else
      narrow ? annulus_in<uint64_t, 0>(centre, scale, lo, hi, visit)
             : annulus_in<u128, 0>(centre, scale, lo, hi, visit);
  }

  // Whether d * M^2 < 2^64 for M >= |scale * x - centre[a]| over every grid coordinate
  // 0 <= x < 2^bits and axis a, so that every distance of a query fits in 64 bits.
  bool narrow_enough(const int64_t* centre, int64_t scale) const {
    const uint64_t reach = uint64_t(scale) << bits_;
    uint64_t m = reach;
    for (uint32_t a = 0; a < d_; ++a)
      m = std::max(m, centre[a] >= 0 ? uint64_t(centre[a]) : reach + uint64_t(-centre[a]));
    return u128(m) * m * d_ < (u128(1) << 64);
  }

  // The `count` (<= kMaxNearest) smallest (G, i), by G then i, among the points i with
  // G = |scale * p_i - centre|^2 < hi and !reject(i): written to best[] in that order, their
  // number returned. A depth-first kd search, nearer child first, whose bound shrinks to the
  // current count-th best once it has count points: exactly the first count points of
  // annulus(centre, scale, 0, hi) sorted by (G, i) without the rejected ones. (Balls that the
  // uniform grid covers are answered from it instead: the same points.)
  static constexpr uint32_t kMaxNearest = 32;

  // A rejection rule as data, for nearest(): the face's `count` vertices and an extra vertex
  // (UINT32_MAX: none), and, when `closed` is set, every vertex whose bit is set there (bit
  // i % 8 of byte i / 8, the array padded with 2 bytes beyond the last vertex's). The grid's
  // 16-bit lanes apply it to 8 points at once, so the points it rejects are never visited: no
  // branch per candidate on whether it is rejected (a coin toss for the predictor near the
  // front, where about a third of the points are closed).
  struct Exclusion {
    const uint32_t* vertices = nullptr;
    uint32_t count = 0, extra = UINT32_MAX;
    const uint8_t* closed = nullptr;
    bool operator()(uint32_t i) const {
      bool out = i == extra || (closed != nullptr && ((closed[i >> 3] >> (i & 7)) & 1));
      for (uint32_t j = 0; j < count; ++j) out |= vertices[j] == i;
      return out;
    }
    // Bit j set: point i + j is rejected (j < 8).
    uint32_t block(uint32_t i) const {
      auto bit = [i](uint32_t v) {
        const uint32_t o = v - i;
        return uint32_t(o < 8) << (o & 7);
      };
      uint32_t m = bit(extra);
      for (uint32_t j = 0; j < count; ++j) m |= bit(vertices[j]);
      if (closed != nullptr) {
        const uint32_t w = uint32_t(closed[i >> 3]) | uint32_t(closed[(i >> 3) + 1]) << 8;
        m |= (w >> (i & 7)) & 0xFF;
      }
      return m;
    }
  };

  template <class Reject>
  uint32_t nearest(const int64_t* centre, int64_t scale, u128 hi, uint32_t count, Reject&& reject,
                   std::pair<u128, uint32_t>* best) const {
    if (nodes_.empty() || hi == 0 || count == 0) return 0;
    count = std::min(count, kMaxNearest);
    if (hi <= (u128(1) << 32)) {
      // Every G is below 2^32 (the usual balls, a few edge lengths wide): the list keeps (G, i)
      // as the one number G * 2^32 + i, whose order is the (G, i) order.
      return packed_nearest(centre, scale, hi, count, reject, best);
    } else {
      Nearest<uint64_t> cell_top;
      cell_top.count = count;
      cell_top.full = true;  // ball_in_grid visits only G < hi
      cell_top.hi = 0;
      auto keep = [&](u128 g, uint32_t i) {
        if (cell_top.accepts(uint64_t(g), i) && !reject(i)) cell_top.insert(uint64_t(g), i);
      };
      // Once count points are kept, a cell whose nearest G exceeds the count-th holds no better one.
      auto bound = [&]() { return cell_top.kept < count ? ~uint64_t(0) : cell_top.g[count - 1]; };
      if (ball_in_grid(centre, scale, hi, keep, bound)) return cell_top.write(best);
    }
    return nearest_kd(centre, scale, hi, count, reject, best);
  }

  // nearest for hi <= 2^32: from the grid when it answers, else the kd-tree.
  template <class Reject>
  uint32_t packed_nearest(const int64_t* centre, int64_t scale, u128 hi, uint32_t count, Reject& reject,
                          std::pair<u128, uint32_t>* best) const {
    // An Exclusion is applied by the grid itself, which then visits no rejected point.
    constexpr bool kFiltered = std::is_same_v<std::decay_t<Reject>, Exclusion>;
    PackedNearest top(count);
    auto keep = [&](u128 g, uint32_t i) {
      const uint64_t key = uint64_t(g) << 32 | i;
      if (top.accepts(key) && (kFiltered || !reject(i))) top.insert(key);
    };
    auto bound = [&]() { return top.bound(); };
    const bool answered = [&] {
      if constexpr (kFiltered) return ball_in_grid(centre, scale, hi, keep, bound, reject);
      else return ball_in_grid(centre, scale, hi, keep, bound);
    }();
    if (answered) return top.write(best);
    return nearest_kd(centre, scale, hi, count, reject, best);
  }
  template <class Reject>
  uint32_t nearest_kd(const int64_t* centre, int64_t scale, u128 hi, uint32_t count, Reject& reject,
                      std::pair<u128, uint32_t>* best) const {
    const bool narrow = narrow_enough(centre, scale);
    if (d_ == 3)
      return narrow ? nearest_in<uint64_t, 3>(centre, scale, hi, count, reject, best)
                    : nearest_in<u128, 3>(centre, scale, hi, count, reject, best);
    return narrow ? nearest_in<uint64_t, 0>(centre, scale, hi, count, reject, best)
                  : nearest_in<u128, 0>(centre, scale, hi, count, reject, best);
  }

  // Calls visit(G, i) once for every point i with G = |scale * p_i - centre|^2 < hi, in no
  // particular order, from the uniform grid; false (and nothing visited) when the grid cannot
  // answer: no grid (d > 3, or a grid too fine for its 21-bit cell keys), 128-bit distances, or
  // a ball whose box spans more than kMaxSpan cells on some axis.
  // With `bound` (a functor), the nearest cell is visited first, and the cells and points whose
  // G exceeds bound() may be skipped: for callers that can no longer use such points.
  template <class Visit>
  bool ball_in_grid(const int64_t* centre, int64_t scale, u128 hi, Visit& visit) const {
    return ball_in_grid(centre, scale, hi, visit, [] { return ~uint64_t(0); });
  }
  // With `filter` (an Exclusion), the points it rejects are not visited.
  struct NoFilter {
    bool operator()(uint32_t) const { return false; }
    uint32_t block(uint32_t) const { return 0; }
  };
  template <class Visit, class Bound, class Filter = NoFilter>
  bool ball_in_grid(const int64_t* centre, int64_t scale, u128 hi, Visit& visit, Bound&& bound,
                    const Filter& filter = Filter()) const;
  // ball_in_grid's point loop over the run [begin, end) of one cell, from the 16-bit lanes: for
  // balls whose cells all lie within 2^15 of the centre (scaled) on every axis.
  template <uint32_t D, int64_t S, class Visit, class Bound, class Filter>
  void scan_lanes(uint32_t begin, uint32_t end, const int64_t* centre, int64_t scale, uint64_t h, Visit& visit,
                  Bound& bound, const Filter& filter) const;
  template <uint32_t D, int64_t S, class Visit, class Bound, class Filter>
  bool ball_in_grid_in(const int64_t* centre, int64_t scale, uint64_t h, Visit& visit, Bound& bound,
                       const Filter& filter) const;

  // The grid's cell side is 2^grid_shift(); no grid when cells_ is empty.
  uint32_t grid_shift() const { return shift_; }
  bool has_grid() const { return !cells_.empty(); }

  // Calls visit(G, i) for the points i with lo <= G = |scale * p_i - centre|^2 < hi in
  // increasing (G, i) order, while visit returns true: a best-first search, so finding the
  // first few costs O(log n), whatever the number of points in the range. Not reentrant (it
  // reuses an internal heap).
  template <class Visit>
  void nearest_first(const int64_t* centre, int64_t scale, u128 lo, u128 hi, Visit&& visit);

  size_t node_count() const { return nodes_.size(); }

 private:
  struct HeapEntry {
    u128 key;        // a node's nearest possible G, or a point's G
    uint32_t id;     // node or point index
    uint32_t point;  // 0 node, 1 point: nodes first among equal keys, so equal G come out in index order
  };
  static bool heap_after(const HeapEntry& a, const HeapEntry& b) {
    if (a.key != b.key) return a.key > b.key;
    if (a.point != b.point) return a.point > b.point;
    return a.id > b.id;
  }
  std::vector<HeapEntry> heap_;
  // The nearest and (when need_far) the farthest squared scaled distance from centre to the box,
  // in T (uint64_t when narrow_enough, else u128), in D dimensions (0: d_).
  template <class T = u128, uint32_t D = 0>
  void box_bounds(uint32_t id, const int64_t* centre, int64_t scale, T& near, T& far, bool need_far = true) const {
    const uint32_t d = D ? D : d_;
    const uint32_t* box_lo = boxes_.data() + size_t(id) * 2 * d;
    const uint32_t* box_hi = box_lo + d;
    near = 0;
    far = 0;
#pragma GCC unroll 4
    for (uint32_t a = 0; a < d; ++a) {
      const int64_t t_lo = scale * int64_t(box_lo[a]) - centre[a];
      const int64_t t_hi = scale * int64_t(box_hi[a]) - centre[a];
      const int64_t n = t_lo > 0 ? t_lo : t_hi < 0 ? -t_hi : 0;
      near += T(uint64_t(n)) * uint64_t(n);
      if (need_far) {
        const int64_t f = -t_lo > t_hi ? -t_lo : t_hi;
        far += T(uint64_t(f)) * uint64_t(f);
      }
    }
  }
  template <class T = u128, uint32_t D = 0>
  T point_distance(uint32_t i, const int64_t* centre, int64_t scale) const {
    const uint32_t d = D ? D : d_;
    const uint32_t* p = coords_ + size_t(i) * d;
    T dist = 0;
#pragma GCC unroll 4
    for (uint32_t a = 0; a < d; ++a) {
      const int64_t t = scale * int64_t(p[a]) - centre[a];
      if constexpr (std::is_same_v<T, uint64_t>) {
        // t^2 < 2^64 (narrow_enough): the wrapped product uint64(t)^2 is t^2 exactly, no |t|.
        dist += uint64_t(t) * uint64_t(t);
      } else {
        const uint64_t m = uint64_t(t < 0 ? -t : t);
        dist += T(m) * m;
      }
    }
    return dist;
  }
  // The count smallest (G, i) met so far, sorted, by insertion.
  template <class T>
  struct Nearest {
    T g[kMaxNearest];
    uint32_t i[kMaxNearest], kept = 0, count;
    bool full;  // no bound: every G is below hi
    T hi;
    // Whether (g, v) enters the list (a node whose nearest G is `near` can hold such a point
    // unless accepts(near, 0) fails).
    bool accepts(T gv, uint32_t v) const {
      if (!full && gv >= hi) return false;
      if (kept < count) return true;
      return gv < g[count - 1] || (gv == g[count - 1] && v < i[count - 1]);
    }
    void insert(T gv, uint32_t v) {
      uint32_t j = kept < count ? kept++ : count - 1;
      for (; j > 0 && (gv < g[j - 1] || (gv == g[j - 1] && v < i[j - 1])); --j) {
        g[j] = g[j - 1];
        i[j] = i[j - 1];
      }
      g[j] = gv;
      i[j] = v;
    }
    uint32_t write(std::pair<u128, uint32_t>* best) const {
      for (uint32_t j = 0; j < kept; ++j) best[j] = {u128(g[j]), i[j]};
      return kept;
    }
  };
  // Nearest for G < 2^32, each (G, i) kept as the key G * 2^32 + i: one comparison a step. The
  // count best keys, ascending in slots[0, count); slots not yet filled hold ~0, above every key
  // (G < 2^32, and i < 2^32 - 1 under every vertex limit), so that the insertion is the
  // same fixed network whatever the fill: a key's place depends on the data, and a shifting loop
  // that stops there mispredicts once an insertion (the search's main cost in wall time).
  struct PackedNearest {
    uint64_t slots[kMaxNearest];
    uint32_t kept = 0, count;
    explicit PackedNearest(uint32_t n) : count(n) { std::fill(slots, slots + n, ~uint64_t(0)); }
    bool accepts(uint64_t k) const { return k < slots[count - 1]; }
    void insert(uint64_t k) {
      if (count == 8) {  // the near list's size: unrolled
        network<8>(k);
      } else {
        for (uint32_t j = count - 1; j > 0; --j) step(j, k);
        slots[0] = slots[0] < k ? slots[0] : k;
      }
      kept += kept < count;
    }
    // new[j] = old[j - 1] when that is above k, else the smaller of old[j] and k.
    void step(uint32_t j, uint64_t k) {
      const uint64_t before = slots[j - 1], here = slots[j];
      slots[j] = before > k ? before : here < k ? here : k;
    }
    template <uint32_t N>
    void network(uint64_t k) {
#pragma GCC unroll 8
      for (uint32_t j = N - 1; j > 0; --j) step(j, k);
      slots[0] = slots[0] < k ? slots[0] : k;
    }
    // The count-th G once count points are kept (2^32 - 1 before: no G is above it): a point or
    // cell beyond it holds no better one.
    uint64_t bound() const { return slots[count - 1] >> 32; }
    uint32_t write(std::pair<u128, uint32_t>* best) const {
      for (uint32_t j = 0; j < kept; ++j) best[j] = {u128(slots[j] >> 32), uint32_t(slots[j])};
      return kept;
    }
  };
  template <class T, uint32_t D, class Reject>
  uint32_t nearest_in(const int64_t* centre, int64_t scale, u128 hi, uint32_t count, Reject& reject,
                      std::pair<u128, uint32_t>* best) const;
  template <class T, uint32_t D, class Visit>
  void annulus_in(const int64_t* centre, int64_t scale, u128 lo, u128 hi, Visit& visit) const;

  struct Node {
    uint32_t begin, end;  // the points of the node
    uint32_t right;       // index of the second child; 0 for a leaf (the first child is next)
  };
  static constexpr uint32_t kLeafSize = 8;

  uint32_t build_node(uint32_t begin, uint32_t end);
  void build_grid();

  // The uniform grid (d <= 3): cells of side 2^shift_; in kd-tree order the points of one cell
  // are consecutive, [begin, end). An open-addressing hash of the occupied cells.
  struct Cell {
    uint64_t key;  // cell coordinates, 21 bits per axis; kNoCell for an empty slot
    uint32_t begin, end;
  };
  static constexpr uint64_t kNoCell = ~uint64_t(0);
  static constexpr uint64_t kMaxSpan = 3;  // cells per axis that a ball's box may meet
  static constexpr uint32_t kCellBits = 21;
  uint64_t cell_slot(uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull) >> cell_hash_shift_; }
  const Cell* find_cell(uint64_t key) const {
    for (uint64_t i = cell_slot(key);; i = (i + 1) & (cells_.size() - 1)) {
      if (cells_[i].key == key) return &cells_[i];
      if (cells_[i].key == kNoCell) return nullptr;
    }
  }
  std::vector<Cell> cells_;
  uint32_t shift_ = 0, cell_hash_shift_ = 64;
  // The points' coordinates as three 16-bit lanes (x, then y, then z; zero beyond d_), each
  // lane_stride_ = n + 8 long so that a block of 8 starting in [0, n) stays inside: for grids of
  // at most 16 bits with a uniform grid, else empty. A copy in kd order, so that a cell's points
  // are consecutive in each lane and 8 of them load at once.
  std::vector<uint16_t> lanes_;
  size_t lane_stride_ = 0;
  static constexpr int64_t kLaneReach = int64_t(1) << 15;
  static constexpr uint64_t kLaneMaxG = 0xBFFFFFFFull;  // >= 3 * (2^15 - 1)^2, the largest G of the lanes

  const uint32_t* coords_ = nullptr;
  uint32_t d_ = 0, bits_ = 0;
  std::vector<Node> nodes_;
  std::vector<uint32_t> boxes_;  // per node: d minima then d maxima
};

template <class T, uint32_t D, class Visit>
void CandidateQuery::annulus_in(const int64_t* centre, int64_t scale, u128 lo, u128 hi, Visit& visit) const {
  // Every distance fits in T (narrow_enough): a bound beyond T's range is never reached.
  const u128 t_max = u128(T(~T(0)));
  if (lo > t_max) return;
  const bool full = hi > t_max;  // then dist < hi always holds
  const T lo_t = T(lo), hi_t = full ? T(0) : T(hi);
  // A small fixed stack: the tree depth is bounded by the number of kd levels (d * bits).
  uint32_t stack[16 * 30 + 2];
  uint32_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const uint32_t id = stack[--top];
    const Node& node = nodes_[id];
    T near, far;
    box_bounds<T, D>(id, centre, scale, near, far, lo > 0);  // a ball (lo = 0) needs no far bound
    if ((!full && near >= hi_t) || (lo > 0 && far < lo_t)) continue;
    if (node.right == 0) {
      for (uint32_t i = node.begin; i < node.end; ++i) {
        const T dist = point_distance<T, D>(i, centre, scale);
        if (dist >= lo_t && (full || dist < hi_t)) {
          if constexpr (std::is_same_v<decltype(visit(u128(dist), i)), bool>) {
            if (!visit(u128(dist), i)) return;
          } else {
            visit(u128(dist), i);
          }
        }
      }
      continue;
    }
    // Second child pushed first, so the first child (lower indices) is visited first.
    stack[top++] = node.right;
    stack[top++] = id + 1;
  }
}

template <class T, uint32_t D, class Reject>
uint32_t CandidateQuery::nearest_in(const int64_t* centre, int64_t scale, u128 hi, uint32_t count, Reject& reject,
                                    std::pair<u128, uint32_t>* best) const {
  // In T: a bound beyond T's range (every distance is below it, narrow_enough) never binds.
  Nearest<T> list;
  list.count = count;
  list.full = hi > u128(T(~T(0)));
  list.hi = list.full ? T(0) : T(hi);
  auto accepts = [&](T g, uint32_t i) { return list.accepts(g, i); };
  struct Pending {
    uint32_t id;
    T near;
  };
  Pending stack[2 * (16 * 30 + 2)];
  uint32_t top = 0;
  T near, far;
  box_bounds<T, D>(0, centre, scale, near, far, false);
  stack[top++] = {0, near};
  while (top > 0) {
    const Pending p = stack[--top];
    if (!accepts(p.near, 0)) continue;
    const Node& node = nodes_[p.id];
    if (node.right == 0) {
      for (uint32_t i = node.begin; i < node.end; ++i) {
        const T g = point_distance<T, D>(i, centre, scale);
        if (accepts(g, i) && !reject(i)) list.insert(g, i);
      }
      continue;
    }
    // The nearer child on top of the stack, so that the bound shrinks early.
    T near_left, near_right;
    box_bounds<T, D>(p.id + 1, centre, scale, near_left, far, false);
    box_bounds<T, D>(node.right, centre, scale, near_right, far, false);
    if (near_left <= near_right) {
      stack[top++] = {node.right, near_right};
      stack[top++] = {p.id + 1, near_left};
    } else {
      stack[top++] = {p.id + 1, near_left};
      stack[top++] = {node.right, near_right};
    }
  }
  return list.write(best);
}

template <class Visit, class Bound, class Filter>
bool CandidateQuery::ball_in_grid(const int64_t* centre, int64_t scale, u128 hi, Visit& visit, Bound&& bound,
                                  const Filter& filter) const {
  if (cells_.empty() || hi > (u128(1) << 62) || !narrow_enough(centre, scale)) return false;
  if (hi == 0) return true;
  // Triangles in 3D (d = 3, scale k = 2) with constant trip counts and shifts for the divisions.
  if (d_ == 3 && scale == 2) return ball_in_grid_in<3, 2>(centre, scale, uint64_t(hi), visit, bound, filter);
  return ball_in_grid_in<0, 0>(centre, scale, uint64_t(hi), visit, bound, filter);
}

template <uint32_t D, int64_t S, class Visit, class Bound, class Filter>
bool CandidateQuery::ball_in_grid_in(const int64_t* centre, int64_t scale_arg, uint64_t h, Visit& visit, Bound& bound,
                                     const Filter& filter) const {
  const uint32_t d = D ? D : d_;  // D, S: the dimension and scale when known at compile time
  const int64_t scale = S ? S : scale_arg;
  // r >= sqrt(h): a point of the ball has |scale * p[a] - centre[a]| < r on every axis. (The
  // floating-point square root only seeds r; the loop makes the bound hold.)
  uint64_t r = uint64_t(std::sqrt(double(h)));
  while (r * r < h) ++r;
  const int64_t top = (int64_t(1) << bits_) - 1;
  // Per axis the (at most kMaxSpan) cells the ball's box meets, and for each the nearest
  // squared scaled distance from the centre to the cell's slab: a cell whose three slab
  // distances sum to h or more holds no point of the ball, and is not looked up.
  uint64_t c0[3] = {0, 0, 0}, span[3] = {1, 1, 1};
  uint64_t slab[3][kMaxSpan] = {{0}, {0}, {0}};
  for (uint32_t a = 0; a < d; ++a) {
    const int64_t lo_a = centre[a] - int64_t(r), hi_a = centre[a] + int64_t(r);
    const int64_t p_lo = lo_a <= 0 ? 0 : (lo_a + scale - 1) / scale;
    const int64_t p_hi = hi_a < 0 ? -1 : std::min(top, hi_a / scale);
    if (p_hi < p_lo) return true;  // the ball misses the grid
    c0[a] = uint64_t(p_lo) >> shift_;
    span[a] = (uint64_t(p_hi) >> shift_) - c0[a] + 1;
    if (span[a] > kMaxSpan) return false;
    for (uint64_t c = 0; c < span[a]; ++c) {
      const int64_t t_lo = scale * int64_t((c0[a] + c) << shift_) - centre[a];
      const int64_t t_hi = scale * int64_t(((c0[a] + c + 1) << shift_) - 1) - centre[a];
      const int64_t n = t_lo > 0 ? t_lo : t_hi < 0 ? -t_hi : 0;
      slab[a][c] = uint64_t(n) * uint64_t(n);  // below h < 2^62 wherever it matters (n < r)
    }
  }
  // The cells that meet the ball (at most 27), the nearest first, so that the bound shrinks
  // early, the rest in listing order, each skipped once beyond the bound. (Sorting them all by
  // distance cost more than the points it saved once points are tested 8 at a time.)
  struct Near {
    uint64_t g, key;
  };
  Near list[kMaxSpan * kMaxSpan * kMaxSpan];
  uint32_t listed = 0;
  for (uint64_t z = 0; z < span[2]; ++z)
    for (uint64_t y = 0; y < span[1]; ++y) {
      const uint64_t yz = slab[1][y] + slab[2][z];
      if (yz >= h) continue;
      for (uint64_t x = 0; x < span[0]; ++x) {
        const uint64_t g = yz + slab[0][x];
        if (g >= h) continue;
        const uint64_t key = (c0[0] + x) | (c0[1] + y) << kCellBits | (c0[2] + z) << (2 * kCellBits);
        if (listed > 0 && g < list[0].g) {
          list[listed++] = list[0];
          list[0] = {g, key};
        } else {
          list[listed++] = {g, key};
        }
      }
    }
  // Whether every point of the listed cells has |scale * p[a] - centre[a]| < 2^15 on every axis
  // (the cells' union box, per axis): then the 16-bit lanes give the same G (scan_lanes).
  bool short_reach = !lanes_.empty();
  for (uint32_t a = 0; a < d && short_reach; ++a) {
    const int64_t t_lo = scale * int64_t(c0[a] << shift_) - centre[a];
    const int64_t t_hi = scale * int64_t(((c0[a] + span[a]) << shift_) - 1) - centre[a];
    short_reach = t_lo > -kLaneReach && t_hi < kLaneReach;
  }
  for (uint32_t c = 0; c < listed; ++c) {
    if (list[c].g > bound()) continue;
    const Cell* cell = find_cell(list[c].key);
    if (!cell) continue;
    if (short_reach) {
      scan_lanes<D, S>(cell->begin, cell->end, centre, scale, h, visit, bound, filter);
      continue;
    }
    for (uint32_t i = cell->begin; i < cell->end; ++i) {
      const uint64_t g =
          d == 3 ? point_distance<uint64_t, 3>(i, centre, scale) : point_distance<uint64_t, D>(i, centre, scale);
      if (g < h && !filter(i)) visit(u128(g), i);
    }
  }
  return true;
}

template <uint32_t D, int64_t S, class Visit, class Bound, class Filter>
void CandidateQuery::scan_lanes(uint32_t begin, uint32_t end, const int64_t* centre, int64_t scale_arg, uint64_t h,
                                Visit& visit, Bound& bound, const Filter& filter) const {
  const uint32_t d = D ? D : d_;
  const int64_t scale = S ? S : scale_arg;
  const uint16_t* x = lanes_.data();
  const uint16_t* y = x + lane_stride_;
  const uint16_t* z = y + lane_stride_;
#ifdef __SSE2__
  // Modulo 2^16, scale * p - centre is t mod 2^16; as |t| < 2^15 (short_reach), the lane read
  // as int16 is t itself. pmaddwd then sums tx^2 + ty^2 < 2^31 exactly in int32, and adding
  // tz^2 < 2^30 stays below 3 * 2^30 < 2^32: G exactly, as uint32 (compared with the sign bit
  // flipped, SSE2 having only signed compares). Axes beyond d_ are zero lanes against a zero
  // centre: t = 0.
  const __m128i s = _mm_set1_epi16(int16_t(uint16_t(scale)));
  const __m128i cx = _mm_set1_epi16(int16_t(uint16_t(centre[0])));
  const __m128i cy = _mm_set1_epi16(int16_t(uint16_t(d > 1 ? centre[1] : 0)));
  const __m128i cz = _mm_set1_epi16(int16_t(uint16_t(d > 2 ? centre[2] : 0)));
  const __m128i zero = _mm_setzero_si128(), flip = _mm_set1_epi32(INT32_MIN);
  // Points with G > bound() are of no use to the caller, nor those with G >= h; every G here is
  // at most kLaneMaxG, so the limit + 1 fits in 32 bits. bound() only changes when points are
  // visited: the limit is recomputed then.
  auto below_limit = [&]() {
    const uint64_t limit = std::min<uint64_t>(std::min<uint64_t>(h - 1, bound()), kLaneMaxG);
    return _mm_set1_epi32(int32_t(uint32_t(limit + 1) ^ 0x80000000u));
  };
  __m128i below = below_limit();
  // The points i .. i + 7 whose bits are in `valid`.
  auto block = [&](uint32_t i, uint32_t valid) __attribute__((always_inline)) {
    auto load = [&](const uint16_t* lane) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(lane + i)); };
    const __m128i tx = _mm_sub_epi16(_mm_mullo_epi16(load(x), s), cx);
    const __m128i ty = _mm_sub_epi16(_mm_mullo_epi16(load(y), s), cy);
    const __m128i tz = _mm_sub_epi16(_mm_mullo_epi16(load(z), s), cz);
    const __m128i xy_lo = _mm_unpacklo_epi16(tx, ty), xy_hi = _mm_unpackhi_epi16(tx, ty);
    const __m128i z_lo = _mm_unpacklo_epi16(tz, zero), z_hi = _mm_unpackhi_epi16(tz, zero);
    const __m128i g_lo = _mm_add_epi32(_mm_madd_epi16(xy_lo, xy_lo), _mm_madd_epi16(z_lo, z_lo));
    const __m128i g_hi = _mm_add_epi32(_mm_madd_epi16(xy_hi, xy_hi), _mm_madd_epi16(z_hi, z_hi));
    const __m128i in_lo = _mm_cmpgt_epi32(below, _mm_xor_si128(g_lo, flip));
    const __m128i in_hi = _mm_cmpgt_epi32(below, _mm_xor_si128(g_hi, flip));
    const __m128i in16 = _mm_packs_epi32(in_lo, in_hi);
    uint32_t mask = uint32_t(_mm_movemask_epi8(_mm_packs_epi16(in16, zero))) & valid;
    if (mask == 0) return;
    mask &= ~filter.block(i);
    alignas(16) uint32_t g[8];
    _mm_store_si128(reinterpret_cast<__m128i*>(g), g_lo);
    _mm_store_si128(reinterpret_cast<__m128i*>(g + 4), g_hi);
    for (; mask; mask &= mask - 1) {
      const uint32_t j = uint32_t(__builtin_ctz(mask));
      visit(u128(g[j]), i + j);
    }
    below = below_limit();
  };
  uint32_t i = begin;
  for (; end - i >= 8; i += 8) block(i, 0xFF);
  if (i < end) block(i, (1u << (end - i)) - 1);  // the lanes beyond the run are another cell's
#else
  // The same G from the same lanes, one point at a time (|t| < 2^15 on every axis).
  for (uint32_t i = begin; i < end; ++i) {
    const int64_t tx = scale * int64_t(x[i]) - centre[0];
    const int64_t ty = d > 1 ? scale * int64_t(y[i]) - centre[1] : 0;
    const int64_t tz = d > 2 ? scale * int64_t(z[i]) - centre[2] : 0;
    const uint64_t g = uint64_t(tx * tx + ty * ty + tz * tz);
    if (g < h && g <= bound() && !filter(i)) visit(u128(g), i);
  }
#endif
}

template <class Visit>
void CandidateQuery::nearest_first(const int64_t* centre, int64_t scale, u128 lo, u128 hi, Visit&& visit) {
  heap_.clear();
  if (nodes_.empty() || lo >= hi) return;
  auto push = [&](const HeapEntry& e) {
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), heap_after);
  };
  u128 near, far;
  box_bounds(0, centre, scale, near, far);
  if (near >= hi || far < lo) return;
  push({near, 0, 0});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), heap_after);
    const HeapEntry e = heap_.back();
    heap_.pop_back();
    if (e.point) {
      if (!visit(e.key, e.id)) return;
      continue;
    }
    const Node& node = nodes_[e.id];
    if (node.right == 0) {
      for (uint32_t i = node.begin; i < node.end; ++i) {
        const u128 g = point_distance(i, centre, scale);
        if (g >= lo && g < hi) push({g, i, 1});
      }
      continue;
    }
    for (uint32_t child : {e.id + 1, node.right}) {
      box_bounds(child, centre, scale, near, far);
      if (near < hi && far >= lo) push({near, child, 0});
    }
  }
}

}  // namespace gencode
