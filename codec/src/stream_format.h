// The GEncode stream container: magic, version, flags, header (dimension, vertex count,
// quantisation grid), a table of sections with byte lengths, then the sections' payloads.
// Specified in extension_spec/README.md, "Stream container".
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "gencode.h"

namespace gencode {

constexpr uint8_t kMagic[4] = {'G', 'E', 'N', 'C'};
constexpr uint32_t kMaxSections = 64;
// Section types below this value are critical: a decoder that does not know one refuses the
// stream. Types at or above it are ancillary and may be skipped.
constexpr uint32_t kFirstAncillarySection = 64;
// The checksum section's payload: a u32, the CRC-32C.
constexpr uint32_t kChecksumBytes = 4;

struct SectionPayload {
  uint32_t type;
  std::vector<uint8_t> bytes;
};

// Stream header flags (a u16).
constexpr uint32_t kFlagBinary32Grid = 1;  // format 0.6: step and origin are binary32
constexpr uint32_t kKnownFlags = kFlagBinary32Grid;
constexpr uint32_t kVersionMinorBinary32Grid = 6;  // binary32 grids, in the header or an attribute

struct StreamLayout {
  // A checksum section (type 65) ends the stream: the CRC-32C of every byte before its value.
  bool checksum = false;
  // Write the grid's step and origin as binary32 when each of them is exactly a binary32 value.
  bool binary32_grid = false;
  // The lowest minor version the sections need (a section with a 0.6 feature, say); the header
  // and the section types may raise it.
  uint32_t version_minor = kVersionMinorClassic;
};

// The version label is the lowest minor version with every feature the stream uses.
void write_stream(const Quantization& grid, uint64_t vertex_count, const std::vector<SectionPayload>& sections,
                  std::vector<uint8_t>& out, const StreamLayout& layout = {});

// Reads and validates the header and the section table (each section's type, size and offset),
// and checks the checksum when the stream has one: the container only frames the sections.
// Each stage reads its own sections' headers (the cells and the attributes of StreamInfo):
// read_stream_info, in pipeline.cpp, calls them next.
Status parse_stream(const uint8_t* data, size_t size, const Limits& limits, StreamInfo& info);

}  // namespace gencode
