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

  // Calls visit(i) for every point i with lo <= |scale * p_i - centre|^2 < hi, in increasing
  // order of i, while visit returns true (a visitor that returns void visits them all). centre has d entries; with centre = the sum of a face's k vertices and
  // scale = k the distance is k times the distance to the face's barycentre, exactly.
  // |centre[a]| and scale * 2^30 must stay below 2^40 (true for k <= 1024).
  template <class Visit>
  void annulus(const int64_t* centre, int64_t scale, u128 lo, u128 hi, Visit&& visit) const;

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
  // The nearest and (when need_far) the farthest squared scaled distance from centre to the box.
  void box_bounds(uint32_t id, const int64_t* centre, int64_t scale, u128& near, u128& far,
                  bool need_far = true) const {
    const uint32_t* box_lo = boxes_.data() + size_t(id) * 2 * d_;
    const uint32_t* box_hi = box_lo + d_;
    near = 0;
    far = 0;
    for (uint32_t a = 0; a < d_; ++a) {
      const int64_t t_lo = scale * int64_t(box_lo[a]) - centre[a];
      const int64_t t_hi = scale * int64_t(box_hi[a]) - centre[a];
      const int64_t n = t_lo > 0 ? t_lo : t_hi < 0 ? -t_hi : 0;
      near += u128(uint64_t(n)) * uint64_t(n);
      if (need_far) {
        const int64_t f = -t_lo > t_hi ? -t_lo : t_hi;
        far += u128(uint64_t(f)) * uint64_t(f);
      }
    }
  }
  u128 point_distance(uint32_t i, const int64_t* centre, int64_t scale) const {
    const uint32_t* p = coords_ + size_t(i) * d_;
    u128 dist = 0;
    for (uint32_t a = 0; a < d_; ++a) {
      const int64_t t = scale * int64_t(p[a]) - centre[a];
      const uint64_t m = uint64_t(t < 0 ? -t : t);
      dist += u128(m) * m;
    }
    return dist;
  }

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

template <class Visit>
void CandidateQuery::annulus(const int64_t* centre, int64_t scale, u128 lo, u128 hi,
                             Visit&& visit) const {
  if (nodes_.empty() || lo >= hi) return;
  // A small fixed stack: the tree depth is bounded by the number of kd levels (d * bits).
  uint32_t stack[16 * 30 + 2];
  uint32_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const uint32_t id = stack[--top];
    const Node& node = nodes_[id];
    u128 near, far;
    box_bounds(id, centre, scale, near, far, lo > 0);  // a ball (lo = 0) needs no far bound
    if (near >= hi || (lo > 0 && far < lo)) continue;
    if (node.right == 0) {
      for (uint32_t i = node.begin; i < node.end; ++i) {
        const u128 dist = point_distance(i, centre, scale);
        if (dist >= lo && dist < hi) {
          if constexpr (std::is_same_v<decltype(visit(i)), bool>) {
            if (!visit(i)) return;
          } else {
            visit(i);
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
