// The order in which attribute values are predicted, and the neighbours a prediction may use.
//
// Both sides know the decoded grid positions and the cells (in decoding order) before any
// attribute. The traversal visits the vertices in order of first appearance in the cell list
// (cell by cell, each cell's tuple in order), then the vertices no cell refers to, in index
// order. A vertex's *visited neighbours* are the vertices that share one of its first
// kScanCells incident cells and come before it in the traversal. The parallelogram rule
// (Touma and Gotsman, "Triangle Mesh Compression", Graphics Interface 1998) predicts a vertex v
// of triangle (v, a, b) from the triangle (a, b, o) across the edge ab: a + b - o.
// Specified in extension_spec/README.md, "Attribute traversal".
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gencode {

constexpr uint32_t kNoVertex = 0xFFFFFFFFu;
// Bounds on the incident cells examined per vertex: the work per vertex stays constant on fans
// of any valence.
constexpr uint32_t kScanCells = 32;

// Whether the n values at a and at b are equal. A plain loop rather than std::equal, which the
// compilers turn into a call to memcmp: in WebAssembly that is libc's byte-by-byte loop, and the
// attribute decoder compares a vertex's few values with its coincident vertices' per vertex
// (web/README.md, "Speed": a sixth of a skinned, textured stream's decode in node).
template <typename T>
inline bool same_values(const T* a, const T* b, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (a[i] != b[i]) return false;
  return true;
}

class AttributeTopology {
 public:
  // cells: cell_count * cell_size indices < vertex_count (checked by the caller); grid_coords:
  // vertex_count * dimension, in decoded order (coincident vertices are adjacent in it).
  void build(size_t vertex_count, uint32_t cell_size, const uint32_t* cells, size_t cell_count,
             const uint32_t* grid_coords, uint32_t dimension);

  size_t vertex_count() const { return rank_.size(); }
  uint32_t cell_size() const { return cell_size_; }
  const uint32_t* cell(uint32_t c) const { return cells_ + size_t(c) * cell_size_; }
  // The traversal: order()[i] is the i-th vertex visited; rank(v) its position.
  const std::vector<uint32_t>& order() const { return order_; }
  uint32_t rank(uint32_t v) const { return rank_[v]; }
  bool before(uint32_t u, uint32_t v) const { return rank_[u] < rank_[v]; }
  // Incident cells of v, in cell order (a cell listing v twice appears twice).
  const uint32_t* incident_begin(uint32_t v) const { return incident_.data() + offsets_[v]; }
  uint32_t incident_count(uint32_t v) const { return offsets_[v + 1] - offsets_[v]; }
  uint32_t scan_count(uint32_t v) const {
    const uint32_t n = incident_count(v);
    return n < kScanCells ? n : kScanCells;
  }

  // Coincident vertices (same grid point) form a run of consecutive indices; its first index.
  uint32_t run_start(uint32_t v) const { return run_start_[v]; }

  // The reference vertex of v: its first visited neighbour (scanning its first kScanCells
  // incident cells in order, each cell's vertices in tuple order), else the previous vertex in
  // the traversal, else kNoVertex.
  uint32_t reference(uint32_t v) const;

  size_t cell_count() const { return cell_size_ ? incident_.size() / cell_size_ : 0; }

  // For a triangle (v, a, b) with a and b visited: the third vertex o of the first of a's first
  // kScanCells incident cells, other than `cell`, that holds b and a vertex o, distinct from a
  // and b, for which visited(o) holds (visited(v) must be false); kNoVertex when there is none.
  template <class Visited>
  uint32_t opposite(uint32_t cell_index, uint32_t a, uint32_t b, Visited visited) const {
    const uint32_t* inc = incident_begin(a);
    for (uint32_t k = 0, n = scan_count(a); k < n; ++k) {
      if (inc[k] == cell_index) continue;
      const uint32_t* c = cell(inc[k]);
      bool has_b = false;
      uint32_t o = kNoVertex;
      for (uint32_t j = 0; j < 3; ++j) {
        if (c[j] == b) has_b = true;
        else if (c[j] != a) o = c[j];
      }
      if (has_b && o != kNoVertex && visited(o)) return o;
    }
    return kNoVertex;
  }

 private:
  uint32_t cell_size_ = 0;
  const uint32_t* cells_ = nullptr;
  std::vector<uint32_t> order_, rank_, offsets_, incident_, run_start_;
};

}  // namespace gencode
