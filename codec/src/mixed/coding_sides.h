// The two sides of the mixed method's passes. Each pass is written once, as a template over its
// side: the encoder's side codes the value it is given and returns it, the decoder's reads the
// value from the stream and ignores the one given, so both sides run the same code to the same
// state, every context and every candidate list included. The encoder's front pass runs with a
// third side, which records its decisions instead of coding them (RecordSide, below).
#pragma once

#include <cstdint>
#include <vector>

#include "large_table.h"
#include "mixed/residual_coder.h"
#include "range_coder.h"

namespace gencode::mixed {

struct EncodeSide {
  static constexpr bool encoding = true;
  static constexpr bool recording = false;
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
  static constexpr bool recording = false;
  RangeDecoder& dec;
  uint32_t bit(BitModel& m, uint32_t) { return dec.decode(m); }
  bool residual(ResidualContext& m, int64_t& v) { return decode_residual(dec, m, v); }
  bool exp_golomb(BitModel* m, uint32_t max_value, uint32_t& v) { return decode_exp_golomb(dec, m, max_value, v); }
  uint32_t bypass(uint32_t, uint32_t bits) { return bits > 0 ? dec.decode_bypass(bits) : 0; }
};

// The encoder's decisions in coding order, without coding them: the front pass runs once
// with a RecordSide, the encoder then chooses the prediction mode from the new vertices alone
// and writes the stream by replaying the record (replay_front in mixed_coder.cpp) instead of
// running the front again. Nothing adapts a model while recording, so the models the record
// points to are still in their initial state when the replay codes with them.
struct FrontRecord {
  // One entry a decision: a binary one as its model's address with the bit in bit 0 (a model is
  // at least 2-aligned); 0 for the next of `others`.
  LargeTable<uintptr_t> bits;
  struct Other {
    enum Kind : uint8_t { kResidual, kExpGolomb, kBypass, kPosition } kind;
    uint32_t width;  // kBypass: the bit count
    void* models;    // kResidual: its ResidualContext; kExpGolomb: its prefix models
    int64_t value;   // kPosition: none (the positions are the new vertices, in order)
  };
  LargeTable<Other> others;
};

struct RecordSide {
  static_assert(alignof(BitModel) >= 2, "the record keeps the bit in a model address's bit 0");
  static constexpr bool encoding = true;
  static constexpr bool recording = true;
  FrontRecord& record;
  uint32_t bit(BitModel& m, uint32_t b) {
    record.bits.push_back(reinterpret_cast<uintptr_t>(&m) | b);
    return b;
  }
  bool residual(ResidualContext& m, int64_t& v) {
    other({FrontRecord::Other::kResidual, 0, &m, v});
    return true;
  }
  bool exp_golomb(BitModel* m, uint32_t, uint32_t& v) {
    other({FrontRecord::Other::kExpGolomb, 0, m, int64_t(v)});
    return true;
  }
  uint32_t bypass(uint32_t v, uint32_t bits) {
    if (bits > 0) other({FrontRecord::Other::kBypass, bits, nullptr, int64_t(v)});
    return v;
  }
  void position() { other({FrontRecord::Other::kPosition, 0, nullptr, 0}); }

 private:
  void other(const FrontRecord::Other& o) {
    record.bits.push_back(0);
    record.others.push_back(o);
  }
};

}  // namespace gencode::mixed
