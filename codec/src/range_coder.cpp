#include "range_coder.h"

namespace gencode {

namespace {
constexpr uint32_t kTop = 1u << 24;
}

void RangeEncoder::shift_low() {
  // A byte can only be emitted once no carry can reach it: while the top byte of low is 0xFF
  // the byte run stays pending (cache_size_), and a later carry turns the run into 00..00 + 1.
  if (uint32_t(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const uint8_t carry = uint8_t(low_ >> 32);
    uint8_t byte = cache_;
    do {
      if (first_byte_) first_byte_ = false;
      else out_.push_back(uint8_t(byte + carry));
      byte = 0xFF;
    } while (--cache_size_ != 0);
    cache_ = uint8_t(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::encode_bypass(uint32_t value, uint32_t bit_count) {
  while (bit_count-- > 0) {
    range_ >>= 1;
    if ((value >> bit_count) & 1) low_ += range_;
    while (range_ < kTop) {
      range_ <<= 8;
      shift_low();
    }
  }
}

void RangeEncoder::finish() {
  for (int i = 0; i < 5; ++i) shift_low();
}

void RangeEncoder::finish_short() {
  // Any value in [low, low + range) decodes the same symbols: take the one with the most zero
  // low bytes, flush it, and drop up to kVirtualZeros zero bytes from the end (the decoder reads
  // them back as virtual zeros). range >= 2^24 here, so at least three bytes go.
  const uint64_t top = low_ + range_;  // exclusive
  for (uint32_t shift = 32; shift > 0; shift -= 8) {
    const uint64_t mask = (uint64_t(1) << shift) - 1;
    const uint64_t v = (low_ + mask) & ~mask;
    if (v < top) {
      low_ = v;
      break;
    }
  }
  const size_t before = out_.size();
  finish();
  for (uint32_t i = 0; i < kVirtualZeros && out_.size() > before && out_.back() == 0; ++i) out_.pop_back();
}

RangeDecoder::RangeDecoder(const uint8_t* data, size_t size, uint32_t virtual_zeros)
    : data_(data), size_(size), virtual_zeros_(virtual_zeros) {
  for (int i = 0; i < 4; ++i) code_ = ((code_ << 8) | next_byte()) & 0xFFFFFFFFu;
}

uint32_t RangeDecoder::decode_bypass(uint32_t bit_count) {
  uint32_t value = 0;
  while (bit_count-- > 0) {
    range_ >>= 1;
    // A corrupt stream can leave code >= 2 * range; the comparison still yields a bit, and
    // the subtraction keeps code below range from here on, so decoding stays defined.
    uint32_t bit = code_ >= range_ ? 1u : 0u;
    if (bit) code_ -= range_;
    value = (value << 1) | bit;
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = ((code_ << 8) | next_byte()) & 0xFFFFFFFFu;
    }
  }
  return value;
}

void encode_exp_golomb(RangeEncoder& enc, BitModel* prefix_models, uint32_t value) {
  const uint64_t v = uint64_t(value) + 1;
  uint32_t k = 0;
  while ((v >> (k + 1)) != 0) ++k;
  for (uint32_t i = 0; i < k; ++i) enc.encode(prefix_models[i < kExpGolombContexts ? i : kExpGolombContexts - 1], 1);
  enc.encode(prefix_models[k < kExpGolombContexts ? k : kExpGolombContexts - 1], 0);
  if (k > 0) enc.encode_bypass(uint32_t(v - (uint64_t(1) << k)), k);
}

bool decode_exp_golomb(RangeDecoder& dec, BitModel* prefix_models, uint32_t max_value, uint32_t& value) {
  const uint64_t limit = uint64_t(max_value) + 1;
  uint32_t k = 0;
  while (dec.decode(prefix_models[k < kExpGolombContexts ? k : kExpGolombContexts - 1])) {
    ++k;
    // The smallest value with prefix k is 2^k - 1; stop reading once it is already too big.
    if ((uint64_t(1) << k) > limit) return false;
  }
  const uint64_t v = (uint64_t(1) << k) + (k > 0 ? dec.decode_bypass(k) : 0);
  if (v > limit) return false;
  value = uint32_t(v - 1);
  return true;
}

}  // namespace gencode
