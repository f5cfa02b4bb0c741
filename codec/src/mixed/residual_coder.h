// ResidualCoder: the binarisation of the mixed method's signed integers (position residuals,
// seed offsets). A value v is coded as: nonzero? sign? then |v| - 1 as an Exp-Golomb code whose
// prefix bits are adaptive per context and per prefix position, and whose two suffix bits below
// the leading one are adaptive too (the residuals of a prediction are roughly Laplacian: the
// first suffix bits still carry about a tenth of a bit each), the rest stored as bypass bits.
// Specified in extension_spec/bitstream.md, "Mixed method", "Residuals".
#pragma once

#include <cstdint>
#include <vector>

#include "hot_inline.h"
#include "range_coder.h"

namespace gencode {

// |v| <= 2^33: grid coordinates have at most 30 bits, predictions stay within a few grid sizes.
constexpr uint32_t kResidualMaxPrefix = 34;

struct ResidualContext {
  BitModel nonzero;
  BitModel negative;
  BitModel prefix[kResidualMaxPrefix + 1];
  BitModel suffix[kResidualMaxPrefix + 1][3];  // [prefix length][first bit: 0; second: 1 + first]
};

class ResidualModels {
 public:
  explicit ResidualModels(uint32_t contexts) : contexts_(contexts) {}
  ResidualContext& operator[](uint32_t c) { return contexts_[c]; }

 private:
  std::vector<ResidualContext> contexts_;
};

inline void encode_residual(RangeEncoder& enc, ResidualContext& m, int64_t v) {
  enc.encode(m.nonzero, v != 0);
  if (v == 0) return;
  enc.encode(m.negative, v < 0);
  const uint64_t u = uint64_t(v < 0 ? -v : v);  // |v| - 1 + 1
  uint32_t k = 63u - uint32_t(__builtin_clzll(u));
  for (uint32_t i = 0; i < k; ++i) enc.encode(m.prefix[i], 1);
  enc.encode(m.prefix[k], 0);
  if (k == 0) return;
  const uint64_t rest = u - (uint64_t(1) << k);
  const uint32_t b1 = uint32_t(rest >> (k - 1)) & 1;
  enc.encode(m.suffix[k][0], b1);
  if (k == 1) return;
  const uint32_t b2 = uint32_t(rest >> (k - 2)) & 1;
  enc.encode(m.suffix[k][1 + b1], b2);
  const uint32_t low = k - 2;
  if (low > 32) enc.encode_bypass(uint32_t(rest >> 32) & ((1u << (low - 32)) - 1), low - 32);
  if (low > 0)
    enc.encode_bypass(uint32_t(rest & (low >= 32 ? 0xFFFFFFFFull : ((uint64_t(1) << low) - 1))), low > 32 ? 32 : low);
}

// False when the prefix is longer than kResidualMaxPrefix (a corrupt stream). (Forced inline:
// GCC's heuristics left it a call in PositionCoder::code once the bit decode got shorter.)
GENCODE_HOT bool decode_residual(RangeDecoder& dec, ResidualContext& m, int64_t& v) {
  if (!dec.decode(m.nonzero)) {
    v = 0;
    return true;
  }
  const bool negative = dec.decode(m.negative);
  uint32_t k = 0;
  while (dec.decode(m.prefix[k])) {
    if (++k > kResidualMaxPrefix - 1) return false;
  }
  uint64_t u = uint64_t(1) << k;
  if (k >= 1) {
    const uint32_t b1 = dec.decode(m.suffix[k][0]);
    u |= uint64_t(b1) << (k - 1);
    if (k >= 2) {
      const uint32_t b2 = dec.decode(m.suffix[k][1 + b1]);
      u |= uint64_t(b2) << (k - 2);
      const uint32_t low = k - 2;
      uint64_t bits = 0;
      if (low > 32) bits = uint64_t(dec.decode_bypass(low - 32)) << 32;
      if (low > 0) bits |= dec.decode_bypass(low > 32 ? 32 : low);
      u |= bits;
    }
  }
  v = negative ? -int64_t(u) : int64_t(u);
  return true;
}

}  // namespace gencode
