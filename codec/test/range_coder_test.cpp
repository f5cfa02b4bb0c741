#include "range_coder.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace gencode {
namespace {

// FNV-1a: known-answer vectors pin the coder's bytes without listing them.
uint64_t fnv1a(const std::vector<uint8_t>& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  return h;
}

struct Symbol {
  bool bypass;
  uint32_t context, value, bits;
};

std::vector<Symbol> random_symbols(uint32_t seed, size_t count, uint32_t contexts, double skew) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> p1(contexts);
  for (double& p : p1) p = std::pow(u(rng), skew);
  std::vector<Symbol> s(count);
  for (Symbol& x : s) {
    x.bypass = u(rng) < 0.2;
    if (x.bypass) {
      x.bits = 1 + rng() % 32;
      x.value = uint32_t(rng()) & uint32_t((uint64_t(1) << x.bits) - 1);
    } else {
      x.context = rng() % contexts;
      x.value = u(rng) < p1[x.context];
      x.bits = 1;
    }
  }
  return s;
}

std::vector<uint8_t> encode_all(const std::vector<Symbol>& symbols, uint32_t contexts) {
  std::vector<uint8_t> out;
  RangeEncoder enc(out);
  std::vector<BitModel> models(contexts);
  for (const Symbol& s : symbols) {
    if (s.bypass) enc.encode_bypass(s.value, s.bits);
    else enc.encode(models[s.context], s.value);
  }
  enc.finish();
  return out;
}

TEST(RangeCoder, RoundTripsRandomStreams) {
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    const uint32_t contexts = 1 + seed % 7;
    const auto symbols = random_symbols(seed, 5000 + seed * 100, contexts, 0.3 + seed % 5);
    const auto bytes = encode_all(symbols, contexts);
    RangeDecoder dec(bytes.data(), bytes.size());
    std::vector<BitModel> models(contexts);
    for (size_t i = 0; i < symbols.size(); ++i) {
      const Symbol& s = symbols[i];
      const uint32_t v = s.bypass ? dec.decode_bypass(s.bits) : dec.decode(models[s.context]);
      ASSERT_EQ(v, s.value) << "seed " << seed << " symbol " << i;
    }
    EXPECT_FALSE(dec.overrun()) << "a valid stream never reads past its end";
  }
}

TEST(RangeCoder, SkewedContextsCompress) {
  // 100000 bits with P(1) = 0.01 carry about 8079 bits of information.
  std::mt19937 rng(7);
  std::vector<uint8_t> out;
  RangeEncoder enc(out);
  BitModel m;
  for (int i = 0; i < 100000; ++i) enc.encode(m, rng() % 100 == 0);
  enc.finish();
  EXPECT_LT(out.size() * 8, 8079 * 1.08);
  EXPECT_GT(out.size() * 8, 8079 * 0.95);
}

TEST(RangeCoder, CarryPropagatesThroughFFRuns) {
  // Long runs of highly probable 1s push low upward: carries must ripple through pending 0xFF.
  for (uint32_t seed = 0; seed < 20; ++seed) {
    std::mt19937 rng(seed);
    std::vector<uint32_t> bits(20000);
    for (auto& b : bits) b = (rng() % 1000) != 0;
    std::vector<uint8_t> out;
    {
      RangeEncoder enc(out);
      BitModel m;
      for (uint32_t b : bits) enc.encode(m, b);
      enc.finish();
    }
    RangeDecoder dec(out.data(), out.size());
    BitModel m;
    for (size_t i = 0; i < bits.size(); ++i) ASSERT_EQ(dec.decode(m), bits[i]) << i;
  }
}

// The streams of codec/test/reference_range_coder.py, an independent implementation of the
// spec: "short" (8 bits in one model, then an 8-bit bypass field) and "lcg" (4096 LCG-driven bits
// in 3 contexts, with a 20-bit bypass field every 64 bits), each flushed by finish (short_flush
// false) or finish_short. bits and fields receive what was coded.
const std::vector<uint32_t> kShortBits = {0, 1, 1, 0, 1, 1, 1, 0};
std::vector<uint8_t> short_stream(bool short_flush) {
  std::vector<uint8_t> out;
  RangeEncoder enc(out);
  BitModel m;
  for (uint32_t b : kShortBits) enc.encode(m, b);
  enc.encode_bypass(0xA5, 8);
  short_flush ? enc.finish_short() : enc.finish();
  return out;
}
std::vector<uint8_t> lcg_stream(bool short_flush, std::vector<uint32_t>& bits, std::vector<uint32_t>& fields) {
  std::vector<uint8_t> out;
  RangeEncoder enc(out);
  BitModel models[3];
  uint32_t x = 12345;
  for (uint32_t i = 0; i < 4096; ++i) {
    x = (x * 1103515245u + 12345u) & 0x7FFFFFFFu;
    const uint32_t ctx = i % 3;
    bits.push_back((x >> 16) % (ctx + 2) == 0 ? 1 : 0);
    enc.encode(models[ctx], bits.back());
    if (i % 64 == 63) {
      enc.encode_bypass(x & 0xFFFFF, 20);
      fields.push_back(x & 0xFFFFF);
    }
  }
  short_flush ? enc.finish_short() : enc.finish();
  return out;
}

