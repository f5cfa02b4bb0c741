// Connectivity method 0 (formats 0.2 and 0.3), decoded only: the encoder writes method 1 since
// format 0.4. Kept apart, as zstd keeps lib/legacy/, so that the current method reads without
// it. Method 0 codes the same symbols as method 1 (the coder's Algorithm 2 decodes both) but
// keeps the raw vertex indices (irregular cells, every seed cell's vertices, raw apexes) as
// fixed-width bits after the range-coded part, and its header holds as separate fields what
// method 1 packs into a flags byte or codes.
#pragma once

#include <cstddef>
#include <cstdint>

#include "byte_io.h"
#include "connectivity/header.h"
#include "gencode.h"
#include "range_coder.h"

namespace gencode {
namespace connectivity {
namespace legacy {

// The header's fields after the cell count: the range byte (and a varint step when it says
// so), topology, prior, the irregular cells' count, the coded part's size.
inline void read_method0_fields(ByteReader& r, uint32_t& range_byte, uint64_t& step, uint32_t& topology,
                                uint32_t& prior, uint64_t& irregular, uint64_t& coded_size) {
  range_byte = r.u8();
  if ((range_byte & 0x7F) == kRangeExplicitStep) step = r.varint();
  topology = r.u8();
  prior = r.u8();
  irregular = r.varint();
  coded_size = r.varint();
}

// Where the decoder reads method 0's vertex indices: index_bits-wide raw bits after the coded
// part. (The coder's PackedIndices is method 1's: bypass bits and seeds by rank.)
class Method0Indices {
 public:
  Method0Indices(const uint8_t* raw, size_t raw_size, size_t vertex_count, uint32_t index_bits)
      : raw_(raw, raw_size), vertex_count_(vertex_count), index_bits_(index_bits) {}

  static constexpr uint32_t kVirtualZeros = 0;  // the range decoder's: method 0 flushed in full

  // The header's count: method 0 stores it.
  Status irregular_count(const ConnectivityHeader& header, RangeDecoder&, uint64_t& irregular) {
    irregular = header.irregular;
    return Status::success();
  }
  bool read_index(uint32_t& v) {
    v = raw_.get_bits(index_bits_);
    return v < vertex_count_ && !raw_.overrun();
  }
  // A seed cell: its vertices as raw indices. An error message, or null.
  template <class Ranges>
  const char* read_seed(uint32_t* tuple, uint32_t cell_size, Ranges&) {
    for (uint32_t j = 0; j < cell_size; ++j)
      if (!read_index(tuple[j])) return "connectivity section: bad or truncated seed cell";
    return nullptr;
  }
  Status finish(const RangeDecoder& dec) const {
    if (dec.overrun() || raw_.overrun()) return Status::failure("connectivity section is truncated");
    if (raw_.bytes_used() != raw_.size())
      return Status::failure("connectivity section: unused bytes after the raw bits");
    return Status::success();
  }

 private:
  RawBitReader raw_;
  size_t vertex_count_;
  uint32_t index_bits_;
};

}  // namespace legacy
}  // namespace connectivity
}  // namespace gencode
