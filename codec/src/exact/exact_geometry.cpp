#include "exact/exact_geometry.h"

#include <algorithm>
#include <array>

#include "exact/int128.h"

namespace gencode {
namespace {

constexpr int64_t kComponentLimit = int64_t(1) << kExactCoordinateBits;
constexpr uint32_t kMaxEdgeValues = kMaxExactSimplexDimension * kMaxExactDimension;
// The largest matrix eliminated: the Gram matrix of 16 edges bordered by one row and column.
constexpr uint32_t kMaxOrder = kMaxExactSimplexDimension + 1;

using EdgeArray = std::array<int64_t, kMaxEdgeValues>;

bool supported(uint32_t k, uint32_t d) { return d >= 1 && d <= kMaxExactDimension && k <= d; }

bool components_in_range(const int64_t* v, uint32_t count) {
  for (uint32_t i = 0; i < count; ++i)
    if (v[i] <= -kComponentLimit || v[i] >= kComponentLimit) return false;
  return true;
}

// Edge vectors p_i - p_0 (i = 1..k) into v, row-major k x d; false when a coordinate is out of
// the grid (>= 2^30), whose bounds everything else relies on. Requires supported(k, d).
bool make_edges(const uint32_t* const* s, uint32_t k, uint32_t d, int64_t* v) {
  uint32_t high = 0;
  for (uint32_t c = 0; c < d; ++c) high |= s[0][c];
  for (uint32_t i = 0; i < k; ++i) {
    for (uint32_t c = 0; c < d; ++c) {
      high |= s[i + 1][c];
      v[i * d + c] = int64_t(s[i + 1][c]) - int64_t(s[0][c]);
    }
  }
  return high < (uint32_t(1) << kExactCoordinateBits);
}

// Each product is below 2^60 (components below 2^30), the sum of 16 below 2^64.
i128 dot(const int64_t* a, const int64_t* b, uint32_t d) {
  i128 s = 0;
  for (uint32_t c = 0; c < d; ++c) s += a[c] * b[c];
  return s;
}

u128 magnitude(i128 x) { return x < 0 ? 0 - u128(x) : u128(x); }

WideInt square(u128 x) {
  const WideInt w = WideInt::from_u128(x);
  return w * w;  // < 2^256
}

// Row i, column j >= i of a symmetric n x n matrix kept as its upper triangle, row by row.
inline uint32_t packed(uint32_t i, uint32_t j, uint32_t n) { return i * n - i * (i - 1) / 2 + (j - i); }

// Fraction-free Gaussian elimination (Bareiss) of a symmetric matrix, in place: afterwards
// entry (m, m) is the leading principal minor of size m + 1, for every m. Symmetry is kept by
// every step (entries are minors of a symmetric matrix with rows and columns swapped), so only
// the upper triangle is touched. Without pivoting: the matrices here are Gram matrices,
// possibly bordered, whose leading minors are positive unless the simplex is degenerate, so a
// zero pivot before the last one means "degenerate" and returns false.
bool bareiss_symmetric(WideInt* a, uint32_t n) {
  for (uint32_t m = 0; m + 1 < n; ++m) {
    const WideInt& pivot = a[packed(m, m, n)];
    if (pivot.is_zero()) return false;
    for (uint32_t i = m + 1; i < n; ++i) {
      const WideInt& a_mi = a[packed(m, i, n)];
      for (uint32_t j = i; j < n; ++j) {
        WideInt& a_ij = a[packed(i, j, n)];
        // Two minors of size m + 1 multiplied: WideInt2 holds it (bounds in the header), and
        // the quotient by the previous pivot is a minor of size m + 2 again.
        const WideInt2 t = mul_wide(pivot, a_ij) - mul_wide(a_mi, a[packed(m, j, n)]);
        a_ij = WideInt::resized(m == 0 ? t : div_exact(t, a[packed(m - 1, m - 1, n)]));
      }
    }
  }
  return true;
}

// Gram matrix of the k rows of v into a (order n >= k, upper triangle).
void fill_gram(const int64_t* v, uint32_t k, uint32_t d, uint32_t n, WideInt* a) {
  for (uint32_t i = 0; i < k; ++i)
    for (uint32_t j = i; j < k; ++j) a[packed(i, j, n)] = WideInt::from_i128(dot(v + i * d, v + j * d, d));
}

// The matrices live on the stack, in an array for order N: small orders get a small one, so
// that a tetrahedron does not construct (or reserve 25 KB for) the 153 entries of order 17.
constexpr uint32_t kSmallOrder = 5;

template <uint32_t N>
WideInt gram_bareiss_order(const int64_t* v, uint32_t k, uint32_t d) {
  std::array<WideInt, N*(N + 1) / 2> a;
  fill_gram(v, k, d, k, a.data());
  if (!bareiss_symmetric(a.data(), k)) return WideInt(0);
  return a[packed(k - 1, k - 1, k)];
}

WideInt gram_bareiss(const int64_t* v, uint32_t k, uint32_t d) {
  return k <= kSmallOrder ? gram_bareiss_order<kSmallOrder>(v, k, d) : gram_bareiss_order<kMaxOrder>(v, k, d);
}

// Requires 1 <= k <= d <= 16 and components below 2^30.
WideInt gram_fast(const int64_t* v, uint32_t k, uint32_t d) {
  if (k == 1) return WideInt::from_u128(u128(dot(v, v, d)));
  if (k == 2) {
    // p, r and |q| are below 2^64 and q^2 <= p r (Cauchy-Schwarz): unsigned 128 bits suffice.
    const u128 p = u128(dot(v, v, d)), r = u128(dot(v + d, v + d, d));
    const u128 q = magnitude(dot(v, v + d, d));
    return WideInt::from_u128(p * r - q * q);
  }
  if (k == 3 && d == 3) {
    // det(E E^T) = det(E)^2 for a square E; |det E| < 6 2^90 (products of three components).
    const int64_t* e0 = v;
    const int64_t* e1 = v + 3;
    const int64_t* e2 = v + 6;
    const i128 det = i128(e0[0]) * (e1[1] * e2[2] - e1[2] * e2[1]) - i128(e0[1]) * (e1[0] * e2[2] - e1[2] * e2[0]) +
                     i128(e0[2]) * (e1[0] * e2[1] - e1[1] * e2[0]);
    return square(magnitude(det));
  }
  return gram_bareiss(v, k, d);
}

template <uint32_t N>
ExactRational circumradius_bareiss_order(const int64_t* v, uint32_t k, uint32_t d) {
  // B = [[G, b], [b^T, 0]], b_i = G_ii. After elimination: (k-1, k-1) = det G, (k, k) = det B.
  const uint32_t n = k + 1;
  std::array<WideInt, N*(N + 1) / 2> a;
  fill_gram(v, k, d, n, a.data());
  for (uint32_t i = 0; i < k; ++i) a[packed(i, k, n)] = a[packed(i, i, n)];
  a[packed(k, k, n)] = WideInt(0);
  if (!bareiss_symmetric(a.data(), n)) return infinite_rational();
  return ExactRational{-a[packed(k, k, n)], a[packed(k - 1, k - 1, n)].shifted_left(2)};
}

ExactRational circumradius_bareiss(const int64_t* v, uint32_t k, uint32_t d) {
  return k + 1 <= kSmallOrder ? circumradius_bareiss_order<kSmallOrder>(v, k, d)
                              : circumradius_bareiss_order<kMaxOrder>(v, k, d);
}

// Closed forms of b^T adj(G) b and 4 det(G) (the same integers as circumradius_bareiss).
// Requires 1 <= k <= d <= 16 and components below 2^30.
ExactRational circumradius_fast(const int64_t* v, uint32_t k, uint32_t d) {
  if (k == 1) {
    const u128 p = u128(dot(v, v, d));  // < 2^64
    if (p == 0) return infinite_rational();
    return ExactRational{WideInt::from_u128(p * p), WideInt::from_u128(p).shifted_left(2)};
  }
  if (k == 2) {
    // b^T adj(G) b = p r (p + r - 2q): the product of the three squared edge lengths.
    const i128 pi = dot(v, v, d), ri = dot(v + d, v + d, d), qi = dot(v, v + d, d);
    const u128 p = u128(pi), r = u128(ri), q = magnitude(qi);
    const u128 g = p * r - q * q;
    if (g == 0) return infinite_rational();
    const uint64_t third = uint64_t(pi + ri - 2 * qi);  // |e0 - e1|^2 < 2^64
    return ExactRational{WideInt::from_u128(p * r) * WideInt(third), WideInt::from_u128(g).shifted_left(2)};
  }
  if (k == 3 && d == 3) {
    // G = E E^T, so adj(G) = adj(E)^T adj(E) and b^T adj(G) b = |adj(E) b|^2, where the
    // columns of adj(E) are the cross products below. Each term of x is below
    // 3 2^60 * 2^61, the sum of three below 2^125.2; det(E) below 2^93.
    const int64_t* e[3] = {v, v + 3, v + 6};
    int64_t cross[3][3];  // cross[i] = e[i+1] x e[i+2]; components below 2^61
    for (uint32_t i = 0; i < 3; ++i) {
      const int64_t* a = e[(i + 1) % 3];
      const int64_t* b = e[(i + 2) % 3];
      cross[i][0] = a[1] * b[2] - a[2] * b[1];
      cross[i][1] = a[2] * b[0] - a[0] * b[2];
      cross[i][2] = a[0] * b[1] - a[1] * b[0];
    }
    const i128 det = i128(e[0][0]) * cross[0][0] + i128(e[0][1]) * cross[0][1] + i128(e[0][2]) * cross[0][2];
    if (det == 0) return infinite_rational();
    WideInt num(0);
    int64_t b[3];
    for (uint32_t i = 0; i < 3; ++i) b[i] = int64_t(dot(e[i], e[i], 3));  // < 3 2^60
    for (uint32_t c = 0; c < 3; ++c) {
      const i128 x = i128(b[0]) * cross[0][c] + i128(b[1]) * cross[1][c] + i128(b[2]) * cross[2][c];
      num += square(magnitude(x));
    }
    return ExactRational{num, square(magnitude(det)).shifted_left(2)};
  }
  return circumradius_bareiss(v, k, d);
}

// Cross multiplication, exact in WideInt2; each negative denominator flips the comparison.
int compare_finite(const ExactRational& a, const ExactRational& b) {
  const int c = compare(mul_wide(a.num, b.den), mul_wide(b.num, a.den));
  return c * a.den.sign() * b.den.sign();
}

}  // namespace

unsigned __int128 squared_distance_to_barycentre(const uint32_t* const* face, uint32_t k, const uint32_t* w,
                                                 uint32_t d) {
  u128 sum = 0;
  for (uint32_t c = 0; c < d; ++c) {
    int64_t x = 0;
    for (uint32_t i = 0; i < k; ++i) x += int64_t(w[c]) - int64_t(face[i][c]);
    const u128 m = x < 0 ? 0 - uint64_t(x) : uint64_t(x);
    sum += m * m;
  }
  return sum;
}

WideInt gram_determinant(const int64_t* vectors, uint32_t k, uint32_t d) {
  if (k == 0) return WideInt(1);
  if (!supported(k, d) || !components_in_range(vectors, k * d)) return WideInt(0);
  return gram_fast(vectors, k, d);
}

WideInt gram_determinant_bareiss(const int64_t* vectors, uint32_t k, uint32_t d) {
  if (k == 0) return WideInt(1);
  if (!supported(k, d) || !components_in_range(vectors, k * d)) return WideInt(0);
  return gram_bareiss(vectors, k, d);
}

WideInt squared_volume_scaled(const uint32_t* const* simplex, uint32_t k, uint32_t d) {
  if (k == 0) return WideInt(1);
  EdgeArray v;
  if (!supported(k, d) || !make_edges(simplex, k, d, v.data())) return WideInt(0);
  return gram_fast(v.data(), k, d);
}

ExactRational circumradius_squared(const uint32_t* const* simplex, uint32_t k, uint32_t d) {
  if (k == 0) return ExactRational{WideInt(0), WideInt(1)};
  EdgeArray v;
  if (!supported(k, d) || !make_edges(simplex, k, d, v.data())) return infinite_rational();
  return circumradius_fast(v.data(), k, d);
}

ExactRational circumradius_squared_bareiss(const uint32_t* const* simplex, uint32_t k, uint32_t d) {
  if (k == 0) return ExactRational{WideInt(0), WideInt(1)};
  EdgeArray v;
  if (!supported(k, d) || !make_edges(simplex, k, d, v.data())) return infinite_rational();
  return circumradius_bareiss(v.data(), k, d);
}

ExactRational aspect_ratio(const uint32_t* const* simplex, uint32_t k, uint32_t d) {
  if (k == 0) return ExactRational{WideInt(1), WideInt(1)};
  EdgeArray v;
  if (!supported(k, d) || !make_edges(simplex, k, d, v.data())) return infinite_rational();
  const WideInt volume = gram_fast(v.data(), k, d);
  if (volume.is_zero()) return infinite_rational();
  // Edges p_i p_j with i, j >= 1 are e_i - e_j, so S = sum_i |e_i|^2 + sum_{i<j} |e_i - e_j|^2
  // = k tr(G) - 2 sum_{i<j} G_ij. Below 136 2^64 in magnitude throughout.
  i128 trace = 0, off = 0;
  for (uint32_t i = 0; i < k; ++i) {
    trace += dot(v.data() + i * d, v.data() + i * d, d);
    for (uint32_t j = i + 1; j < k; ++j) off += dot(v.data() + i * d, v.data() + j * d, d);
  }
  const WideInt s = WideInt::from_i128(i128(k) * trace - 2 * off);
  WideInt num = s;
  for (uint32_t i = 1; i < k; ++i) num *= s;  // every power up to S^16 < 2^1138 fits
  return ExactRational{num, volume};
}

int compare(const ExactRational& a, const ExactRational& b) {
  const bool ia = is_infinite(a), ib = is_infinite(b);
  if (ia || ib) return int(ia) - int(ib);
  return compare_finite(a, b);
}

int32_t log2_floor_scaled(const ExactRational& q, uint32_t fraction_bits) {
  if (is_infinite(q)) return kLog2OfInfinity;
  if (q.num.sign() * q.den.sign() <= 0) return kLog2OfZero;
  const uint32_t f = std::min(fraction_bits, kMaxLog2FractionBits);
  const WideInt n = q.num.abs(), d = q.den.abs();
  // 2^(e-1) < n / d < 2^(e+1) for e the difference of the bit lengths: floor(log2) is e or
  // e - 1. Both shifts stay below 2^(bit length of n or d): they fit.
  int32_t e = int32_t(n.bit_length()) - int32_t(d.bit_length());
  if (e >= 0 ? n < d.shifted_left(uint32_t(e)) : n.shifted_left(uint32_t(-e)) < d) --e;
  if (f == 0) return e;
  // Now 2^(F e) <= (n/d)^F < 2^(F e + F), F = 2^f: the result is F e + j for the largest
  // j in [0, F) with 2^(F e + j) d^F <= n^F. Fourth powers of WideInts fit in 4 L limbs, and
  // the shifts below add at most F bits to them (one limb more).
  using Wide4 = BasicWideInt<4 * kWideIntLimbs + 1>;
  const int32_t F = int32_t(1) << f;
  Wide4 np = Wide4::resized(mul_wide(n, n)), dp = Wide4::resized(mul_wide(d, d));
  if (f == 2) {
    np = np * np;
    dp = dp * dp;
  }
  auto holds = [&](int32_t s) {
    return s >= 0 ? dp.shifted_left(uint32_t(s)) <= np : dp <= np.shifted_left(uint32_t(-s));
  };
  int32_t lo = 0, hi = F;  // holds(F e + lo), !holds(F e + hi)
  while (hi - lo > 1) {
    const int32_t mid = (lo + hi) / 2;
    (holds(F * e + mid) ? lo : hi) = mid;
  }
  return F * e + lo;
}

}  // namespace gencode
