// CandidateQuery: the spatial index of the connectivity stage (Lewiner et al., GEncode, section 4,
// "the binary space partition of the geometric encoding is used to accelerate the localisation
// of the candidates"). A static kd-tree over the decoded vertices, which the geometry stage
// already delivers in kd-tree order: the tree is the geometry coder's own partition with
// one-child chains collapsed, built in O(n) from the sorted points, with a tight integer box
// per node. Queries are exact: squared distances are computed in 128-bit integers, so the
// encoder and every decoder find exactly the same candidates.
#pragma once

#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace gencode {

using u128 = unsigned __int128;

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
      narrow ? annulus_in<uint64_t, 3>(centre, scale, lo, hi, visit) : annulus_in<u128, 3>(centre, scale, lo, hi, visit);
    else
      narrow ? annulus_in<uint64_t, 0>(centre, scale, lo, hi, visit) : annulus_in<u128, 0>(centre, scale, lo, hi, visit);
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
    for (uint32_t a = 0; a < d; ++a) {
      const int64_t t = scale * int64_t(p[a]) - centre[a];
      const uint64_t m = uint64_t(t < 0 ? -t : t);
      dist += T(m) * m;
    }
    return dist;
  }
  template <class T, uint32_t D, class Visit>
  void annulus_in(const int64_t* centre, int64_t scale, u128 lo, u128 hi, Visit& visit) const;

  struct Node {
    uint32_t begin, end;  // the points of the node
    uint32_t right;       // index of the second child; 0 for a leaf (the first child is next)
  };
  static constexpr uint32_t kLeafSize = 8;

  uint32_t build_node(uint32_t begin, uint32_t end);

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
