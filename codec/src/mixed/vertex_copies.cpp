// VertexCopies: see vertex_copies.h. One pass over the corners, written once for both sides.
#include "mixed/vertex_copies.h"

#include <algorithm>

namespace gencode {

namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;

struct CopyModels {
  BitModel same[8];   // [position has 2+ copies][reference from the parent][previous corner differed]
  BitModel fresh[3];  // [copies - 2, at most 2]
};

uint32_t bit_length(uint32_t v) { return v == 0 ? 0 : 32u - uint32_t(__builtin_clz(v)); }

template <bool kEncoding, class Coder>
Status code_copies(Coder& coder, const CornerList& corners, std::vector<uint32_t>& corner_copy) {
  const size_t n = corners.position.size();
  std::vector<uint32_t> copies(corners.positions, 0), last(corners.positions, kNone);
  std::vector<uint32_t> vertex_copy;  // encoder: input vertex -> its copy number
  if constexpr (kEncoding) {
    uint32_t max_vertex = 0;
    for (uint32_t v : corners.vertex) max_vertex = std::max(max_vertex, v);
    vertex_copy.assign(size_t(max_vertex) + 1, kNone);
  }
  corner_copy.assign(n, 0);
  CopyModels m;
  for (size_t t = 0; t * 3 < n; ++t) {
    uint32_t differed = 0;
    const uint32_t parent = corners.parent[t];
    for (uint32_t j = 0; j < 3; ++j) {
      const size_t corner = t * 3 + j;
      const uint32_t p = corners.position[corner];
      uint32_t copy = 0;
      if constexpr (kEncoding) {
        const uint32_t v = corners.vertex[corner];
        copy = vertex_copy[v] != kNone ? vertex_copy[v] : copies[p];  // a first appearance: the next copy
      }
      if (copies[p] == 0) {
        copy = 0;
      } else {
        uint32_t ref = last[p], from_parent = 0;
        if (parent != kNone)
          for (uint32_t k = 0; k < 3; ++k)
            if (corners.position[size_t(parent) * 3 + k] == p)
              ref = corner_copy[size_t(parent) * 3 + k], from_parent = 1;
        const uint32_t ctx = (copies[p] > 1) + 2 * from_parent + 4 * differed;
        if (coder.bit(m.same[ctx], copy == ref)) {
          copy = ref;
        } else {
          differed = 1;
          bool fresh = true;
          if (copies[p] > 1) fresh = coder.bit(m.fresh[std::min(copies[p] - 2, 2u)], copy == copies[p]);
          if (fresh) {
            copy = copies[p];
          } else {
            // One of the other copies, numbered without the reference.
            uint32_t index = 0;
            if constexpr (kEncoding) index = copy < ref ? copy : copy - 1;
            index = coder.bypass(index, bit_length(copies[p] - 2));
            if (index >= copies[p] - 1) return Status::failure("mixed section: copy index out of range");
            copy = index < ref ? index : index + 1;
          }
        }
      }
      if constexpr (kEncoding) vertex_copy[corners.vertex[corner]] = copy;
      if (copy == copies[p]) ++copies[p];
      last[p] = copy;
      corner_copy[corner] = copy;
    }
  }
  return Status::success();
}

struct EncodeCopies {
  RangeEncoder& enc;
  uint32_t bit(BitModel& m, uint32_t b) { return enc.encode(m, b), b; }
  uint32_t bypass(uint32_t v, uint32_t bits) { return bits ? (enc.encode_bypass(v, bits), v) : v; }
};
struct DecodeCopies {
  RangeDecoder& dec;
  uint32_t bit(BitModel& m, uint32_t) { return dec.decode(m); }
  uint32_t bypass(uint32_t, uint32_t bits) { return bits ? dec.decode_bypass(bits) : 0; }
};

}  // namespace

void encode_vertex_copies(RangeEncoder& enc, const CornerList& corners, std::vector<uint32_t>& corner_copy) {
  EncodeCopies coder{enc};
  code_copies<true>(coder, corners, corner_copy);
}

Status decode_vertex_copies(RangeDecoder& dec, const CornerList& corners, std::vector<uint32_t>& corner_copy) {
  DecodeCopies coder{dec};
  return code_copies<false>(coder, corners, corner_copy);
}

}  // namespace gencode
