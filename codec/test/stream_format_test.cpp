#include "stream_format.h"

#include <gtest/gtest.h>

#include <chrono>

#include "gencode.h"
#include "test_points.h"

namespace gencode {
namespace {

std::vector<uint8_t> sample_stream(size_t n = 400, uint32_t d = 3, bool checksum = true) {
  const auto p = testing::sphere_points(n, 11);
  std::vector<double> q(p.begin(), p.begin() + n * 3);
  if (d != 3) q = testing::uniform_points(n, d, 5);
  q.insert(q.end(), q.begin(), q.begin() + 5 * d);  // a few coincident vertices
  EncodeResult enc;
  EncodeOptions options{12};
  options.checksum = checksum;
  EXPECT_TRUE(encode_points(q.data(), q.size() / d, d, options, enc));
  return enc.stream;
}

TEST(StreamFormat, HeaderFieldsRoundTrip) {
  const auto s = sample_stream();
  StreamInfo info;
  ASSERT_TRUE(read_stream_info(s.data(), s.size(), info));
  EXPECT_EQ(info.version_major, kVersionMajor);
  EXPECT_EQ(info.version_minor, kVersionMinorClassic);  // classic streams keep the 0.4 label
  EXPECT_EQ(info.vertex_count, 405u);
  EXPECT_EQ(info.grid.dimension, 3u);
  EXPECT_EQ(info.grid.bits, 12u);
  ASSERT_EQ(info.sections.size(), 2u);  // the geometry, then the checksum (on by default)
  EXPECT_EQ(info.sections[0].type, uint32_t(SectionType::Geometry));
  EXPECT_EQ(info.sections[1].type, uint32_t(SectionType::Checksum));
  EXPECT_EQ(info.sections[0].offset + info.sections[0].size, info.sections[1].offset);
  EXPECT_EQ(info.sections[1].offset + info.sections[1].size, s.size());
  EXPECT_TRUE(info.checksum);
  EXPECT_EQ(info.total_bytes, s.size());
  EXPECT_EQ(std::string(s.begin(), s.begin() + 4), "GENC");
}

TEST(StreamFormat, EveryPrefixIsRefusedCleanly) {
  for (uint32_t d : {3u, 5u}) {
    const auto s = sample_stream(300, d);
    for (size_t len = 0; len < s.size(); ++len) {
      DecodedMesh out;
      Status st = decode(s.data(), len, out);
      EXPECT_FALSE(st) << "prefix " << len;
      EXPECT_FALSE(st.message.empty());
    }
  }
}

TEST(StreamFormat, FlippedBytesNeverCrashOrHang) {
  const auto s = sample_stream(800, 3, false);  // no checksum: the geometry decoder itself is tested
  size_t refused = 0, decoded = 0;
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < s.size(); ++i) {
    for (uint8_t mask : {0x01, 0x80, 0xFF}) {
      auto t = s;
      t[i] ^= mask;
      DecodedMesh out;
      Status st = decode(t.data(), t.size(), out);
      if (st) {
        ++decoded;
        EXPECT_EQ(out.grid_coords.size(), out.info.vertex_count * out.info.grid.dimension);
      } else {
        ++refused;
        EXPECT_FALSE(st.message.empty());
      }
    }
  }
  EXPECT_GT(refused, 0u);
  // Bounded work: every loop of the decoder is bounded by the header's counts.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 120.0);
}

TEST(StreamFormat, HostileHeadersAreRefusedBeforeAllocating) {
  Quantization g;
  g.dimension = 3;
  g.bits = 12;
  g.origin = {0, 0, 0};
  g.extent = {4095, 4095, 4095};
  std::vector<SectionPayload> sections{{uint32_t(SectionType::Geometry), {0, 1, 2, 3, 4}}};
  auto make = [&](uint64_t n) {
    std::vector<uint8_t> out;
    write_stream(g, n, sections, out);
    return out;
  };
  DecodedMesh out;
  Status st = decode(make(uint64_t(1) << 40).data(), make(uint64_t(1) << 40).size(), out);
  EXPECT_FALSE(st);
  EXPECT_NE(st.message.find("limit"), std::string::npos) << st.message;
  const auto big = make(1000000);  // allowed by max_vertices, not by 6 bytes of geometry
  st = decode(big.data(), big.size(), out);
  EXPECT_FALSE(st);
  EXPECT_NE(st.message.find("cannot hold"), std::string::npos) << st.message;
  EXPECT_TRUE(out.grid_coords.empty());

  auto s = sample_stream();
  auto bad_magic = s;
  bad_magic[0] = 'X';
  EXPECT_NE(decode(bad_magic.data(), bad_magic.size(), out).message.find("magic"), std::string::npos);
  auto newer = s;
  newer[5] = kVersionMinor + 1;
  EXPECT_NE(decode(newer.data(), newer.size(), out).message.find("version"), std::string::npos);
  auto trailing = s;
  trailing.push_back(0);
  EXPECT_NE(decode(trailing.data(), trailing.size(), out).message.find("trailing"), std::string::npos);
  Limits strict;
  strict.max_vertices = 10;
  EXPECT_FALSE(decode(s.data(), s.size(), out, strict));
}

TEST(StreamFormat, UnknownSectionsCriticalOrAncillary) {
  Quantization g;
  std::vector<uint32_t> q;
  const double p[] = {0, 0, 1, 1, 2, 0};
  ASSERT_TRUE(quantize(p, 3, 2, 8, g, q));
  EncodeResult enc;
  ASSERT_TRUE(encode_points(p, 3, 2, EncodeOptions{8}, enc));
  StreamInfo info;
  ASSERT_TRUE(read_stream_info(enc.stream.data(), enc.stream.size(), info));
  const auto& geo = info.sections[0];
  std::vector<uint8_t> geometry(enc.stream.begin() + geo.offset, enc.stream.begin() + geo.offset + geo.size);
  for (uint32_t type : {7u, 100u}) {
    std::vector<uint8_t> out;
    write_stream(g, 3, {{1, geometry}, {type, {9, 9, 9}}}, out);
    DecodedMesh dec;
    Status st = decode(out.data(), out.size(), dec);
    EXPECT_EQ(bool(st), type >= kFirstAncillarySection) << type << ": " << st.message;
  }
}

}  // namespace
}  // namespace gencode
