#include "stream_format.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "binary32.h"
#include "byte_io.h"
#include "crc32c.h"
#include "message.h"

namespace gencode {
namespace {

// "0x%08X" by hand: snprintf would link printf's whole formatting engine (its float code too)
// into the WebAssembly decoder, about 8 KB of code for this one message.
std::string hex32(uint32_t v) {
  char text[] = "0x00000000";
  for (int i = 9; v != 0; --i, v >>= 4) text[i] = "0123456789ABCDEF"[v & 15];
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
  if (data == nullptr && size > 0) return failure("null stream");
  ByteReader r(data, size);
  if (size < 8) return failure({"not a GEncode stream: ", size, " bytes is shorter than the fixed header"});
  for (uint8_t m : kMagic)
    if (r.u8() != m) return failure("not a GEncode stream: bad magic");
  info.version_major = r.u8();
  info.version_minor = r.u8();
  if (info.version_major != kVersionMajor || info.version_minor > kVersionMinor)
    return failure({"unsupported stream version ", info.version_major, ".", info.version_minor, " (this decoder reads ",
                    kVersionMajor, ".0 to ", kVersionMajor, ".", kVersionMinor, ")"});
  info.flags = r.u16();
  if (info.flags & ~kKnownFlags) return failure({"unknown stream flags ", info.flags});
  const bool binary32 = info.flags & kFlagBinary32Grid;

  const uint64_t dimension = r.varint();
  if (r.failed()) return failure("truncated header (dimension)");
  if (dimension < 1 || dimension > kMaxDimension || dimension > limits.max_dimension)
    return failure({"ambient dimension ", dimension, " is outside 1..", std::min(kMaxDimension, limits.max_dimension)});
  const uint32_t d = uint32_t(dimension);
  Quantization& g = info.grid;
  g.dimension = d;
  g.bits = r.u8();
  if (r.failed()) return failure("truncated header (bits)");
  if (g.bits < kMinBits || g.bits > kMaxBits)
    return failure({"quantisation bits ", g.bits, " is outside ", kMinBits, "..", kMaxBits});
  info.vertex_count = r.varint();
  if (r.failed()) return failure("truncated header (vertex count)");
  if (info.vertex_count > limits.max_vertices || info.vertex_count > 0xFFFFFFFFull)
    return failure({"vertex count ", info.vertex_count, " exceeds the decoder limit of ", limits.max_vertices});
  // Fixed-size fields next: check the bytes are there before reading d + 1 of them.
  const size_t field = binary32 ? 4 : 8;
  if (r.remaining() < field * (size_t(d) + 1)) return failure("truncated header (grid)");
  g.step = binary32 ? double(r.f32()) : r.f64();
  if (!std::isfinite(g.step) || !(g.step > 0)) return failure("quantisation step must be positive and finite");
  g.origin.resize(d);
  for (double& o : g.origin) {
    o = binary32 ? double(r.f32()) : r.f64();
    if (!std::isfinite(o)) return failure("quantisation origin must be finite");
  }
  const uint64_t max_q = (uint64_t(1) << g.bits) - 1;
  g.extent.resize(d);
  for (uint32_t& e : g.extent) {
    const uint64_t v = r.varint();
    if (r.failed()) return failure("truncated header (extent)");
    if (v > max_q) return failure({"grid extent ", v, " exceeds 2^bits - 1"});
    e = uint32_t(v);
  }
  const uint64_t section_count = r.varint();
  if (r.failed()) return failure("truncated header (section count)");
  if (section_count > kMaxSections) return failure({"section count ", section_count, " exceeds ", kMaxSections});
  uint64_t total = 0;
  bool geometry = false, connectivity = false, mixed = false, checksum = false;
  for (uint64_t i = 0; i < section_count; ++i) {
    SectionInfo s;
    const uint64_t type = r.varint();
    s.size = r.varint();
    if (r.failed()) return failure("truncated section table");
    if (type == 0 || type > 0xFFFFFFFFull) return failure({"invalid section type ", type});
    s.type = uint32_t(type);
    if (s.type == uint32_t(SectionType::Geometry)) {
      if (geometry) return failure("more than one geometry section");
      geometry = true;
    } else if (s.type == uint32_t(SectionType::Connectivity)) {
      if (connectivity) return failure("more than one connectivity section");
      connectivity = true;
    } else if (s.type == uint32_t(SectionType::Mixed)) {
      if (mixed) return failure("more than one mixed section");
      mixed = true;
    } else if (s.type == uint32_t(SectionType::Attribute)) {
      // Read below, once the connectivity header is known.
    } else if (s.type == uint32_t(SectionType::Checksum)) {
      // Last, so that it covers every other byte (the writer appends it after the rest).
      if (i + 1 != section_count) return failure("the checksum section is not the last section");
      if (s.size != kChecksumBytes) return failure({"the checksum section holds ", s.size, " bytes, not 4"});
      checksum = true;
    } else if (s.type < kFirstAncillarySection) {
      return failure({"unknown critical section type ", s.type, " (the stream needs a newer decoder)"});
    }
    if (s.size > size) return failure({"section ", i, " is larger than the stream"});
    total += s.size;
    info.sections.push_back(s);
  }
  if (mixed && (geometry || connectivity))
    return failure("a mixed section replaces the geometry and connectivity sections: the stream has both");
  if (!geometry && !mixed) return failure("the stream has no geometry section");
  info.method = mixed ? Method::Mixed : Method::Classic;
  info.header_bytes = r.position();
  if (total != r.remaining())
    return failure({"the sections declare ", total, " bytes, the stream holds ", r.remaining(), " after the header",
                    (total > r.remaining() ? " (truncated stream)" : " (trailing bytes)")});
  uint64_t offset = info.header_bytes;
  for (SectionInfo& s : info.sections) {
    s.offset = offset;
    offset += s.size;
    if ((s.type == uint32_t(SectionType::Geometry) || s.type == uint32_t(SectionType::Mixed)) &&
        info.vertex_count > limits.max_vertices_per_byte * (s.size + 1))
      return failure({"the geometry section (", s.size, " bytes) cannot hold ", info.vertex_count,
                      " vertices within the decoder's limits"});
  }
  info.total_bytes = size;
  if (checksum) {
    ByteReader stored(data + size - kChecksumBytes, kChecksumBytes);
    const uint32_t expected = stored.u32(), actual = crc32c(data, size - kChecksumBytes);
    if (expected != actual)
      return failure(
          {"checksum mismatch: the stream is corrupt (CRC-32C ", hex32(actual), ", stored ", hex32(expected), ")"});
    info.checksum = true;
  }
  return Status::success();
}

}  // namespace gencode
