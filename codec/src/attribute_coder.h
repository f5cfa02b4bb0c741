// AttributeCoder: the attribute sections (section type 3, format 0.3), one per attribute.
//
// Each value is quantised by its kind (uniform grid, octahedral unit vectors, weights in
// 2^bits - 1 quanta, lossless integers), predicted in the traversal order of
// attribute_traversal.h from the decoded positions, cells and already-decoded values, and the
// residual is coded with the adaptive binary range coder under contexts.
//
// References: the prediction schemes follow Google Draco's (draco/compression/attributes/
// prediction_schemes: parallelogram and multi-parallelogram, tex-coords "portable" shape
// prediction, geometric normal prediction with octahedral residuals); the parallelogram rule is
// Touma and Gotsman's ("Triangle Mesh Compression", Graphics Interface 1998); octahedral normals
// are Meyer et al.'s ("On Floating-Point Normal Vectors", 2010), see octahedral.h.
// Specified in extension_spec/README.md, "Attribute sections".
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "attribute_traversal.h"
#include "gencode.h"

namespace gencode {

// Prediction methods (the section's first byte).
enum AttributeMethod : uint8_t {
  kPredictNeighbours = 0,  // parallelograms / visited neighbours / previous value
  kPredictGeometry = 1,    // Generic with 2 components on triangles: shape-preserving (texture
                           // coordinates); Normal on triangles in 3-D: the geometric normal
  kPredictWelded = 2,      // Normal: the geometric normal over the cells of the coincident
                           // vertices too (the welded mesh's vertex normal)
};

struct AttributeHeader {
  uint32_t method = 0;
  AttributeInfo info;       // section and output_bytes are left to the caller
  size_t header_bytes = 0;  // the common fields' length; kind parameters follow
};

// Reads and validates the common header of an attribute section. cell_size (0 for a point set)
// and dimension decide which methods are allowed.
Status parse_attribute_header(const uint8_t* data, size_t size, uint32_t cell_size, uint32_t dimension,
                              AttributeHeader& header);

// What both sides know before the attributes: the decoded grid coordinates and the traversal.
struct AttributeContext {
  const Quantization* grid = nullptr;
  const uint32_t* grid_coords = nullptr;  // vertex_count * dimension, decoded order
  const AttributeTopology* topology = nullptr;
};

// Checks the input (values in DECODED vertex order, vertex_count * components of them) and
// writes the whole section. The encoder tries the methods that apply and keeps the smallest;
// the trials run through parallel_for (in turn when it is empty), with the same section.
// With binary32_grids a generic attribute's grid is chosen and written in binary32 when it fits
// (grid kind 2, format 0.6); used_binary32 says whether it was.
Status encode_attribute(const AttributeContext& ctx, const AttributeInput& input, const double* values,
                        bool binary32_grids, std::vector<uint8_t>& section, bool& used_binary32,
                        const ParallelFor& parallel_for = {});

// Decodes a section into output (info.output_bytes bytes, little-endian components).
Status decode_attribute(const AttributeContext& ctx, const uint8_t* data, size_t size, void* output);

}  // namespace gencode
