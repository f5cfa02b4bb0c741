// EncodeOptions::weld: the opt-in vertex weld (gltfpack and Draco weld by default). Vertices on
// the same grid point whose attribute values are bit-identical become one, and vertices that no
// cell uses are dropped; the welded mesh is then coded on the input's grid, so every kept
// vertex decodes to exactly the values it would have decoded to without the weld.
#pragma once

#include <vector>

#include "gencode.h"

namespace gencode {

// `grid` and `grid_coords` are the input's quantisation (mesh.vertex_count points); the cells
// and attributes have been validated. Codes the welded mesh with options.weld off, then maps
// result.order back to input indices and fills result.vertex_map.
Status encode_welded(const MeshInput& mesh, const EncodeOptions& options, const Quantization& grid,
                     const std::vector<uint32_t>& grid_coords, EncodeResult& result);

}  // namespace gencode
