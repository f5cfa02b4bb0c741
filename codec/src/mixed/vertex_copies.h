// VertexCopies: the mixed method's seams. The front codes welded positions; a glTF primitive
// may hold several vertices at one position (a texture or normal seam, a hard edge, duplicated
// vertices). Each corner of each decoded triangle takes one copy of its position; this stage
// codes which, corner by corner in decoding order: the same copy as the reference corner (the
// same position in the triangle across the gate, else the position's most recent corner), else a
// new copy, else one of the others by index. A mesh without seams pays about nothing; a seam
// costs about two bits per triangle along it.
// Specified in extension_spec/bitstream.md, "Mixed section", "Copies".
#pragma once

#include <cstdint>
#include <vector>

#include "gencode.h"
#include "range_coder.h"

namespace gencode {

struct CornerList {
  uint32_t positions = 0;          // position indices are 0 .. positions - 1
  std::vector<uint32_t> position;  // 3 per triangle, decoding order
  std::vector<uint32_t> parent;    // per triangle: the gate's triangle, or 0xFFFFFFFF
  std::vector<uint32_t> vertex;    // encoder only: the input vertex of each corner
};

// Codes corner_copy (filled here from the input vertices: copies numbered by first appearance).
void encode_vertex_copies(RangeEncoder& enc, const CornerList& corners, std::vector<uint32_t>& corner_copy);

Status decode_vertex_copies(RangeDecoder& dec, const CornerList& corners, std::vector<uint32_t>& corner_copy);

}  // namespace gencode
