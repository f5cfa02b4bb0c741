// WideInt: exact signed integers for the connectivity stage's geometric predicates.
//
// The advancing front ranks apex candidates by volumes, circumradii and aspect ratios of
// simplices on the quantisation grid (exact_geometry.h). The encoder and every decoder must take
// the same decisions bit for bit, so these are computed on integers only, and the determinants
// involved reach about 2^1100: far beyond __int128.
//
// Sign and magnitude, 64-bit limbs, a fixed capacity held inline: no heap, no exceptions, so a
// value lives on the stack of the predicate that needs it. The capacity is a template parameter
// so that a product of two values can be formed in a type twice as wide (mul_wide): whether a
// computation fits is then a property of the types, argued once in exact_geometry.h, instead of
// a run-time check. Arithmetic that would still exceed a capacity keeps the low 64 * L bits of
// the magnitude: wrong, but never undefined or out of bounds.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <type_traits>

namespace gencode {

namespace wide_int_detail {

// Magnitudes are little-endian limb arrays with a used size and no leading zero limb. Outputs
// keep at most `cap` limbs (the low ones) and the returned size is normalised.
int compare_magnitudes(const uint64_t* a, uint32_t an, const uint64_t* b, uint32_t bn);
// out may be a or b.
uint32_t add_magnitudes(const uint64_t* a, uint32_t an, const uint64_t* b, uint32_t bn, uint64_t* out, uint32_t cap);
// Requires |a| >= |b|; out may be a or b.
uint32_t subtract_magnitudes(const uint64_t* a, uint32_t an, const uint64_t* b, uint32_t bn, uint64_t* out);
// out must not overlap a or b.
uint32_t multiply_magnitudes(const uint64_t* a, uint32_t an, const uint64_t* b, uint32_t bn, uint64_t* out,
                             uint32_t cap);
// out may be a.
uint32_t shift_left_magnitude(const uint64_t* a, uint32_t an, uint32_t bits, uint64_t* out, uint32_t cap);
// Quotient of a by b (b != 0) when b divides a; otherwise some value, never out of bounds.
// Destroys a and b (they are its working space).
uint32_t divide_exact_magnitudes(uint64_t* a, uint32_t an, uint64_t* b, uint32_t bn, uint64_t* out, uint32_t cap);
uint32_t bit_length(const uint64_t* a, uint32_t an);
// Decimal digits of the magnitude; destroys a.
std::string magnitude_to_decimal(uint64_t* a, uint32_t an);

}  // namespace wide_int_detail

template <uint32_t L>
class BasicWideInt {
  static_assert(L >= 2, "a WideInt must hold at least an unsigned __int128");

 public:
  static constexpr uint32_t kLimbs = L;
  static constexpr uint32_t kBits = 64 * L;

  BasicWideInt() : size_(0), negative_(false) {}
  // Any built-in integer up to 64 bits, signed or not (implicit, so `x == 0` reads naturally).
  template <typename T, typename = std::enable_if_t<std::is_integral<T>::value && sizeof(T) <= 8>>
  BasicWideInt(T v) : size_(v != 0), negative_(false) {  // NOLINT(runtime/explicit)
    mag_[0] = uint64_t(v);
    if constexpr (std::is_signed<T>::value) {
      // Negated as unsigned: -INT64_MIN is not an int64_t.
      negative_ = v < 0;
      if (negative_) mag_[0] = 0 - mag_[0];
    }
  }
  static BasicWideInt from_u128(unsigned __int128 v) {
    BasicWideInt r;
    r.mag_[0] = uint64_t(v);
    r.mag_[1] = uint64_t(v >> 64);
    r.size_ = r.mag_[1] ? 2 : r.mag_[0] ? 1 : 0;
    return r;
  }
  static BasicWideInt from_i128(__int128 v) {
    BasicWideInt r = from_u128(v < 0 ? 0 - (unsigned __int128)v : (unsigned __int128)v);
    r.negative_ = v < 0;
    return r;
  }
  // The same value in another capacity; narrowing keeps the low kBits bits of the magnitude.
  template <uint32_t M>
  static BasicWideInt resized(const BasicWideInt<M>& v) {
    BasicWideInt r;
    const uint32_t n = std::min<uint32_t>(v.size_, L);
    std::copy_n(v.mag_.data(), n, r.mag_.data());
    r.size_ = normalised_size(r.mag_.data(), n);
    r.negative_ = v.negative_ && r.size_ != 0;
    return r;
  }

