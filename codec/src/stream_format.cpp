#include "stream_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "binary32.h"
#include "byte_io.h"
#include "crc32c.h"

namespace gencode {
namespace {

std::string hex32(uint32_t v) {
  char text[11];
  std::snprintf(text, sizeof text, "0x%08X", v);
  return text;
}

}  // namespace

void write_stream(const Quantization& grid, uint64_t vertex_count, const std::vector<SectionPayload>& sections,
                  std::vector<uint8_t>& out, const StreamLayout& layout) {
  const bool checksum = layout.checksum;
  bool binary32 = layout.binary32_grid && fits_binary32(grid.step);
  for (double o : grid.origin) binary32 = binary32 && fits_binary32(o);
  uint32_t minor = layout.version_minor;
  for (const SectionPayload& s : sections)
    if (s.type == uint32_t(SectionType::Mixed)) minor = std::max(minor, kVersionMinorMixed);
  if (binary32) minor = std::max(minor, kVersionMinorBinary32Grid);
  ByteWriter w(out);
  w.bytes(kMagic, 4);
  w.u8(kVersionMajor);
  w.u8(minor);
  w.u16(binary32 ? kFlagBinary32Grid : 0);
  w.varint(grid.dimension);
  w.u8(grid.bits);
  w.varint(vertex_count);
  if (binary32) {
    w.f32(float(grid.step));
    for (double o : grid.origin) w.f32(float(o));
  } else {
    w.f64(grid.step);
    for (double o : grid.origin) w.f64(o);
  }
  for (uint32_t e : grid.extent) w.varint(e);
  w.varint(sections.size() + (checksum ? 1 : 0));
  for (const SectionPayload& s : sections) {
    w.varint(s.type);
    w.varint(s.bytes.size());
  }
  if (checksum) {
    w.varint(uint32_t(SectionType::Checksum));
    w.varint(kChecksumBytes);
  }
  for (const SectionPayload& s : sections) w.bytes(s.bytes.data(), s.bytes.size());
  if (checksum) w.u32(crc32c(out.data(), out.size()));
}

Status parse_stream(const uint8_t* data, size_t size, const Limits& limits, StreamInfo& info) {
  info = StreamInfo{};
  if (data == nullptr && size > 0) return Status::failure("null stream");
  ByteReader r(data, size);
  if (size < 8)
    return Status::failure("not a GEncode stream: " + std::to_string(size) + " bytes is shorter than the fixed header");
  for (uint8_t m : kMagic)
    if (r.u8() != m) return Status::failure("not a GEncode stream: bad magic");
  info.version_major = r.u8();
  info.version_minor = r.u8();
  if (info.version_major != kVersionMajor || info.version_minor > kVersionMinor)
    return Status::failure("unsupported stream version " + std::to_string(info.version_major) + "." +
                           std::to_string(info.version_minor) + " (this decoder reads " +
                           std::to_string(kVersionMajor) + ".0 to " + std::to_string(kVersionMajor) + "." +
                           std::to_string(kVersionMinor) + ")");
  info.flags = r.u16();
  if (info.flags & ~kKnownFlags) return Status::failure("unknown stream flags " + std::to_string(info.flags));
  const bool binary32 = info.flags & kFlagBinary32Grid;

  const uint64_t dimension = r.varint();
  if (r.failed()) return Status::failure("truncated header (dimension)");
  if (dimension < 1 || dimension > kMaxDimension || dimension > limits.max_dimension)
    return Status::failure("ambient dimension " + std::to_string(dimension) + " is outside 1.." +
                           std::to_string(std::min(kMaxDimension, limits.max_dimension)));
  const uint32_t d = uint32_t(dimension);
  Quantization& g = info.grid;
  g.dimension = d;
  g.bits = r.u8();
  if (r.failed()) return Status::failure("truncated header (bits)");
  if (g.bits < kMinBits || g.bits > kMaxBits)
    return Status::failure("quantisation bits " + std::to_string(g.bits) + " is outside " + std::to_string(kMinBits) +
                           ".." + std::to_string(kMaxBits));
  info.vertex_count = r.varint();
  if (r.failed()) return Status::failure("truncated header (vertex count)");
  if (info.vertex_count > limits.max_vertices || info.vertex_count > 0xFFFFFFFFull)
    return Status::failure("vertex count " + std::to_string(info.vertex_count) + " exceeds the decoder limit of " +
                           std::to_string(limits.max_vertices));
  // Fixed-size fields next: check the bytes are there before reading d + 1 of them.
  const size_t field = binary32 ? 4 : 8;
  if (r.remaining() < field * (size_t(d) + 1)) return Status::failure("truncated header (grid)");
  g.step = binary32 ? double(r.f32()) : r.f64();
  if (!std::isfinite(g.step) || !(g.step > 0)) return Status::failure("quantisation step must be positive and finite");
  g.origin.resize(d);
  for (double& o : g.origin) {
    o = binary32 ? double(r.f32()) : r.f64();
    if (!std::isfinite(o)) return Status::failure("quantisation origin must be finite");
  }
  const uint64_t max_q = (uint64_t(1) << g.bits) - 1;
  g.extent.resize(d);
  for (uint32_t& e : g.extent) {
    const uint64_t v = r.varint();
    if (r.failed()) return Status::failure("truncated header (extent)");
    if (v > max_q) return Status::failure("grid extent " + std::to_string(v) + " exceeds 2^bits - 1");
    e = uint32_t(v);
  }
  const uint64_t section_count = r.varint();
  if (r.failed()) return Status::failure("truncated header (section count)");
  if (section_count > kMaxSections)
    return Status::failure("section count " + std::to_string(section_count) + " exceeds " +
                           std::to_string(kMaxSections));
  uint64_t total = 0;
  bool geometry = false, connectivity = false, mixed = false, checksum = false;
  for (uint64_t i = 0; i < section_count; ++i) {
    SectionInfo s;
    const uint64_t type = r.varint();
    s.size = r.varint();
    if (r.failed()) return Status::failure("truncated section table");
    if (type == 0 || type > 0xFFFFFFFFull) return Status::failure("invalid section type " + std::to_string(type));
    s.type = uint32_t(type);
    if (s.type == uint32_t(SectionType::Geometry)) {
      if (geometry) return Status::failure("more than one geometry section");
      geometry = true;
    } else if (s.type == uint32_t(SectionType::Connectivity)) {
      if (connectivity) return Status::failure("more than one connectivity section");
      connectivity = true;
    } else if (s.type == uint32_t(SectionType::Mixed)) {
      if (mixed) return Status::failure("more than one mixed section");
      mixed = true;
    } else if (s.type == uint32_t(SectionType::Attribute)) {
      // Read below, once the connectivity header is known.
    } else if (s.type == uint32_t(SectionType::Checksum)) {
      // Last, so that it covers every other byte (the writer appends it after the rest).
      if (i + 1 != section_count) return Status::failure("the checksum section is not the last section");
      if (s.size != kChecksumBytes)
        return Status::failure("the checksum section holds " + std::to_string(s.size) + " bytes, not 4");
      checksum = true;
    } else if (s.type < kFirstAncillarySection) {
      return Status::failure("unknown critical section type " + std::to_string(s.type) +
                             " (the stream needs a newer decoder)");
    }
    if (s.size > size) return Status::failure("section " + std::to_string(i) + " is larger than the stream");
    total += s.size;
    info.sections.push_back(s);
  }
  if (mixed && (geometry || connectivity))
    return Status::failure("a mixed section replaces the geometry and connectivity sections: the stream has both");
  if (!geometry && !mixed) return Status::failure("the stream has no geometry section");
  info.method = mixed ? Method::Mixed : Method::Classic;
  info.header_bytes = r.position();
  if (total != r.remaining())
    return Status::failure("the sections declare " + std::to_string(total) + " bytes, the stream holds " +
                           std::to_string(r.remaining()) + " after the header" +
                           (total > r.remaining() ? " (truncated stream)" : " (trailing bytes)"));
  uint64_t offset = info.header_bytes;
  for (SectionInfo& s : info.sections) {
    s.offset = offset;
    offset += s.size;
    if ((s.type == uint32_t(SectionType::Geometry) || s.type == uint32_t(SectionType::Mixed)) &&
        info.vertex_count > limits.max_vertices_per_byte * (s.size + 1))
      return Status::failure("the geometry section (" + std::to_string(s.size) + " bytes) cannot hold " +
                             std::to_string(info.vertex_count) + " vertices within the decoder's limits");
  }
  info.total_bytes = size;
  if (checksum) {
    ByteReader stored(data + size - kChecksumBytes, kChecksumBytes);
    const uint32_t expected = stored.u32(), actual = crc32c(data, size - kChecksumBytes);
    if (expected != actual)
      return Status::failure("checksum mismatch: the stream is corrupt (CRC-32C " + hex32(actual) + ", stored " +
                             hex32(expected) + ")");
    info.checksum = true;
  }
  return Status::success();
}

}  // namespace gencode
