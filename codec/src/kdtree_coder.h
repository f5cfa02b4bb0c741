// KdTreeCoder: the geometry stage. Codes a multiset of grid points of any dimension by a binary
// space partition, as in section 3 ("synthesis") of Lewiner et al., GEncode (2006), which merges
// Gandoin & Devillers (SIGGRAPH 2002) and Botsch et al. (EGWR 2002).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gencode.h"

namespace gencode {

// Sorts the points into kd-tree order (the decoded order) and codes them. order[i] receives the
// input index of the i-th point in that order; coincident points keep their input order.
// Below a lone node, the first context_levels levels are range coded with contexts; the rest of
// its bits, which contexts predict little, are stored raw (much faster to decode).
void kdtree_encode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count, uint32_t context_levels,
                   std::vector<uint32_t>& order, std::vector<uint8_t>& out);

// Decodes vertex_count points (vertex_count * dimension grid coordinates, kd-tree order) from a
// geometry section. Every failure is reported, none is undefined: the section may be hostile.
Status kdtree_decode(const Quantization& grid, size_t vertex_count, const uint8_t* data, size_t size,
                     uint32_t* grid_coords);

}  // namespace gencode