  // Only the used limbs are copied: most values are a few limbs in a capacity of dozens.
  BasicWideInt(const BasicWideInt& o) : size_(o.size_), negative_(o.negative_) {
    std::copy_n(o.mag_.data(), o.size_, mag_.data());
  }
  BasicWideInt& operator=(const BasicWideInt& o) {
    size_ = o.size_;
    negative_ = o.negative_;
    std::copy_n(o.mag_.data(), o.size_, mag_.data());
    return *this;
  }

  int sign() const { return size_ == 0 ? 0 : negative_ ? -1 : 1; }
  bool is_zero() const { return size_ == 0; }
  // Bits of |x|: 0 for zero, else floor(log2 |x|) + 1.
  uint32_t bit_length() const { return wide_int_detail::bit_length(mag_.data(), size_); }
  uint32_t limb_count() const { return size_; }
  uint64_t limb(uint32_t i) const { return i < size_ ? mag_[i] : 0; }

  BasicWideInt operator-() const {
    BasicWideInt r(*this);
    r.negative_ = size_ != 0 && !negative_;
    return r;
  }
  BasicWideInt abs() const {
    BasicWideInt r(*this);
    r.negative_ = false;
    return r;
  }
  // x * 2^bits.
  BasicWideInt shifted_left(uint32_t bits) const {
    BasicWideInt r;
    r.size_ = wide_int_detail::shift_left_magnitude(mag_.data(), size_, bits, r.mag_.data(), L);
    r.negative_ = negative_ && r.size_ != 0;
    return r;
  }

  friend BasicWideInt operator+(const BasicWideInt& a, const BasicWideInt& b) { return signed_sum(a, b, b.negative_); }
  friend BasicWideInt operator-(const BasicWideInt& a, const BasicWideInt& b) {
    return signed_sum(a, b, !b.negative_ && b.size_ != 0);
  }
  // Same capacity: the product must fit (bit lengths adding up to at most kBits); mul_wide
  // never overflows.
  friend BasicWideInt operator*(const BasicWideInt& a, const BasicWideInt& b) { return product(a, b); }
  BasicWideInt& operator+=(const BasicWideInt& b) { return *this = *this + b; }
  BasicWideInt& operator-=(const BasicWideInt& b) { return *this = *this - b; }
  BasicWideInt& operator*=(const BasicWideInt& b) { return *this = *this * b; }

  // -1, 0 or 1 as a <, == or > b.
  friend int compare(const BasicWideInt& a, const BasicWideInt& b) {
    if (a.negative_ != b.negative_) return a.negative_ ? -1 : 1;
    const int m = wide_int_detail::compare_magnitudes(a.mag_.data(), a.size_, b.mag_.data(), b.size_);
    return a.negative_ ? -m : m;
  }
  friend bool operator==(const BasicWideInt& a, const BasicWideInt& b) { return compare(a, b) == 0; }
  friend bool operator!=(const BasicWideInt& a, const BasicWideInt& b) { return compare(a, b) != 0; }
  friend bool operator<(const BasicWideInt& a, const BasicWideInt& b) { return compare(a, b) < 0; }
  friend bool operator<=(const BasicWideInt& a, const BasicWideInt& b) { return compare(a, b) <= 0; }
  friend bool operator>(const BasicWideInt& a, const BasicWideInt& b) { return compare(a, b) > 0; }
  friend bool operator>=(const BasicWideInt& a, const BasicWideInt& b) { return compare(a, b) >= 0; }

