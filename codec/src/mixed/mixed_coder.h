// MixedCoder: the mixed method (format 0.5): positions and triangles coded together by one
// advancing front, the way the GEncode paper's conclusion names as future work (Lewiner et al.,
// "GEncode: Geometry-driven compression for general meshes", 2006, section 7), with the
// front-neighbour candidates of Edgebreaker (Rossignac 1999) and the parallelogram prediction of
// Touma and Gotsman (1998) for the vertices the front creates.
//
// The mesh is first welded by grid position: glTF vertices that share a position (texture and
// normal seams) are one front vertex, and which corners take which copy of a position is coded
// after the front, as its own small stage (vertex_copies). Each front edge, when popped, names
// its next triangle's apex either as a new vertex, whose position is coded as a residual from
// the parallelogram across the edge, or as an already decoded vertex: first among the front
// neighbours of the edge, ordered by their distance to that same prediction, then among the
// front vertices near it, then by index. Vertices the front never reaches (in no triangle, or
// only in degenerate ones) are coded from a nearby front triangle when they lie on the surface
// (surface_points.h, format 0.9), else by the kd-tree coder.
// Specified in extension_spec/bitstream.md, "Mixed section".
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "gencode.h"

namespace gencode {

// The mixed section's header, read before anything is allocated.
struct MixedHeader {
  uint32_t cell_size = 3;
  uint64_t cell_count = 0;       // all triangles: front-coded + irregular
  uint64_t front_vertices = 0;   // positions the front creates
  uint64_t rest_vertices = 0;    // leftover points: kd-tree coded, then surface points
  uint64_t surface_points = 0;   // of them, coded from the front's triangles (flag bit 1, 0.9)
  uint64_t irregular_cells = 0;  // triangles with a repeated position, coded by index
  uint32_t flags = 0;            // bit 0: some position has several copies; bit 1: surface points;
                                 // bit 2: no kd-tree part (0.9)
  uint32_t search_shift = 0;     // log2 of the near-vertex search grid's cell side
  uint32_t prediction_mode = 0;  // bits 0-1: quarters of the way from the parallelogram to the
                                 // regular apex; bit 2: adaptive choice among the predictions;
                                 // bit 3: axis residuals (0.7); bit 4: magnitude contexts (0.8)
  uint64_t kdtree_bytes = 0;
  size_t kdtree_offset = 0;  // from the start of the section
  size_t front_offset = 0;
};

constexpr uint32_t kMixedHasCopies = 1;
constexpr uint32_t kMixedSurfacePoints = 2;
// Format 0.9: no leftover point is coded by the kd-tree, whose part (and its size field) is then
// left out: 7 bytes a stream (the empty part's 6 and the field's 1), most mixed streams.
constexpr uint32_t kMixedNoKdTree = 4;

// The features of the newer format versions the encoder may use (each only where it is smaller;
// off: streams for older decoders). See EncodeOptions.
struct MixedFeatures {
  bool axis_residuals = true;      // 0.7: residuals on the grid axes
  bool magnitude_contexts = true;  // 0.8: residual contexts on the previous residuals' sizes
  bool surface_points = true;      // 0.9: leftover points coded from the front's triangles, and
                                   // no kd-tree part when no point needs it
};

// Whether the mixed method can code cells of cell_size vertices in this ambient dimension.
inline bool mixed_supports(uint32_t dimension, uint32_t cell_size) { return dimension == 3 && cell_size == 3; }

Status mixed_read_header(const uint8_t* data, size_t size, uint64_t vertex_count, const Limits& limits,
                         MixedHeader& header);

// grid_coords: vertex_count * 3 grid coordinates in INPUT order; cells: cell_count triangles of
// input vertex indices. order[i] receives the input index of decoded vertex i; decoded_cells
// the cells exactly as the decoder returns them (decoded vertex indices, decoding order).
// version_minor receives the lowest minor version the section needs.
void mixed_encode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count, const uint32_t* cells,
                  size_t cell_count, const MixedFeatures& features, std::vector<uint8_t>& out,
                  std::vector<uint32_t>& order, std::vector<uint32_t>& decoded_cells, uint32_t& version_minor);

// Decodes vertex_count points (grid_coords, vertex_count * 3) and header.cell_count triangles
// (cells, cell_count * 3) from a mixed section. Either output may be null when unwanted.
Status mixed_decode(const Quantization& grid, uint64_t vertex_count, const uint8_t* data, size_t size,
                    const Limits& limits, uint32_t* grid_coords, uint32_t* cells);

}  // namespace gencode
