// The checksum section (bitstream.md, "Checksum section"): CRC-32C against published vectors
// and a bitwise reference, the section's rules, and what it buys: streams with a few bytes
// changed are refused instead of decoding to other content.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "crc32c.h"
#include "gencode.h"
#include "stream_format.h"
#include "test_points.h"

namespace gencode {
namespace {

uint32_t bitwise_crc32c(const uint8_t* data, size_t size) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) {
    c ^= data[i];
    for (int b = 0; b < 8; ++b) c = (c >> 1) ^ ((c & 1) ? 0x82F63B78u : 0);
  }
  return ~c;
}

TEST(Checksum, Crc32cKnownAnswers) {
  const std::string digits = "123456789";
  EXPECT_EQ(crc32c(reinterpret_cast<const uint8_t*>(digits.data()), digits.size()), 0xE3069283u);
  EXPECT_EQ(crc32c(nullptr, 0), 0u);
  // RFC 3720 (iSCSI), B.4: 32 bytes of zeros, of ones, incrementing, decrementing.
  uint8_t b[32];
  for (uint8_t& x : b) x = 0;
  EXPECT_EQ(crc32c(b, 32), 0x8A9136AAu);
  for (uint8_t& x : b) x = 0xFF;
  EXPECT_EQ(crc32c(b, 32), 0x62A8AB43u);
  for (int i = 0; i < 32; ++i) b[i] = uint8_t(i);
  EXPECT_EQ(crc32c(b, 32), 0x46DD794Eu);
  for (int i = 0; i < 32; ++i) b[i] = uint8_t(31 - i);
  EXPECT_EQ(crc32c(b, 32), 0x113FDB5Cu);
}

TEST(Checksum, SlicingMatchesTheBitwiseDefinition) {
  std::mt19937 rng(65);
  std::vector<uint8_t> data(300);
  for (uint8_t& x : data) x = uint8_t(rng());
  for (size_t start = 0; start < 9; ++start)
    for (size_t size = 0; start + size <= data.size(); size += 7)
      ASSERT_EQ(crc32c(data.data() + start, size), bitwise_crc32c(data.data() + start, size)) << start << " " << size;
}

// A bumpy grid surface with normals and texture coordinates.
struct Surface {
  std::vector<double> coords, normals, uvs;
  std::vector<uint32_t> triangles;
  MeshInput input;
};

void make_surface(Surface& s, uint32_t side) {
  for (uint32_t y = 0; y < side; ++y)
    for (uint32_t x = 0; x < side; ++x) {
      const double h = 0.2 * std::sin(0.7 * x) * std::cos(0.5 * y);
      s.coords.insert(s.coords.end(), {double(x), double(y), h});
      s.normals.insert(s.normals.end(), {0.0, 0.6, 0.8});
      s.uvs.insert(s.uvs.end(), {double(x) / side, double(y) / side});
    }
  for (uint32_t y = 0; y + 1 < side; ++y)
    for (uint32_t x = 0; x + 1 < side; ++x) {
      const uint32_t a = y * side + x;
      s.triangles.insert(s.triangles.end(), {a, a + 1, a + side + 1, a, a + side + 1, a + side});
    }
  s.input.coords = s.coords.data();
  s.input.vertex_count = s.coords.size() / 3;
  s.input.dimension = 3;
  s.input.cell_size = 3;
  s.input.cells = s.triangles.data();
  s.input.cell_count = s.triangles.size() / 3;
  AttributeInput normal, uv;
  normal.id = 1, normal.kind = AttributeKind::Normal, normal.components = 3, normal.bits = 10;
  normal.values = s.normals.data();
  uv.id = 2, uv.kind = AttributeKind::Generic, uv.components = 2, uv.bits = 12, uv.values = s.uvs.data();
  s.input.attributes = {normal, uv};
}

// Both streams decode, to the same positions, cells and attributes.
void expect_same_content(const std::vector<uint8_t>& x, const std::vector<uint8_t>& y) {
  DecodedMesh a, b;
  ASSERT_TRUE(decode(x.data(), x.size(), a));
  ASSERT_TRUE(decode(y.data(), y.size(), b));
  EXPECT_EQ(a.grid_coords, b.grid_coords);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.attributes, b.attributes);
}

std::vector<uint8_t> encoded(const MeshInput& input, bool checksum, Method method = Method::Classic) {
  EncodeOptions options;
  options.checksum = checksum;
  options.method = method;
  EncodeResult enc;
  EXPECT_TRUE(encode(input, options, enc));
  return enc.stream;
}

TEST(Checksum, OnByDefaultLastSectionSixBytes) {
  Surface s;
  make_surface(s, 12);
  EXPECT_TRUE(EncodeOptions{}.checksum);
  for (Method method : {Method::Classic, Method::Mixed}) {
    const auto with = encoded(s.input, true, method), without = encoded(s.input, false, method);
    EXPECT_EQ(with.size(), without.size() + 6);  // table entry (65, 4) and the u32
    StreamInfo info, plain;
    ASSERT_TRUE(read_stream_info(with.data(), with.size(), info));
    ASSERT_TRUE(read_stream_info(without.data(), without.size(), plain));
    EXPECT_TRUE(info.checksum);
    EXPECT_FALSE(plain.checksum);
    EXPECT_EQ(info.version_minor, plain.version_minor);  // the label does not change
    ASSERT_EQ(info.sections.size(), plain.sections.size() + 1);
    EXPECT_EQ(info.sections.back().type, uint32_t(SectionType::Checksum));
    EXPECT_EQ(info.sections.back().size, 4u);
    EXPECT_EQ(info.sections.back().offset, with.size() - 4);
    const uint32_t stored = uint32_t(with[with.size() - 4]) | uint32_t(with[with.size() - 3]) << 8 |
                            uint32_t(with[with.size() - 2]) << 16 | uint32_t(with[with.size() - 1]) << 24;
    EXPECT_EQ(stored, bitwise_crc32c(with.data(), with.size() - 4));
    expect_same_content(with, without);
  }
}

