// Little-endian fixed-width fields and LEB128 varints, with a sticky error on the reader so
// that a decoder can read a whole header and check once (every read past the end yields 0).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace gencode {

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}
  void u8(uint32_t v) { out_.push_back(uint8_t(v)); }
  void u16(uint32_t v) {
    for (int i = 0; i < 2; ++i) out_.push_back(uint8_t(v >> (8 * i)));
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(uint8_t(v >> (8 * i)));
  }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(uint8_t(v >> (8 * i)));
  }
  void f32(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    u32(bits);
  }
  void f64(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  void varint(uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(uint8_t(v | 0x80));
      v >>= 7;
    }
    out_.push_back(uint8_t(v));
  }
  void bytes(const uint8_t* p, size_t n) { out_.insert(out_.end(), p, p + n); }
  size_t size() const { return out_.size(); }

 private:
  std::vector<uint8_t>& out_;
};

class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint32_t u8() { return pos_ < size_ ? data_[pos_++] : (fail(), 0u); }
  uint32_t u16() { return uint32_t(fixed(2)); }
  uint32_t u32() { return uint32_t(fixed(4)); }
  uint64_t u64() { return fixed(8); }
  float f32() {
    const uint32_t bits = uint32_t(fixed(4));
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
  }
  double f64() {
    const uint64_t bits = fixed(8);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  // At most 10 bytes; the 10th may only carry the top bit; the last byte must not be a zero
  // continuation (no overlong forms), so every value has exactly one encoding.
  uint64_t varint() {
    uint64_t v = 0;
    for (int i = 0; i < 10; ++i) {
      const uint32_t b = u8();
      if (failed_) return 0;
      if (i == 9 && b > 1) return fail(), 0;
      v |= uint64_t(b & 0x7F) << (7 * i);
      if ((b & 0x80) == 0) {
        if (i > 0 && b == 0) return fail(), 0;
        return v;
      }
    }
    return fail(), 0;
  }
  size_t position() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  bool failed() const { return failed_; }

 private:
  uint64_t fixed(int n) {
    if (size_ - pos_ < size_t(n)) return fail(), 0;
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= uint64_t(data_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }
  void fail() {
    failed_ = true;
    pos_ = size_;
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  bool failed_ = false;
};

}  // namespace gencode

namespace gencode {

// Raw bits, most significant first within each byte, the last byte zero-padded: for the bits no
// model predicts, which are cheaper to store and much faster to read outside the range coder.
class RawBitWriter {
 public:
  void put(uint32_t bit) {
    acc_ = (acc_ << 1) | (bit & 1);
    if (++count_ == 8) {
      bytes_.push_back(uint8_t(acc_));
      acc_ = 0;
      count_ = 0;
    }
  }
  // The low `count` bits of value, most significant first.
  void put_bits(uint32_t value, uint32_t count) {
    while (count-- > 0) put(value >> count);
  }
  // Returns the bytes, padding the last one with zero bits.
  std::vector<uint8_t> finish() {
    if (count_ > 0) bytes_.push_back(uint8_t(acc_ << (8 - count_)));
    acc_ = count_ = 0;
    return std::move(bytes_);
  }

 private:
  std::vector<uint8_t> bytes_;
  uint32_t acc_ = 0, count_ = 0;
};

// Reading past the end yields 0 bits and sets overrun().
class RawBitReader {
 public:
  RawBitReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint32_t get() {
    if (avail_ == 0) refill();
    --avail_;
    return uint32_t(buf_ >> avail_) & 1;
  }
  // count <= 32 bits, most significant first.
  uint32_t get_bits(uint32_t count) {
    if (count <= avail_) {
      avail_ -= count;
      return uint32_t((buf_ >> avail_) & ((uint64_t(1) << count) - 1));
    }
    uint32_t v = 0;
    while (count-- > 0) v = (v << 1) | get();
    return v;
  }
  bool overrun() const { return overrun_; }
  // Bytes that hold at least one bit read so far.
  size_t bytes_used() const { return pos_ - avail_ / 8; }
  size_t size() const { return size_; }

 private:
  void refill() {
    if (size_ - pos_ >= 8) {
      uint64_t v = 0;
      for (int i = 0; i < 8; ++i) v = (v << 8) | data_[pos_ + i];
      buf_ = v;
      pos_ += 8;
      avail_ = 64;
    } else if (pos_ < size_) {
      buf_ = data_[pos_++];
      avail_ = 8;
    } else {
      buf_ = 0;
      avail_ = 64;
      overrun_ = true;
    }
  }
  const uint8_t* data_;
  size_t size_, pos_ = 0;
  uint64_t buf_ = 0;
  uint32_t avail_ = 0;
  bool overrun_ = false;
};

}  // namespace gencode
