// The connectivity section's header (the spec's "Connectivity section"): the method byte, the
// cell size and count, then the method's fields. Method 1 (format 0.4, what the encoder writes):
// one flags byte for the topology, the prior and the range precision (and a varint range step),
// everything after it range-coded. Method 0 (formats 0.2 and 0.3, still decoded): a range byte,
// topology, prior, the irregular count and the coded part's size as separate fields, raw bits
// after the coded part (connectivity/legacy/method0.h).
//
// read_stream_info reads the header to fill the stream info; the decoder reads it again to
// decode: one parser, so that both refuse the same streams with the same messages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "connectivity/constants.h"
#include "gencode.h"

namespace gencode {

namespace connectivity {
constexpr uint8_t kMethodAdvancingFront = 0;  // method 0: raw seeds and apexes after the coded part
constexpr uint8_t kMethodPacked = 1;          // method 1: everything range-coded, the short flush
// Method 0's range byte: bit 7 the range kind, bit 6 "a varint step follows", else bits 0..5
// the fraction bits m in {0, 1, 2}. (Method 1's flags byte packs the same choices.)
constexpr uint32_t kRangeCircumradius = 0x80;
constexpr uint32_t kRangeExplicitStep = 0x40;
}  // namespace connectivity

// The range step s that options name (range_step, or 2^(16 - range_precision)); 0 when invalid.
inline uint32_t range_step_of(const ConnectivityOptions& options) {
  if (options.range_step != 0) return options.range_step <= connectivity::kMaxRangeStep ? options.range_step : 0;
  return options.range_precision <= 16 ? uint32_t(connectivity::kOctave >> options.range_precision) : 0;
}

struct ConnectivityHeader {
  uint32_t method = 0;
  uint32_t cell_size = 0;  // 2 .. 17
  uint64_t cell_count = 0;
  bool manifold = false;  // the topology field: the manifold prior holds
  ConnectivityOptions options;
  uint64_t irregular = 0;                   // method 0: the cells with a repeated vertex (method 1 codes the count)
  size_t coded_offset = 0, coded_size = 0;  // the range-coded part; method 0's raw bits follow it
};

// Reads and validates a connectivity section's header against the grid's dimension, the vertex
// count and the limits. cell_size and cell_count are set as soon as they are read.
Status connectivity_read_header(const uint8_t* data, size_t size, uint32_t dimension, uint64_t vertex_count,
                                const Limits& limits, ConnectivityHeader& header);

// Writes method 1's header (the coded part follows it).
void connectivity_write_header(uint32_t cell_size, uint64_t cell_count, const ConnectivityOptions& options,
                               bool manifold, std::vector<uint8_t>& out);

}  // namespace gencode
