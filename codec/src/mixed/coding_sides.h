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
  // One entry a decision, 2 bytes: a binary one as its model's index in the front pass's models
  // (`models`, set by the pass) + 1, shifted, with the bit in bit 0; kOther for the next of
  // `others`, kPosition for the next new vertex's position. At 10^7 triangles (5.5 decisions a
  // triangle) 8-byte entries (the model's address) were 440 MB, and a position an `Other` entry
  // of 24 bytes another 120 MB: memory first touched while recording, a page fault every 4 KiB.
  static constexpr uint16_t kOther = 0, kPosition = 1;
  const BitModel* models = nullptr;
  LargeTable<uint16_t> bits;
  struct Other {
    enum Kind : uint8_t { kResidual, kExpGolomb, kBypass } kind;
    uint32_t width;  // kBypass: the bit count
    void* models;    // kResidual: its ResidualContext; kExpGolomb: its prefix models
    int64_t value;
  };
  LargeTable<Other> others;
  BitModel& model(uint16_t entry) const { return const_cast<BitModel&>(models[(entry >> 1) - 1]); }
};

struct RecordSide {
  static constexpr bool encoding = true;
  static constexpr bool recording = true;
  FrontRecord& record;
  uint32_t bit(BitModel& m, uint32_t b) {
    // (The pass checks that its models' indices fit: kMaxRecordedModels.)
    record.bits.push_back(uint16_t(uint32_t(&m - record.models + 1) << 1 | b));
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
  void position() { record.bits.push_back(FrontRecord::kPosition); }

 private:
  void other(const FrontRecord::Other& o) {
    record.bits.push_back(FrontRecord::kOther);
    record.others.push_back(o);
  }
};

// The largest count of bit models a recorded pass may have (entries are 16-bit, 2 codes reserved).
constexpr size_t kMaxRecordedModels = (size_t(1) << 15) - 2;

}  // namespace gencode::mixed
