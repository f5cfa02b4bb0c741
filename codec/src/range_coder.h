// Adaptive binary range coder: the entropy coder of every GEncode section.
//
// An LZMA-style carry-less-decoder binary range coder (32-bit range, byte-wise renormalisation,
// carries resolved in the encoder with a cache byte) over 16-bit probabilities with a
// count-driven adaptation rate. Specified bit for bit in extension_spec/README.md, "Entropy coder".
// Why binary: every GEncode symbol (kd-tree node codes, counts, range indices, ranks) is binarised
// with its own contexts, so one small exactly-defined coder serves all stages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gencode {

// Probability that the next bit is 0, in units of 2^-16, and how many bits it has seen.
// The adaptation shift grows with the count (fast learning first, stable estimates later).
#ifdef GENCODE_ZEROED_MODELS
// The WebAssembly builds (web/CMakeLists.txt): p0 held xor 2^15, so that a new model is all zero
// bytes and a table of them (the mixed coder's residual contexts: 64 KB per stream) is cleared by
// one memset, memory.fill, instead of a loop of stores, which V8 runs several times slower than
// native code runs its vectorised one (most of a small stream's decode).
struct BitModel {
  uint16_t p0_xor = 0;
  uint16_t count = 0;
};
#define GENCODE_MODEL_P0(m) uint32_t((m).p0_xor ^ 0x8000u)
#define GENCODE_SET_MODEL_P0(m, p) ((m).p0_xor = uint16_t((p) ^ 0x8000u))
#else
struct BitModel {
  uint16_t p0 = 1u << 15;
  uint16_t count = 0;
};
// (Macros, not functions: the native build's code stays exactly what it was.)
#define GENCODE_MODEL_P0(m) (m).p0
#define GENCODE_SET_MODEL_P0(m, p) ((m).p0 = uint16_t(p))
#endif

constexpr uint32_t kProbBits = 16;
constexpr uint32_t kMaxAdaptShift = 7;

// Shift for a model that has seen `count` bits: floor(log2(count + 2)), at most kMaxAdaptShift.
constexpr uint32_t adapt_shift(uint32_t count) {
  const uint32_t s = 31u - uint32_t(__builtin_clz(count + 2));
  return s < kMaxAdaptShift ? s : kMaxAdaptShift;
}

// adapt_shift for every count a model holds (0 .. 255): one load at every coded bit instead of
// seven instructions (a count, a bit scan, the cap).
struct AdaptShifts {
  uint8_t shift[256];
  constexpr AdaptShifts() : shift() {
    for (uint32_t c = 0; c < 256; ++c) shift[c] = uint8_t(adapt_shift(c));
  }
};
inline constexpr AdaptShifts kAdaptShifts{};

// Written without branches on the bit: coded bits are close to random, so branches on them
// mispredict about half the time in the hot loops.
inline void adapt(BitModel& m, uint32_t bit) {
  const uint32_t s = kAdaptShifts.shift[m.count];
  const uint32_t p = GENCODE_MODEL_P0(m);
  const uint32_t up = p + ((65536u - p) >> s), down = p - (p >> s);
  GENCODE_SET_MODEL_P0(m, bit ? down : up);
  m.count = uint16_t(m.count + (m.count < 255));
}

// Bytes past the end that a decoder built with virtual_zeros = kVirtualZeros reads as zeros
// (the connectivity section's method 1): what finish_short() may leave out.
constexpr uint32_t kVirtualZeros = 4;

class RangeEncoder {
 public:
  explicit RangeEncoder(std::vector<uint8_t>& out) : out_(out) {}
  // Inline: it is the encoders' innermost call; the rare byte output stays out of line.
  inline void encode(BitModel& m, uint32_t bit) {
    const uint32_t bound = (range_ >> kProbBits) * GENCODE_MODEL_P0(m);
    if (bit == 0) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    adapt(m, bit);
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      shift_low();
    }
  }
  // Equiprobable bits, most significant first (up to 32 at a time).
  void encode_bypass(uint32_t value, uint32_t bit_count);
  // Writes the final bytes. Must be called once; the encoder is unusable afterwards.
  void finish();
  // The same, for decoders that read up to kVirtualZeros zero bytes past the end: the final
  // value is chosen with as many zero low bytes as the interval allows, and those are not
  // written (usually 3 bytes fewer than finish()).
  void finish_short();

 private:
  void shift_low();
  std::vector<uint8_t>& out_;
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
  bool first_byte_ = true;  // the first byte LZMA's scheme emits is always 0: it is not stored
};

// Reading past the end of the input yields zero bytes and sets overrun(): valid streams never
// do, so callers report it as a truncated or corrupt stream. Decoding never fails otherwise:
// every bit pattern is a valid code, bounds are the callers' job.
class RangeDecoder {
 public:
  // virtual_zeros: how many bytes past the end read as zeros before overrun() is set (0 for
  // every section but the connectivity section's method 1, kVirtualZeros there).
  RangeDecoder(const uint8_t* data, size_t size, uint32_t virtual_zeros = 0);
  inline uint32_t decode(BitModel& m) {
    const uint64_t bound = (range_ >> kProbBits) * GENCODE_MODEL_P0(m);
    const uint32_t bit = code_ >= bound;
    code_ -= bit ? bound : 0;
    range_ = bit ? range_ - bound : bound;
    adapt(m, bit);
#ifdef GENCODE_SMALL_DECODER
    if (range_ < (1u << 24)) renormalize();
#else
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = ((code_ << 8) | next_byte()) & 0xFFFFFFFFu;
    }
#endif
    return bit;
  }
  uint32_t decode_bypass(uint32_t bit_count);
#ifdef GENCODE_SMALL_DECODER
  // The size-first build (the core WebAssembly module, web/CMakeLists.txt): the byte input out
  // of line, once instead of at every inlined decode (about 190 bytes brotli); natively it costs
  // 1-2% more instructions, so the native library keeps it inline.
  __attribute__((noinline)) void renormalize() {
    do {
      range_ <<= 8;
      code_ = ((code_ << 8) | next_byte()) & 0xFFFFFFFFu;
    } while (range_ < (1u << 24));
  }
#endif
  bool overrun() const { return overrun_; }
  // Whether every byte of the input has been read (streams must not carry unused bytes).
  bool consumed_all() const { return pos_ >= size_; }

 private:
  uint8_t next_byte() {
    if (pos_ < size_) return data_[pos_++];
    if (virtual_zeros_ > 0) --virtual_zeros_;
    else overrun_ = true;
    return 0;
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  // 32-bit quantities held in 64-bit variables: a uint32_t member could alias every uint32_t
  // the caller stores (decoded coordinates), and the compiler would then keep it in memory.
  uint64_t range_ = 0xFFFFFFFFu;
  uint64_t code_ = 0;
  bool overrun_ = false;
  uint32_t virtual_zeros_ = 0;
};

// Binarisations shared by all stages. An Exp-Golomb code of order 0 whose prefix bits are
// adaptive (context i for the i-th prefix bit, the last context repeating) and whose suffix bits
// are bypass: the cost of a value v grows like 2 log2(v) bits at worst, and the decoder can
// bound it (`max_value`) before reading the suffix.
constexpr uint32_t kExpGolombContexts = 16;
void encode_exp_golomb(RangeEncoder& enc, BitModel* prefix_models, uint32_t value);
// Returns false (value untouched) when the coded value would exceed max_value.
bool decode_exp_golomb(RangeDecoder& dec, BitModel* prefix_models, uint32_t max_value, uint32_t& value);

}  // namespace gencode
