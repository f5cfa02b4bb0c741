// The connectivity stage, Lewiner et al., "GEncode: Geometry-driven
// compression for general meshes", sections 4 and 5 (Algorithms 1 gencode and 2 gdecode).
// With the vertices already decoded, a pure simplicial complex of any cell dimension k >= 1 in
// any ambient dimension d >= k is coded as an advancing front: each front face tau names its
// uncoded incident cells tau * w by a quantised geometric range and the rank of w among the
// vertices in that range, ordered by a geometric prior; then an end marker.
//
// Any topology takes the general path (boundaries, non-manifold faces, non-orientable or
// inconsistently oriented cells, repeated cells, many components); manifolds take the paper's
// manifold prior when the encoder finds it holds. Each apex is first looked for among the 8
// nearest valid vertices (the near list), ordered by the signed circumradius prior (the
// Delaunay criterion, exact) and, by default, headed by the face's Delaunay apex searched for
// beyond them; the others are named by a range of |w - barycentre(tau)| (or of the cell's
// circumradius), normalised by tau's size, and their rank in it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "connectivity/header.h"
#include "gencode.h"

namespace gencode {

// The section's header (connectivity_read_header, range_step_of) is connectivity/header.h; the
// options (Prior, RangeKind) are public: gencode.h. The files: codec/README.md.

// cells: cell_count * cell_size vertex indices into grid_coords (the decoded, kd-tree order).
// cell_size = cell dimension + 1, 2..17. decoded_cells, when given, receives exactly what
// connectivity_decode will return for this section (the cells in decoding order, each tuple as
// the decoder writes it), without decoding it.
void connectivity_encode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count, uint32_t cell_size,
                         const uint32_t* cells, size_t cell_count, const ConnectivityOptions& options,
                         std::vector<uint8_t>& out, std::vector<uint32_t>* decoded_cells = nullptr);

// Decodes a connectivity section: cells receives cell_count * cell_size vertex indices; each
// decoded cell is an input cell with the same orientation (an even permutation of its tuple);
// the cells come in decoding order. On failure cells is empty.
Status connectivity_decode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                           const uint8_t* data, size_t size, const Limits& limits, uint32_t& cell_size,
                           std::vector<uint32_t>& cells);
// The same into a buffer of `capacity` indices that the caller sized from the section's header
// (StreamInfo::cell_count * cell_size): a header asking for more fails before decoding.
Status connectivity_decode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                           const uint8_t* data, size_t size, const Limits& limits, uint32_t& cell_size, uint32_t* cells,
                           size_t capacity);

// For tests: a front holding only `cell` (K distinct vertices); for its face without
// cell[omitted], the candidates of `range` in rank order (circumradius ranges: within the visit
// bound), and every vertex's range as the encoder computes it (INT64_MIN: excluded, degenerate
// or too far: coded raw).
void connectivity_range_probe(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                              uint32_t cell_size, const ConnectivityOptions& options, const uint32_t* cell,
                              uint32_t omitted, int64_t range, std::vector<uint32_t>& candidates,
                              std::vector<int64_t>& ranges);

}  // namespace gencode