  // Decimal, with a leading '-' for negative values (tests and diagnostics).
  std::string to_string() const {
    std::array<uint64_t, L> t;
    std::copy_n(mag_.data(), size_, t.data());
    return (negative_ ? "-" : "") + wide_int_detail::magnitude_to_decimal(t.data(), size_);
  }

  // a * b in this capacity (use mul_wide / div_exact, below).
  template <uint32_t A, uint32_t B>
  static BasicWideInt product(const BasicWideInt<A>& a, const BasicWideInt<B>& b) {
    BasicWideInt r;
    r.size_ = wide_int_detail::multiply_magnitudes(a.mag_.data(), a.size_, b.mag_.data(), b.size_, r.mag_.data(), L);
    r.negative_ = r.size_ != 0 && a.negative_ != b.negative_;
    return r;
  }
  template <uint32_t B>
  static BasicWideInt exact_quotient(const BasicWideInt& a, const BasicWideInt<B>& b) {
    BasicWideInt r;
    if (a.size_ == 0 || b.size_ == 0) return r;
    std::array<uint64_t, L> x;
    std::array<uint64_t, B> y;
    std::copy_n(a.mag_.data(), a.size_, x.data());
    std::copy_n(b.mag_.data(), b.size_, y.data());
    r.size_ = wide_int_detail::divide_exact_magnitudes(x.data(), a.size_, y.data(), b.size_, r.mag_.data(), L);
    r.negative_ = r.size_ != 0 && a.negative_ != b.negative_;
    return r;
  }

 private:
  template <uint32_t>
  friend class BasicWideInt;

  static uint32_t normalised_size(const uint64_t* m, uint32_t n) {
    while (n != 0 && m[n - 1] == 0) --n;
    return n;
  }
  // a + b when b_negative is b's sign, a - b when it is the opposite of b's sign.
  static BasicWideInt signed_sum(const BasicWideInt& a, const BasicWideInt& b, bool b_negative) {
    using namespace wide_int_detail;
    BasicWideInt r;
    if (a.negative_ == b_negative) {
      r.size_ = add_magnitudes(a.mag_.data(), a.size_, b.mag_.data(), b.size_, r.mag_.data(), L);
      r.negative_ = a.negative_;
    } else if (compare_magnitudes(a.mag_.data(), a.size_, b.mag_.data(), b.size_) >= 0) {
      r.size_ = subtract_magnitudes(a.mag_.data(), a.size_, b.mag_.data(), b.size_, r.mag_.data());
      r.negative_ = a.negative_;
    } else {
      r.size_ = subtract_magnitudes(b.mag_.data(), b.size_, a.mag_.data(), a.size_, r.mag_.data());
      r.negative_ = b_negative;
    }
    r.negative_ = r.negative_ && r.size_ != 0;
    return r;
  }

  uint32_t size_;                // used limbs of mag_; 0 for zero
  bool negative_;                // never set for zero
  std::array<uint64_t, L> mag_;  // limbs at and above size_ are not initialised
};

// The full product: a capacity of A + B limbs always holds it.
template <uint32_t A, uint32_t B>
BasicWideInt<A + B> mul_wide(const BasicWideInt<A>& a, const BasicWideInt<B>& b) {
  return BasicWideInt<A + B>::product(a, b);
}

// a / b when b divides a exactly (Bareiss' divisions, the only ones the predicates need); any
// other pair, and b == 0, gives an unspecified value. The quotient has the dividend's capacity.
template <uint32_t A, uint32_t B>
BasicWideInt<A> div_exact(const BasicWideInt<A>& a, const BasicWideInt<B>& b) {
  return BasicWideInt<A>::exact_quotient(a, b);
}

// 19 limbs = 1216 bits: every value the predicates store or return is below 2^1138 (the
// bounds are in exact_geometry.h), and a product of two of them fits in WideInt2.
constexpr uint32_t kWideIntLimbs = 19;
using WideInt = BasicWideInt<kWideIntLimbs>;
using WideInt2 = BasicWideInt<2 * kWideIntLimbs>;

}  // namespace gencode