TEST(RangeCoder, KnownAnswerVectors) {
  // These pin the format: a change of coder arithmetic, adaptation or flushing changes them.
  {
    std::vector<uint8_t> out;
    RangeEncoder enc(out);
    enc.finish();
    EXPECT_EQ(out, (std::vector<uint8_t>{0, 0, 0, 0}));
  }
  EXPECT_EQ(short_stream(false), (std::vector<uint8_t>{0x70, 0x5D, 0xB2, 0xFE, 0xE0, 0x00}));
  std::vector<uint32_t> bits, fields;
  const std::vector<uint8_t> out = lcg_stream(false, bits, fields);
  EXPECT_EQ(out.size(), 641u);
  EXPECT_EQ(fnv1a(out), 0xa125f70497d9ce2ull);
}

// The connectivity section's short flush, against the same reference (finish_short there), and
// decoded back with the virtual zeros it relies on.
TEST(RangeCoder, ShortFlushMatchesTheReferenceAndDecodes) {
  {
    std::vector<uint8_t> out;
    RangeEncoder enc(out);
    enc.finish_short();
    EXPECT_TRUE(out.empty());
  }
  {
    const std::vector<uint8_t> out = short_stream(true);
    EXPECT_EQ(out, (std::vector<uint8_t>{0x70, 0x5E}));
    RangeDecoder dec(out.data(), out.size(), kVirtualZeros);
    BitModel d;
    for (uint32_t b : kShortBits) EXPECT_EQ(dec.decode(d), b);
    EXPECT_EQ(dec.decode_bypass(8), 0xA5u);
    EXPECT_FALSE(dec.overrun());
    EXPECT_TRUE(dec.consumed_all());
    RangeDecoder strict(out.data(), out.size());  // without virtual zeros: past the end
    BitModel e;
    for (size_t i = 0; i < kShortBits.size(); ++i) strict.decode(e);
    EXPECT_TRUE(strict.overrun());
  }
  std::vector<uint32_t> bits, fields;
  const std::vector<uint8_t> out = lcg_stream(true, bits, fields);
  EXPECT_EQ(out.size(), 637u);
  EXPECT_EQ(fnv1a(out), 0x394dcb8b1734e600ull);
  RangeDecoder dec(out.data(), out.size(), kVirtualZeros);
  BitModel back[3];
  for (uint32_t i = 0, f = 0; i < 4096; ++i) {
    ASSERT_EQ(dec.decode(back[i % 3]), bits[i]) << i;
    if (i % 64 == 63) {
      ASSERT_EQ(dec.decode_bypass(20), fields[f++]) << i;
    }
  }
  EXPECT_FALSE(dec.overrun());
  EXPECT_TRUE(dec.consumed_all());
}

TEST(RangeCoder, AdaptationFollowsTheSpecTable) {
  EXPECT_EQ(adapt_shift(0), 1u);
  EXPECT_EQ(adapt_shift(1), 1u);
  EXPECT_EQ(adapt_shift(2), 2u);
  EXPECT_EQ(adapt_shift(5), 2u);
  EXPECT_EQ(adapt_shift(6), 3u);
  EXPECT_EQ(adapt_shift(126), 7u);
  EXPECT_EQ(adapt_shift(255), 7u);
  BitModel m;
  adapt(m, 0);
  EXPECT_EQ(m.p0, 49152);
  adapt(m, 1);
  EXPECT_EQ(m.p0, 24576);
  for (int i = 0; i < 2000; ++i) adapt(m, 1);
  EXPECT_GE(m.p0, 1);
  for (int i = 0; i < 2000; ++i) adapt(m, 0);
  EXPECT_LE(m.p0, 65535);
}

TEST(RangeCoder, TruncatedInputIsReportedNotUndefined) {
  const auto symbols = random_symbols(99, 3000, 3, 1.0);
  const auto bytes = encode_all(symbols, 3);
  for (size_t cut = 0; cut < bytes.size(); cut += 37) {
    RangeDecoder dec(bytes.data(), cut);
    std::vector<BitModel> models(3);
    for (const Symbol& s : symbols) s.bypass ? dec.decode_bypass(s.bits) : dec.decode(models[s.context]);
    EXPECT_TRUE(dec.overrun()) << cut;
  }
}

TEST(ExpGolomb, RoundTripsAndRespectsBounds) {
  std::vector<uint32_t> values = {0, 1, 2, 3, 7, 8, 100, 65535, 1u << 20, 0xFFFFFFFEu, 0xFFFFFFFFu};
  std::vector<uint8_t> out;
  RangeEncoder enc(out);
  BitModel models[kExpGolombContexts];
  for (uint32_t v : values) encode_exp_golomb(enc, models, v);
  enc.finish();
  RangeDecoder dec(out.data(), out.size());
  BitModel dmodels[kExpGolombContexts];
  for (uint32_t v : values) {
    uint32_t got = 0;
    ASSERT_TRUE(decode_exp_golomb(dec, dmodels, 0xFFFFFFFFu, got));
    EXPECT_EQ(got, v);
  }
  // The same bytes with a bound below the coded value are refused.
  RangeDecoder dec2(out.data(), out.size());
  BitModel m2[kExpGolombContexts];
  uint32_t got = 0;
  for (int i = 0; i < 7; ++i) ASSERT_TRUE(decode_exp_golomb(dec2, m2, 1000, got));
  EXPECT_FALSE(decode_exp_golomb(dec2, m2, 1000, got));  // 65535 > 1000
}

}  // namespace
}  // namespace gencode
