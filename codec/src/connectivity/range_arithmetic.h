// Range arithmetic: the exact fixed-point logarithms behind the apex ranges. The range index of
// a value x (G, or the circumradius measure X) is floor(L16(x) / s): L16 is a fixed-point log2
// with 16 fraction bits, monotone and exact on integers; s the range step. Every function is
// integer arithmetic, so that the encoder and every decoder find the same ranges.
#pragma once

#include <cstdint>

#include "connectivity/constants.h"
#include "exact/int128.h"
#include "exact/wide_int.h"

namespace gencode {
namespace connectivity {

inline uint32_t bit_length(uint64_t v) { return v ? 64u - uint32_t(__builtin_clzll(v)) : 0u; }
inline uint32_t bit_length128(u128 v) {
  const uint64_t hi = uint64_t(v >> 64);
  return hi ? 64 + bit_length(hi) : bit_length(uint64_t(v));
}

// Fixed-point log2 with m fraction bits: for x >= 1, e = floor(log2 x) and the m bits after
// x's leading one; monotone in x, exact. L(0) sits just below L(1) = 0.
inline int64_t log_index(u128 x, uint32_t m) {
  if (x == 0) return -(int64_t(1) << m);
  const uint32_t e = bit_length128(x) - 1;
  const u128 t = e >= m ? x >> (e - m) : x << (m - e);  // in [2^m, 2^(m+1))
  return (int64_t(e) << m) + int64_t(t - (u128(1) << m));
}

// Range quantisation (format 0.4 generalises the m fraction bits): the range index of a value x
// is floor(L16(x) / s), s the step in 2^-16 octaves (s = 2^(16 - m) gives L_m(x) exactly).
// L16 of an integer is log_index(x, 16); threshold(v) is the least real x with L16(x) >= v.
inline int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// ceil(threshold(v)) for v >= 0, saturated at 2^127 (beyond every G: G < 2^73).
inline u128 threshold_ceil(int64_t v) {
  const int64_t e = v >> 16;
  const u128 a = u128(kOctave + (v & (kOctave - 1)));  // 2^16 + f, 17 bits
  if (e >= 16) return e - 16 > 127 - 17 ? u128(1) << 127 : a << (e - 16);
  const uint32_t s = uint32_t(16 - e);
  return (a + ((u128(1) << s) - 1)) >> s;
}

// sign(num / den - threshold(v)), exactly, for num >= 0, den > 0, v >= 0. threshold(v) =
// a 2^b with a = 2^16 + (v mod 2^16), b = (v >> 16) - 16: the bit lengths of num 2^max(0, -b)
// and a den 2^max(0, b) decide unless equal, and then both shifted values fit.
inline int compare_to_threshold(const WideInt2& num, const WideInt2& den, int64_t v) {
  if (num.is_zero()) return -1;
  const int64_t b = (v >> 16) - 16;
  const WideInt2 rhs = den * WideInt2(uint64_t(kOctave + (v & (kOctave - 1))));
  const int64_t shift_num = b < 0 ? -b : 0, shift_rhs = b > 0 ? b : 0;
  const int64_t length_num = int64_t(num.bit_length()) + shift_num, length_rhs = int64_t(rhs.bit_length()) + shift_rhs;
  if (length_num != length_rhs) return length_num < length_rhs ? -1 : 1;
  return compare(num.shifted_left(uint32_t(shift_num)), rhs.shifted_left(uint32_t(shift_rhs)));
}

// A monotone 64-bit image of a 128-bit value: its bit length, then the 32 bits after its
// leading one. The front's priority: equal images pop in push order.
inline uint64_t monotone_key(u128 x) {
  const uint32_t len = bit_length128(x);
  if (len == 0) return 0;
  const u128 top = len > 33 ? x >> (len - 33) : x << (33 - len);
  return (uint64_t(len) << 32) | (uint64_t(top) & 0xFFFFFFFFull);
}

}  // namespace connectivity
}  // namespace gencode
