// The two sides of the mixed method's passes. Each pass is written once, as a template over its
// side: the encoder's side codes the value it is given and returns it, the decoder's reads the
// value from the stream and ignores the one given, so both sides run the same code to the same
// state, every context and every candidate list included.
#pragma once

#include <cstdint>

#include "mixed/residual_coder.h"
#include "range_coder.h"

namespace gencode::mixed {

struct EncodeSide {
  static constexpr bool encoding = true;
  RangeEncoder& enc;
  uint32_t bit(BitModel& m, uint32_t b) {
    enc.encode(m, b);
    return b;
  }
  bool residual(ResidualContext& m, int64_t& v) {
    encode_residual(enc, m, v);
    return true;
  }
  bool exp_golomb(BitModel* m, uint32_t max_value, uint32_t& v) {
    (void)max_value;
    encode_exp_golomb(enc, m, v);
    return true;
  }
  uint32_t bypass(uint32_t v, uint32_t bits) {
    if (bits > 0) enc.encode_bypass(v, bits);
    return v;
  }
};

struct DecodeSide {
  static constexpr bool encoding = false;
  RangeDecoder& dec;
  uint32_t bit(BitModel& m, uint32_t) { return dec.decode(m); }
  bool residual(ResidualContext& m, int64_t& v) { return decode_residual(dec, m, v); }
  bool exp_golomb(BitModel* m, uint32_t max_value, uint32_t& v) { return decode_exp_golomb(dec, m, max_value, v); }
  uint32_t bypass(uint32_t, uint32_t bits) { return bits > 0 ? dec.decode_bypass(bits) : 0; }
};

}  // namespace gencode::mixed
