#include "attribute_traversal.h"

#include <algorithm>

namespace gencode {

void AttributeTopology::build(size_t vertex_count, uint32_t cell_size, const uint32_t* cells, size_t cell_count,
                              const uint32_t* grid_coords, uint32_t dimension) {
  run_start_.resize(vertex_count);
  for (size_t v = 0; v < vertex_count; ++v) {
    const bool same = v > 0 && same_values(grid_coords + v * dimension, grid_coords + (v - 1) * dimension, dimension);
    run_start_[v] = same ? run_start_[v - 1] : uint32_t(v);
  }
  cell_size_ = cell_count > 0 ? cell_size : 0;
  cells_ = cells;
  const size_t corners = cell_count * cell_size_;
  order_.clear();
  order_.reserve(vertex_count);
  rank_.assign(vertex_count, kNoVertex);
  for (size_t i = 0; i < corners; ++i) {
    const uint32_t v = cells[i];
    if (rank_[v] == kNoVertex) {
      rank_[v] = uint32_t(order_.size());
      order_.push_back(v);
    }
  }
  for (size_t v = 0; v < vertex_count; ++v)
    if (rank_[v] == kNoVertex) {
      rank_[v] = uint32_t(order_.size());
      order_.push_back(uint32_t(v));
    }
  // Incidence as a counting sort of the corners by vertex: cells stay in increasing order.
  offsets_.assign(vertex_count + 1, 0);
  for (size_t i = 0; i < corners; ++i) ++offsets_[cells[i] + 1];
  for (size_t v = 0; v < vertex_count; ++v) offsets_[v + 1] += offsets_[v];
  incident_.resize(corners);
  std::vector<uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (size_t i = 0; i < corners; ++i) incident_[fill[cells[i]]++] = uint32_t(i / cell_size_);
}

uint32_t AttributeTopology::reference(uint32_t v) const {
  const uint32_t* inc = incident_begin(v);
  for (uint32_t k = 0, n = scan_count(v); k < n; ++k) {
    const uint32_t* c = cell(inc[k]);
    for (uint32_t j = 0; j < cell_size_; ++j)
      if (c[j] != v && before(c[j], v)) return c[j];
  }
  const uint32_t r = rank_[v];
  return r > 0 ? order_[r - 1] : kNoVertex;
}

}  // namespace gencode
