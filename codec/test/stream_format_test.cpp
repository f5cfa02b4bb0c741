#include "stream_format.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <limits>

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
  EXPECT_EQ(info.version_minor, 6u);  // its grid is binary32, a 0.6 feature
  EXPECT_EQ(info.flags, kFlagBinary32Grid);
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

TEST(StreamFormat, Binary32GridFieldsDecodeAsTheEqualBinary64Ones) {
  // One grid whose step and origin are binary32 values, written both ways.
  Quantization g;
  g.dimension = 3;
  g.bits = 12;
  g.origin = {-2.0, -1.5, -1.25};
  g.step = 0.0009765625;  // 2^-10: the grid spans 4 on each axis
  std::vector<uint32_t> q;
  const auto p = testing::sphere_points(200, 3);
  ASSERT_TRUE(quantize_on_grid(p.data(), p.size() / 3, g, q));
  EncodeResult enc;
  EncodeOptions options{12};
  options.checksum = false;  // the edits below reach the header checks, not the checksum
  options.grid_origin = g.origin, options.grid_step = g.step;
  ASSERT_TRUE(encode_points(p.data(), p.size() / 3, 3, options, enc));
  const auto narrow = enc.stream;
  options.binary32_grids = false;
  ASSERT_TRUE(encode_points(p.data(), p.size() / 3, 3, options, enc));
  const auto wide = enc.stream;
  EXPECT_EQ(narrow.size() + 16, wide.size());  // step and 3 origins: 4 bytes each instead of 8
  StreamInfo a, b;
  ASSERT_TRUE(read_stream_info(narrow.data(), narrow.size(), a));
  ASSERT_TRUE(read_stream_info(wide.data(), wide.size(), b));
  EXPECT_EQ(a.flags, kFlagBinary32Grid);
  EXPECT_EQ(b.flags, 0u);
  EXPECT_EQ(a.version_minor, 6u);
  EXPECT_EQ(b.version_minor, kVersionMinorClassic);  // without 0.6 features: the 0.4 label
  EXPECT_EQ(a.grid.origin, g.origin);
  EXPECT_EQ(a.grid.step, g.step);
  DecodedMesh x, y;
  ASSERT_TRUE(decode(narrow.data(), narrow.size(), x));
  ASSERT_TRUE(decode(wide.data(), wide.size(), y));
  EXPECT_EQ(x.grid_coords, y.grid_coords);
  EXPECT_EQ(x.positions, y.positions);

  // A grid that binary32 cannot hold is written in binary64, whatever the option says.
  options.binary32_grids = true;
  options.grid_origin = {-1.1, -2, -2};
  ASSERT_TRUE(encode_points(p.data(), p.size() / 3, 3, options, enc));
  ASSERT_TRUE(read_stream_info(enc.stream.data(), enc.stream.size(), a));
  EXPECT_EQ(a.flags, 0u);
  EXPECT_EQ(a.grid.origin[0], -1.1);

  // The binary32 fields are checked as the binary64 ones are: finite, step > 0, all there.
  const size_t step_at = 4 + 2 + 2 + 1 + 1 + 2;  // magic, version, flags, d, bits, n = 200 (2 bytes)
  auto set_f32 = [&](size_t at, float v) {
    auto t = narrow;
    std::memcpy(t.data() + at, &v, 4);
    return t;
  };
  DecodedMesh out;
  for (float bad : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    const auto t = set_f32(step_at, bad);
    const Status st = decode(t.data(), t.size(), out);
    EXPECT_FALSE(st);
    EXPECT_NE(st.message.find("step"), std::string::npos) << st.message;
  }
  const auto t = set_f32(step_at + 8, -std::numeric_limits<float>::infinity());
  EXPECT_NE(decode(t.data(), t.size(), out).message.find("origin"), std::string::npos);
  const Status cut = decode(narrow.data(), step_at + 15, out);
  EXPECT_NE(cut.message.find("truncated header (grid)"), std::string::npos) << cut.message;
  auto flag = narrow;
  flag[6] |= 2;  // bit 1: not defined
  EXPECT_NE(decode(flag.data(), flag.size(), out).message.find("unknown stream flags"), std::string::npos);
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
