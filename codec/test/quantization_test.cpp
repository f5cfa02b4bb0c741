#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gencode.h"

namespace gencode {
namespace {

TEST(Quantization, MatchesDracoDefinition) {
  // Box [-1, 3] x [0, 2] x [5, 5]: largest side 4, 12 bits: step 4 / 4095.
  const double p[] = {-1, 0, 5, 3, 2, 5, 1, 1, 5};
  Quantization g;
  std::vector<uint32_t> q;
  ASSERT_TRUE(quantize(p, 3, 3, 12, g, q, /*binary32=*/false));
  EXPECT_EQ(g.origin, (std::vector<double>{-1, 0, 5}));
  EXPECT_EQ(g.step, 4.0 / 4095.0);
  EXPECT_EQ(q, (std::vector<uint32_t>{0, 0, 0, 4095, 2048, 0, 2048, 1024, 0}));
  EXPECT_EQ(g.extent, (std::vector<uint32_t>{4095, 2048, 0}));
  EXPECT_EQ(float(dequantize(g, 0, 4095)), 3.0f);
  EXPECT_EQ(float(dequantize(g, 2, 0)), 5.0f);
}

bool is_binary32(double v) { return double(float(v)) == v; }

TEST(Quantization, Binary32GridWidensTheStepByAtMostTwoToTheMinus16) {
  // The box of MatchesDracoDefinition: its origin is binary32 already, its step is not.
  const double p[] = {-1, 0, 5, 3, 2, 5, 1, 1, 5};
  Quantization g;
  std::vector<uint32_t> q;
  ASSERT_TRUE(quantize(p, 3, 3, 12, g, q));
  EXPECT_EQ(g.origin, (std::vector<double>{-1, 0, 5}));
  EXPECT_TRUE(is_binary32(g.step));
  EXPECT_GE(g.step, 4.0 / 4095.0);
  EXPECT_LE(g.step, 4.0 / 4095.0 * (1 + std::ldexp(1.0, -16)));
  for (size_t i = 0; i < 9; ++i) EXPECT_LE(std::fabs(dequantize(g, uint32_t(i % 3), q[i]) - p[i]), 0.5 * g.step);
  EXPECT_LE(g.extent[0], 4095u);

  // An origin that is not binary32 moves down to the nearest binary32 value.
  const double r[] = {0.1, 0.2, 0.3, 1.1, 0.9, 0.35};
  ASSERT_TRUE(quantize(r, 2, 3, 14, g, q));
  for (uint32_t a = 0; a < 3; ++a) {
    EXPECT_TRUE(is_binary32(g.origin[a]));
    EXPECT_LE(g.origin[a], r[a]);
    EXPECT_GT(std::nextafter(float(g.origin[a]), INFINITY), r[a]);
  }
  EXPECT_TRUE(is_binary32(g.step));
  EXPECT_LE(g.step, 1.0 / 16383 * (1 + std::ldexp(1.0, -16)));
  for (size_t i = 0; i < 6; ++i) EXPECT_LE(std::fabs(dequantize(g, uint32_t(i % 3), q[i]) - r[i]), 0.5 * g.step);
}

TEST(Quantization, Binary32GridIsRefusedWhereItWouldCostPrecision) {
  // A box far from the coordinate origin compared to its size: moving the origin to binary32
  // would widen the step far beyond 2^-16, so the binary64 grid stays, exactly Draco's.
  const double far[] = {1e6 + 0.1, 7, 7, 1e6 + 0.3, 7.1, 7.05};  // x is the longest side
  Quantization g, exact;
  std::vector<uint32_t> q, q_exact;
  ASSERT_TRUE(quantize(far, 2, 3, 12, g, q));
  ASSERT_TRUE(quantize(far, 2, 3, 12, exact, q_exact, false));
  EXPECT_EQ(g.origin, exact.origin);
  EXPECT_EQ(g.step, exact.step);
  EXPECT_EQ(q, q_exact);
  EXPECT_FALSE(is_binary32(g.origin[0]));
  // A single point: kept exactly, so binary32 only when the point is binary32.
  const double lone[] = {0.1, 0.5, 2};
  ASSERT_TRUE(quantize(lone, 1, 3, 12, g, q));
  EXPECT_EQ(g.origin, (std::vector<double>{0.1, 0.5, 2}));
  EXPECT_EQ(g.step, 1.0);
  const double lone32[] = {0.25, 0.5, -2};
  const Quantization h = grid_of_box(lone32, lone32, 3, 12);
  EXPECT_EQ(h.origin, (std::vector<double>{0.25, 0.5, -2}));
  EXPECT_EQ(h.step, 1.0);
  // Beyond the binary32 range.
  const double huge[] = {1e300, 1e300 + 1e290};
  ASSERT_TRUE(quantize(huge, 2, 1, 12, g, q));
  EXPECT_EQ(g.origin[0], 1e300);
}

TEST(Quantization, ErrorIsAtMostHalfAStep) {
  std::vector<double> p;
  for (int i = 0; i < 3000; ++i) p.push_back(std::sin(i * 0.37) * 1000.0 + i * 1e-3);
  for (uint32_t bits : {1u, 2u, 8u, 12u, 16u, 24u, 30u}) {
    Quantization g;
    std::vector<uint32_t> q;
    ASSERT_TRUE(quantize(p.data(), p.size(), 1, bits, g, q));
    for (size_t i = 0; i < p.size(); ++i)
      ASSERT_LE(std::fabs(dequantize(g, 0, q[i]) - p[i]), 0.5 * g.step * (1 + 1e-9)) << bits;
  }
}

TEST(Quantization, RefusesNonFiniteNamingTheVertex) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double p[] = {0, 0, 1, 1, nan, 2};
  Quantization g;
  std::vector<uint32_t> q;
  Status st = quantize(p, 3, 2, 12, g, q);
  EXPECT_FALSE(st);
  EXPECT_NE(st.message.find("vertex 2"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("NaN"), std::string::npos);
  const double r[] = {0, -inf};
  st = quantize(r, 1, 2, 12, g, q);
  EXPECT_FALSE(st);
  EXPECT_NE(st.message.find("infinite"), std::string::npos);
}

TEST(Quantization, RefusesBadBitsAndDimensions) {
  const double p[] = {0, 1};
  Quantization g;
  std::vector<uint32_t> q;
  EXPECT_FALSE(quantize(p, 1, 2, 0, g, q));
  EXPECT_FALSE(quantize(p, 1, 2, 31, g, q));
  EXPECT_FALSE(quantize(p, 1, 0, 12, g, q));
  EXPECT_FALSE(quantize(p, 1, 17, 12, g, q));
}

TEST(Quantization, ExtremeCoordinates) {
  const double big = 1e300;
  const double p[] = {-big, big, big, -big};
  Quantization g;
  std::vector<uint32_t> q;
  ASSERT_TRUE(quantize(p, 2, 2, 16, g, q));
  EXPECT_EQ(q, (std::vector<uint32_t>{0, 65535, 65535, 0}));
  // A box wider than the largest double cannot be quantised.
  const double m = std::numeric_limits<double>::max();
  const double r[] = {-m, m};
  EXPECT_FALSE(quantize(r, 2, 1, 12, g, q));
  const double tiny[] = {1e-310, 3e-310};
  ASSERT_TRUE(quantize(tiny, 2, 1, 12, g, q));
  EXPECT_EQ(q[1], 4095u);
}

}  // namespace
}  // namespace gencode
