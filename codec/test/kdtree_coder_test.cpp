#include "kdtree_coder.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "gencode.h"
#include "test_points.h"

namespace gencode {
namespace {

// Encodes, decodes and checks: the decoded points are the quantised input, vertex by vertex,
// in the order the encoder reported; their multiset is the input's. Returns the stream size.
size_t check_round_trip(const std::vector<double>& p, uint32_t d, uint32_t bits, uint32_t context_levels = 0) {
  const size_t n = p.size() / d;
  EncodeResult enc;
  Status st = encode_points(p.data(), n, d, EncodeOptions{bits, context_levels}, enc);
  EXPECT_TRUE(st) << st.message;
  Quantization g;
  std::vector<uint32_t> q;
  EXPECT_TRUE(quantize(p.data(), n, d, bits, g, q));
  DecodedMesh out;
  st = decode(enc.stream.data(), enc.stream.size(), out);
  EXPECT_TRUE(st) << st.message;
  EXPECT_EQ(out.info.vertex_count, n);
  EXPECT_EQ(out.grid_coords.size(), n * d);
  if (!st || out.grid_coords.size() != n * d) return 0;
  EXPECT_EQ(enc.order.size(), n);
  std::vector<uint32_t> seen(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t src = enc.order[i];
    EXPECT_LT(src, n);
    if (src >= n) return 0;
    ++seen[src];
    for (uint32_t a = 0; a < d; ++a) {
      EXPECT_EQ(out.grid_coords[i * d + a], q[src * d + a]) << "vertex " << i << " axis " << a;
      EXPECT_EQ(out.positions[i * d + a], float(dequantize(g, a, q[src * d + a])));
    }
  }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](uint32_t c) { return c == 1; })) << "order is a permutation";
  return enc.stream.size();
}

TEST(KdTreeCoder, EmptyAndSinglePoint) {
  EXPECT_GT(check_round_trip({}, 3, 12), 0u);
  EXPECT_GT(check_round_trip({1.5, -2, 3}, 3, 12), 0u);
  EXPECT_GT(check_round_trip({7}, 1, 1), 0u);
}

TEST(KdTreeCoder, UniformPointsInManyDimensions) {
  for (uint32_t d : {1u, 2u, 3u, 4u, 5u, 8u, 16u})
    for (uint32_t bits : {1u, 3u, 12u, 16u}) check_round_trip(testing::uniform_points(700, d, d * 100 + bits), d, bits);
}

TEST(KdTreeCoder, ClusteredAndSurfacePoints) {
  check_round_trip(testing::clustered_points(5000, 3, 3), 3, 14);
  check_round_trip(testing::clustered_points(2000, 4, 4), 4, 10);
  const size_t bytes = check_round_trip(testing::sphere_points(20000, 5), 3, 12);
  // A sphere sampled at 20000 points costs well under the 36 raw bits per point.
  EXPECT_LT(bytes * 8.0 / 20000, 24.0);
}

TEST(KdTreeCoder, CoincidentPointsAreKept) {
  std::vector<double> p;
  for (int i = 0; i < 50; ++i) p.insert(p.end(), {1.0, 2.0, 3.0});  // 50 copies
  for (int i = 0; i < 300; ++i) p.insert(p.end(), {double(i % 7), 0.0, double(i % 3)});
  p.insert(p.end(), {100.0, 100.0, 100.0});
  check_round_trip(p, 3, 12);
  std::vector<double> all_same(3000, 0.25);  // 1000 copies of one point, 3-D
  check_round_trip(all_same, 3, 12);
  // Coincident after quantisation only.
  std::vector<double> near = {0, 0, 1e-9, 1e-9, 2e-9, 0, 10, 10};
  check_round_trip(near, 2, 8);
}

TEST(KdTreeCoder, ContextCodedLoneLevels) {
  const auto sphere = testing::sphere_points(20000, 8);
  const size_t raw = check_round_trip(sphere, 3, 12, 0);
  const size_t ctx = check_round_trip(sphere, 3, 12, 6);
  EXPECT_LT(ctx, raw) << "context-coded levels predict a surface's points";
  for (uint32_t k : {1u, 3u, 40u, 255u}) {
    check_round_trip(testing::clustered_points(3000, 3, k), 3, 14, k);
    check_round_trip(testing::uniform_points(500, 5, k), 5, 7, k);
  }
  EncodeResult enc;
  EXPECT_FALSE(encode_points(sphere.data(), 10, 3, EncodeOptions{12, 256}, enc));
}

TEST(KdTreeCoder, DecodedOrderIsTheInterleavedKeyOrder) {
  const auto p = testing::uniform_points(500, 3, 77);
  EncodeResult enc;
  ASSERT_TRUE(encode_points(p.data(), 500, 3, EncodeOptions{10}, enc));
  DecodedMesh out;
  ASSERT_TRUE(decode(enc.stream.data(), enc.stream.size(), out));
  auto key = [&](size_t i) {  // 30-bit Morton key, axis 0 most significant at each bit
    uint64_t k = 0;
    for (int b = 9; b >= 0; --b)
      for (int a = 0; a < 3; ++a) k = (k << 1) | ((out.grid_coords[i * 3 + a] >> b) & 1);
    return k;
  };
  for (size_t i = 1; i < 500; ++i) EXPECT_LE(key(i - 1), key(i));
}

TEST(KdTreeCoder, ExtremeCoordinatesAndBits) {
  check_round_trip({-1e300, 1e300, 0, 1e300, -1e300, 0, 1, 2, 3}, 3, 30);
  check_round_trip(testing::uniform_points(300, 2, 9, 1e-200), 2, 30);
  std::vector<double> line;  // a thin box: most levels of two axes are known empty
  for (int i = 0; i < 1000; ++i) line.insert(line.end(), {i * 1.0, 0.001 * (i % 2), 0.0});
  const size_t bytes = check_round_trip(line, 3, 12);
  EXPECT_LT(bytes, 1000u * 12 / 8 / 2) << "flat and thin point sets do not pay for empty axes";
}

TEST(KdTreeCoder, FlatGridCompressesToAlmostNothing) {
  std::vector<double> p;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) p.insert(p.end(), {double(x), double(y)});
  const size_t bytes = check_round_trip(p, 2, 6);
  EXPECT_LT(bytes, 100u) << "a full 64x64 lattice is one symbol repeated";
}

}  // namespace
}  // namespace gencode
