#include "exact/wide_int.h"

#include <algorithm>

#include "exact/int128.h"

namespace gencode {
namespace wide_int_detail {
namespace {

uint32_t normalise(const uint64_t* a, uint32_t n) {
  while (n != 0 && a[n - 1] == 0) --n;
  return n;
}

uint32_t shift_right_in_place(uint64_t* a, uint32_t an, uint32_t bits) {
  const uint32_t s = bits / 64, r = bits % 64;
  if (s >= an) return 0;
  const uint32_t n = an - s;
  for (uint32_t i = 0; i < n; ++i) {
    const uint64_t hi = i + s + 1 < an ? a[i + s + 1] : 0;
    a[i] = r == 0 ? a[i + s] : (a[i + s] >> r) | (hi << (64 - r));
  }
  return normalise(a, n);
}

// b^-1 mod 2^64 for odd b, by Newton's iteration: b is its own inverse mod 8 and every step
// doubles the number of correct low bits (3, 6, 12, 24, 48, 96).
uint64_t inverse_mod_2_64(uint64_t b) {
  uint64_t x = b;
  for (int i = 0; i < 5; ++i) x *= 2 - b * x;
  return x;
}

}  // namespace

int compare_magnitudes(const uint64_t* a, uint32_t an, const uint64_t* b, uint32_t bn) {
  if (an != bn) return an < bn ? -1 : 1;
  for (uint32_t i = an; i-- > 0;)
    if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
  return 0;
}

uint32_t add_magnitudes(const uint64_t* a, uint32_t an, const uint64_t* b, uint32_t bn, uint64_t* out, uint32_t cap) {
  if (an < bn) {
    std::swap(a, b);
    std::swap(an, bn);
  }
  const uint32_t n = std::min(an, cap);
  uint64_t carry = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const uint64_t x = a[i], y = i < bn ? b[i] : 0;
    uint64_t s = x + y;
    uint64_t c = s < x;
    s += carry;
    c |= s < carry;
    out[i] = s;
    carry = c;
  }
  if (carry != 0 && n < cap) {
    out[n] = carry;
    return n + 1;
  }
  return normalise(out, n);
}

uint32_t subtract_magnitudes(const uint64_t* a, uint32_t an, const uint64_t* b, uint32_t bn, uint64_t* out) {
  uint64_t borrow = 0;
  for (uint32_t i = 0; i < an; ++i) {
    const uint64_t x = a[i], y = i < bn ? b[i] : 0;
    const uint64_t d = x - y;
    const uint64_t c = x < y;
    out[i] = d - borrow;
    borrow = c | (d < borrow);
  }
  return normalise(out, an);
}

uint32_t multiply_magnitudes(const uint64_t* a, uint32_t an, const uint64_t* b, uint32_t bn, uint64_t* out,
                             uint32_t cap) {
  if (an == 0 || bn == 0) return 0;
  const uint32_t n = std::min(an + bn, cap);
  std::fill_n(out, n, uint64_t(0));
  for (uint32_t i = 0; i < an && i < n; ++i) {
    const uint32_t jn = std::min(bn, n - i);
    const uint64_t x = a[i];
    uint64_t carry = 0;
    // (2^64 - 1)^2 + 2 (2^64 - 1) = 2^128 - 1: the sum cannot overflow.
    for (uint32_t j = 0; j < jn; ++j) {
      const u128 t = u128(x) * b[j] + out[i + j] + carry;
      out[i + j] = uint64_t(t);
      carry = uint64_t(t >> 64);
    }
    if (i + jn < n) out[i + jn] = carry;  // that limb is still 0: earlier rows stop below it
  }
  return normalise(out, n);
}

uint32_t shift_left_magnitude(const uint64_t* a, uint32_t an, uint32_t bits, uint64_t* out, uint32_t cap) {
  const uint32_t s = bits / 64, r = bits % 64;
  if (an == 0 || s >= cap) return 0;
  const uint32_t n = std::min(an + s + 1, cap);
  // From the top down, so that out may be a.
  for (uint32_t i = n; i-- > 0;) {
    const uint64_t hi = i >= s && i - s < an ? a[i - s] : 0;
    const uint64_t lo = r != 0 && i >= s + 1 && i - s - 1 < an ? a[i - s - 1] : 0;
    out[i] = r == 0 ? hi : (hi << r) | (lo >> (64 - r));
  }
  return normalise(out, n);
}

// Jebelean's exact division: with b odd, q = a * b^-1 mod 2^(64 qn), found limb by limb from
// the bottom, is the quotient as soon as 2^(64 qn) exceeds it. Simpler and faster than long
// division, and exact division is all Bareiss needs.
uint32_t divide_exact_magnitudes(uint64_t* a, uint32_t an, uint64_t* b, uint32_t bn, uint64_t* out, uint32_t cap) {
  if (an == 0 || bn == 0) return 0;
  // Remove b's factors of two, and as many from a (which b divides).
  uint32_t z = 0;
  while (b[z] == 0) ++z;
  const uint32_t twos = 64 * z + uint32_t(__builtin_ctzll(b[z]));
  if (twos != 0) {
    bn = shift_right_in_place(b, bn, twos);
    an = shift_right_in_place(a, an, twos);
  }
  if (an < bn) return 0;
  // a < 2^(64 an) and b >= 2^(64 (bn - 1)), so the quotient has at most an - bn + 1 limbs.
  const uint32_t qn = std::min(an - bn + 1, cap);
  const uint64_t inverse = inverse_mod_2_64(b[0]);
  for (uint32_t i = 0; i < qn; ++i) {
    const uint64_t q = a[i] * inverse;
    out[i] = q;
    if (q == 0) continue;
    // a -= q * b * 2^(64 i), only below limb qn: the limbs above never reach the quotient.
    uint64_t carry = 0, borrow = 0;
    for (uint32_t j = 0; i + j < qn; ++j) {
      const u128 p = u128(q) * (j < bn ? b[j] : 0) + carry;
      carry = uint64_t(p >> 64);
      const uint64_t lo = uint64_t(p), x = a[i + j];
      const uint64_t d = x - lo;
      const uint64_t c = x < lo;
      a[i + j] = d - borrow;
      borrow = c | (d < borrow);
      if (j + 1 >= bn && carry == 0 && borrow == 0) break;
    }
  }
  return normalise(out, qn);
}

uint32_t bit_length(const uint64_t* a, uint32_t an) {
  return an == 0 ? 0 : 64 * an - uint32_t(__builtin_clzll(a[an - 1]));
}

std::string magnitude_to_decimal(uint64_t* a, uint32_t an) {
  if (an == 0) return "0";
  constexpr uint64_t kChunk = 10000000000000000000ull;  // 10^19, the largest power of 10 in a limb
  std::string digits;
  while (an != 0) {
    uint64_t rem = 0;
    for (uint32_t i = an; i-- > 0;) {
      const u128 cur = (u128(rem) << 64) | a[i];
      a[i] = uint64_t(cur / kChunk);
      rem = uint64_t(cur % kChunk);
    }
    an = normalise(a, an);
    // Inner chunks keep their leading zeros; the top one stops at its last nonzero digit.
    for (int k = 0; k < 19 && (an != 0 || rem != 0); ++k) {
      digits.push_back(char('0' + rem % 10));
      rem /= 10;
    }
  }
  std::reverse(digits.begin(), digits.end());
  return digits;
}

}  // namespace wide_int_detail
}  // namespace gencode
