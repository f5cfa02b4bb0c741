// 128-bit integers and the few 256-bit and binary64 helpers that the exact predicates share.
// GCC's and Clang's __int128: the codec is built with one of them.
#pragma once

#include <cmath>
#include <cstdint>

namespace gencode {

using i128 = __int128;
using u128 = unsigned __int128;

// A 256-bit product, for comparing two ratios of 128-bit integers by cross multiplication.
struct U256 {
  u128 hi, lo;
};

inline U256 mul_u128(u128 a, u128 b) {
  const uint64_t a0 = uint64_t(a), a1 = uint64_t(a >> 64), b0 = uint64_t(b), b1 = uint64_t(b >> 64);
  const u128 p00 = u128(a0) * b0, p01 = u128(a0) * b1, p10 = u128(a1) * b0, p11 = u128(a1) * b1;
  const u128 mid = (p00 >> 64) + uint64_t(p01) + uint64_t(p10);
  return {p11 + (p01 >> 64) + (p10 >> 64) + (mid >> 64), (mid << 64) | uint64_t(p00)};
}

inline int compare_u256(const U256& x, const U256& y) {
  if (x.hi != y.hi) return x.hi < y.hi ? -1 : 1;
  if (x.lo != y.lo) return x.lo < y.lo ? -1 : 1;
  return 0;
}

// x in binary64 without the library's 128-bit conversion: its two 64-bit halves convert with
// one rounding each (the high one then scales exactly by 2^64), and their sum rounds once;
// both terms are non-negative, so the result is within a factor (1 + 2^-53)^2 of x.
inline double u128_to_double(u128 x) {
  return double(uint64_t(x >> 64)) * 18446744073709551616.0 + double(uint64_t(x));
}

// x in binary64 the way the spec's tie context defines it: rounded toward zero to its leading 64
// bits, then to nearest (ties to even). (wide_to_double does the same for wider integers.)
inline double binary64_of(u128 x) {
  const uint32_t length = x >> 64 ? 128 - uint32_t(__builtin_clzll(uint64_t(x >> 64))) : 64;
  if (length <= 64) return double(uint64_t(x));
  return std::ldexp(double(uint64_t(x >> (length - 64))), int32_t(length - 64));
}

}  // namespace gencode