// The section table's last entry, (65, 4), is the stream's bytes header_bytes - 2 and - 1.
size_t checksum_type_byte(const std::vector<uint8_t>& stream) {
  StreamInfo info;
  EXPECT_TRUE(read_stream_info(stream.data(), stream.size(), info));
  return size_t(info.header_bytes) - 2;
}

TEST(Checksum, SectionRules) {
  Surface s;
  make_surface(s, 8);
  const auto good = encoded(s.input, true);
  const size_t type_at = checksum_type_byte(good);
  ASSERT_EQ(good[type_at], 65);
  ASSERT_EQ(good[type_at + 1], 4);
  DecodedMesh out;
  auto expect_refused = [&](std::vector<uint8_t> t, const char* text) {
    const Status st = decode(t.data(), t.size(), out);
    EXPECT_FALSE(st) << text;
    EXPECT_NE(st.message.find(text), std::string::npos) << st.message;
  };
  ASSERT_GT(good.size(), type_at + 6);
  auto damaged = good;
  damaged[good.size() - 1] ^= 1;  // the stored value
  expect_refused(damaged, "checksum mismatch");
  damaged = good;
  damaged[type_at - 3] ^= 0x10;  // a size in the table: the sections no longer add up
  expect_refused(damaged, "sections declare");
  damaged = good;
  damaged[5] = 0;  // version 0.0 is valid: only the checksum catches it
  expect_refused(damaged, "checksum mismatch");

  // Rebuilt tables: the checksum section first, twice, of 3 or 5 bytes.
  StreamInfo info;
  ASSERT_TRUE(read_stream_info(good.data(), good.size(), info));
  std::vector<SectionPayload> sections;
  for (const SectionInfo& si : info.sections)
    if (si.type != uint32_t(SectionType::Checksum))
      sections.push_back({si.type, {good.begin() + si.offset, good.begin() + si.offset + si.size}});
  const SectionPayload four{uint32_t(SectionType::Checksum), {1, 2, 3, 4}};
  std::vector<uint8_t> t;
  auto first = sections;
  first.insert(first.begin(), four);
  write_stream(info.grid, info.vertex_count, first, t);
  expect_refused(t, "not the last section");
  t.clear();
  write_stream(info.grid, info.vertex_count, sections, t, StreamLayout{true});
  ASSERT_TRUE(decode(t.data(), t.size(), out));  // the rebuilt stream is good
  auto twice = sections;
  twice.push_back(four);
  t.clear();
  write_stream(info.grid, info.vertex_count, twice, t, StreamLayout{true});
  expect_refused(t, "not the last section");
  for (size_t size : {3u, 5u}) {
    auto odd = sections;
    odd.push_back({uint32_t(SectionType::Checksum), std::vector<uint8_t>(size, 0)});
    t.clear();
    write_stream(info.grid, info.vertex_count, odd, t);
    expect_refused(t, "not 4");
  }
  // A decoder that does not know type 65 skips it as any ancillary section: renumbered to 100,
  // the stream decodes to the same content.
  auto renamed = good;
  renamed[type_at] = 100;
  expect_same_content(renamed, good);
}

// Of 800 streams with 1 to 3 random bytes changed (each to another value), how many still
// decode without an error: without the checksum, and with it. With it, the only way through is
// to change the checksum's own table entry into another ancillary type (then skipped, as an
// older decoder would); every other change is refused.
TEST(Checksum, CorruptedStreamsAreRefused) {
  Surface s;
  make_surface(s, 16);
  const auto points = testing::sphere_points(300, 3);
  MeshInput cloud;
  cloud.coords = points.data();
  cloud.vertex_count = 300;
  cloud.dimension = 3;
  const std::vector<uint8_t> plain[3] = {encoded(s.input, false), encoded(s.input, false, Method::Mixed),
                                         encoded(cloud, false)};
  const std::vector<uint8_t> checked[3] = {encoded(s.input, true), encoded(s.input, true, Method::Mixed),
                                           encoded(cloud, true)};
  std::mt19937 rng(15);
  size_t decoded_plain = 0, decoded_checked = 0, through_type_byte = 0;
  const size_t trials = 800;
  for (size_t trial = 0; trial < trials; ++trial) {
    const size_t which = trial % 3, changes = 1 + rng() % 3;
    for (int with = 0; with < 2; ++with) {
      auto t = with ? checked[which] : plain[which];
      const size_t type_at = with ? checksum_type_byte(t) : t.size();
      bool type_changed = false;
      for (size_t c = 0; c < changes; ++c) {
        const size_t at = rng() % t.size();
        t[at] = uint8_t(t[at] + 1 + rng() % 255);
        type_changed = type_changed || at == type_at;
      }
      DecodedMesh out;
      const bool ok = bool(decode(t.data(), t.size(), out));
      if (!with) decoded_plain += ok;
      if (with && ok) {
        ++decoded_checked;
        through_type_byte += type_changed;
        EXPECT_TRUE(type_changed) << "trial " << trial << " decoded with a checksum";
      }
    }
  }
  std::printf(
      "of %zu streams with 1-3 bytes changed: %zu decode without the checksum, %zu with it (%zu by the "
      "checksum's type byte)\n",
      trials, decoded_plain, decoded_checked, through_type_byte);
  EXPECT_GT(decoded_plain, trials / 10);  // what the check is for
  EXPECT_EQ(decoded_checked, through_type_byte);
}

}  // namespace
}  // namespace gencode
