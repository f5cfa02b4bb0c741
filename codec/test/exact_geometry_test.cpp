#include "exact/exact_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "exact/wide_int.h"

namespace gencode {

// gtest prints values in decimal.
template <uint32_t L>
void PrintTo(const BasicWideInt<L>& x, std::ostream* os) {
  *os << x.to_string();
}

namespace {

using i128 = __int128;
using u128 = unsigned __int128;
using W40 = BasicWideInt<40>;  // the brute-force determinants below (Cayley-Menger: ~2^1190)

constexpr uint32_t kTop = (1u << 30) - 1;  // the largest grid coordinate

std::string to_string(i128 v) {
  if (v == 0) return "0";
  u128 m = v < 0 ? 0 - u128(v) : u128(v);
  std::string s;
  while (m != 0) {
    s.push_back(char('0' + int(m % 10)));
    m /= 10;
  }
  if (v < 0) s.push_back('-');
  std::reverse(s.begin(), s.end());
  return s;
}

i128 random_i128(std::mt19937_64& rng, uint32_t max_bits) {
  const uint32_t bits = uint32_t(rng() % (max_bits + 1));
  u128 m = (u128(rng()) << 64) | rng();
  m = bits == 0 ? 0 : m >> (128 - bits);
  return rng() % 2 ? -i128(m) : i128(m);
}

// A random value of exactly `bits` bits (bits >= 1), positive.
template <uint32_t L = kWideIntLimbs>
BasicWideInt<L> random_wide(std::mt19937_64& rng, uint32_t bits) {
  BasicWideInt<L> x(1);
  for (uint32_t left = bits - 1; left != 0;) {
    const uint32_t c = std::min<uint32_t>(left, 32);
    x = x.shifted_left(c) + BasicWideInt<L>(rng() & ((uint64_t(1) << c) - 1));
    left -= c;
  }
  return x;
}

WideInt power(const WideInt& base, uint32_t e) {
  WideInt r(1);
  for (uint32_t i = 0; i < e; ++i) r *= base;
  return r;
}

WideInt two_to(uint32_t e) { return WideInt(1).shifted_left(e); }

// ---------------------------------------------------------------------------------------------
// Brute force: Bareiss with row pivoting on a general (not symmetric) matrix, row-major n x n.

template <uint32_t L>
BasicWideInt<L> determinant(std::vector<BasicWideInt<L>> m, uint32_t n) {
  if (n == 0) return BasicWideInt<L>(1);
  BasicWideInt<L> prev(1);
  bool negate = false;
  for (uint32_t k = 0; k + 1 < n; ++k) {
    if (m[k * n + k].is_zero()) {
      uint32_t r = k + 1;
      while (r < n && m[r * n + k].is_zero()) ++r;
      if (r == n) return BasicWideInt<L>(0);
      for (uint32_t j = 0; j < n; ++j) std::swap(m[k * n + j], m[r * n + j]);
      negate = !negate;
    }
    for (uint32_t i = k + 1; i < n; ++i) {
      for (uint32_t j = k + 1; j < n; ++j) {
        const auto t = mul_wide(m[i * n + j], m[k * n + k]) - mul_wide(m[i * n + k], m[k * n + j]);
        m[i * n + j] = BasicWideInt<L>::resized(div_exact(t, prev));
      }
    }
    prev = m[k * n + k];
  }
  return negate ? -m[n * n - 1] : m[n * n - 1];
}

// ---------------------------------------------------------------------------------------------
// Simplices as flat coordinate arrays: (k + 1) rows of d coordinates.

std::vector<const uint32_t*> rows_of(const std::vector<uint32_t>& c, uint32_t d) {
  std::vector<const uint32_t*> rows;
  for (size_t i = 0; i < c.size(); i += d) rows.push_back(c.data() + i);
  return rows;
}
uint32_t k_of(const std::vector<uint32_t>& c, uint32_t d) { return uint32_t(c.size() / d) - 1; }

WideInt volume(const std::vector<uint32_t>& c, uint32_t d) {
  return squared_volume_scaled(rows_of(c, d).data(), k_of(c, d), d);
}
ExactRational circumradius(const std::vector<uint32_t>& c, uint32_t d) {
  return circumradius_squared(rows_of(c, d).data(), k_of(c, d), d);
}
ExactRational circumradius_general(const std::vector<uint32_t>& c, uint32_t d) {
  return circumradius_squared_bareiss(rows_of(c, d).data(), k_of(c, d), d);
}
ExactRational aspect(const std::vector<uint32_t>& c, uint32_t d) {
  return aspect_ratio(rows_of(c, d).data(), k_of(c, d), d);
}

std::vector<int64_t> edges_of(const std::vector<uint32_t>& c, uint32_t d) {
  std::vector<int64_t> e;
  for (size_t i = d; i < c.size(); ++i) e.push_back(int64_t(c[i]) - int64_t(c[i % d]));
  return e;
}

// The corner simplex 0, s e_1, ..., s e_k in d dimensions.
std::vector<uint32_t> corner_simplex(uint32_t k, uint32_t d, uint32_t s) {
  std::vector<uint32_t> c((k + 1) * d, 0);
  for (uint32_t i = 1; i <= k; ++i) c[i * d + (i - 1)] = s;
  return c;
}

// The regular simplex s e_1, ..., s e_{k+1} (edges of squared length 2 s^2), k + 1 <= d.
std::vector<uint32_t> regular_simplex(uint32_t k, uint32_t d, uint32_t s) {
  std::vector<uint32_t> c((k + 1) * d, 0);
  for (uint32_t i = 0; i <= k; ++i) c[i * d + i] = s;
  return c;
}

std::vector<uint32_t> random_simplex(std::mt19937_64& rng, uint32_t k, uint32_t d, int kind) {
  std::vector<uint32_t> c((k + 1) * d);
  for (uint32_t& x : c) {
    switch (kind) {
      case 0: x = uint32_t(rng() % 2) * kTop; break;   // grid corners
      case 1: x = uint32_t(rng()) & kTop; break;       // anywhere
      case 2: x = uint32_t(rng() % 65536); break;      // 16-bit grid
      default: x = kTop - uint32_t(rng() % 4); break;  // a tiny cluster near 2^30
    }
  }
  return c;
}

ExactRational rational(const WideInt& num, const WideInt& den) { return ExactRational{num, den}; }

// det(E E^T) = sum over k-subsets S of the columns of det(E_S)^2 (Cauchy-Binet).
W40 cauchy_binet(const std::vector<int64_t>& e, uint32_t k, uint32_t d) {
  W40 sum(0);
  for (uint32_t mask = 0; mask < (1u << d); ++mask) {
    if (uint32_t(__builtin_popcount(mask)) != k) continue;
    std::vector<W40> m;
    for (uint32_t i = 0; i < k; ++i)
      for (uint32_t c = 0; c < d; ++c)
        if (mask >> c & 1) m.push_back(W40(e[i * d + c]));
    const W40 det = determinant(m, k);
    sum += det * det;
  }
  return sum;
}

// ---------------------------------------------------------------------------------------------
// WideInt

TEST(WideInt, ConstructsAndPrints) {
  EXPECT_EQ(WideInt().to_string(), "0");
  EXPECT_EQ(WideInt(0).sign(), 0);
  EXPECT_EQ(WideInt(-1).to_string(), "-1");
  EXPECT_EQ(WideInt(INT64_MIN).to_string(), "-9223372036854775808");
  EXPECT_EQ(WideInt(INT64_MAX).to_string(), "9223372036854775807");
  EXPECT_EQ(WideInt(UINT64_MAX).to_string(), "18446744073709551615");
  EXPECT_EQ(WideInt::from_u128(~u128(0)).to_string(), "340282366920938463463374607431768211455");
  EXPECT_EQ(WideInt::from_i128(i128(u128(1) << 127)).to_string(), "-170141183460469231731687303715884105728");
  EXPECT_EQ(two_to(64).to_string(), "18446744073709551616");
  EXPECT_EQ(two_to(200).to_string(), "1606938044258990275541962092341162602522202993782792835301376");
  EXPECT_EQ(power(WideInt(10), 19).to_string(), "1" + std::string(19, '0'));
  EXPECT_EQ((power(WideInt(10), 19) - 1).to_string(), std::string(19, '9'));
  EXPECT_EQ(power(WideInt(10), 57).to_string(), "1" + std::string(57, '0'));
  EXPECT_EQ(power(WideInt(3), 300).to_string(),
            "13689147905858837599132602738208831596646369562533743647148019007836899717749907"
            "6593800206155688941388250484440597994042813512732765695774566001");
  // The largest WideInt, 2^1216 - 1 (367 digits).
  const WideInt top = (two_to(1215) - 1).shifted_left(1) + 1;
  EXPECT_EQ(top.bit_length(), 1216u);
  EXPECT_EQ(top.to_string().size(), 367u);
  EXPECT_EQ(top.to_string().substr(0, 20), "11284302696536965525");
  EXPECT_EQ(WideInt(0).bit_length(), 0u);
  EXPECT_EQ(WideInt(1).bit_length(), 1u);
  EXPECT_EQ(two_to(100).bit_length(), 101u);
}

TEST(WideInt, MatchesInt128OnRandomValues) {
  std::mt19937_64 rng(7);
  for (int it = 0; it < 20000; ++it) {
    const i128 a = random_i128(rng, 126), b = random_i128(rng, 126);
    const WideInt wa = WideInt::from_i128(a), wb = WideInt::from_i128(b);
    ASSERT_EQ(wa.to_string(), to_string(a));
    ASSERT_EQ(wa + wb, WideInt::from_i128(a + b));
    ASSERT_EQ(wa - wb, WideInt::from_i128(a - b));
    ASSERT_EQ(compare(wa, wb), a < b ? -1 : a > b ? 1 : 0);
    ASSERT_EQ(wa == wb, a == b);
    ASSERT_EQ(wa.sign(), a < 0 ? -1 : a > 0 ? 1 : 0);
    // Products and exact quotients of values up to 63 bits.
    const i128 x = random_i128(rng, 63), y = random_i128(rng, 63);
    const WideInt wx = WideInt::from_i128(x), wy = WideInt::from_i128(y);
    ASSERT_EQ(wx * wy, WideInt::from_i128(x * y));
    ASSERT_EQ((wx * wy).to_string(), to_string(x * y));
    if (y != 0) {
      ASSERT_EQ(div_exact(WideInt::from_i128(x * y), wy), wx);
    }
    const uint32_t s = uint32_t(rng() % 64);
    ASSERT_EQ(wx.shifted_left(s), WideInt::from_i128(x * (i128(1) << s)));
  }
  // Every small quotient, signs included.
  for (int64_t q = -300; q <= 300; ++q)
    for (int64_t b = -40; b <= 40; ++b)
      if (b != 0) {
        ASSERT_EQ(div_exact(WideInt(q * b), WideInt(b)), WideInt(q));
      }
}

TEST(WideInt, IdentitiesOnBigValues) {
  std::mt19937_64 rng(11);
  for (int it = 0; it < 3000; ++it) {
    const uint32_t ab = 1 + uint32_t(rng() % 1100), bb = 1 + uint32_t(rng() % 1100);
    WideInt a = random_wide(rng, ab), b = random_wide(rng, bb);
    if (rng() % 2) a = -a;
    if (rng() % 2) b = -b;
    ASSERT_EQ((a + b) - b, a);
    ASSERT_EQ((a - b) + b, a);
    ASSERT_EQ(a + b, b + a);
    ASSERT_EQ(a - a, WideInt(0));
    ASSERT_EQ(-(-a), a);
    ASSERT_EQ(compare(a, b), -compare(b, a));
    ASSERT_EQ(compare(a + b, a), b.sign());
    const WideInt2 p = mul_wide(a, b);
    ASSERT_EQ(p, mul_wide(b, a));
    ASSERT_EQ(p.sign(), a.sign() * b.sign());
    ASSERT_EQ(div_exact(p, b), WideInt2::resized(a));
    ASSERT_EQ(div_exact(p, a), WideInt2::resized(b));
    // Divisors with factors of two (the exact division strips them first).
    const uint32_t t = uint32_t(rng() % 130);
    const WideInt2 p2 = p.shifted_left(t);
    ASSERT_EQ(div_exact(p2, WideInt2::resized(b).shifted_left(t)), WideInt2::resized(a));
    // Distributivity, in the wide type.
    const WideInt c = random_wide(rng, 1 + uint32_t(rng() % 1000));
    ASSERT_EQ(mul_wide(a + c, b), mul_wide(a, b) + mul_wide(c, b));
    if (ab + bb <= 1216) {
      ASSERT_EQ(WideInt2::resized(a * b), p);
    }
    // Shifts are multiplications by powers of two.
    const uint32_t s = uint32_t(rng() % 100);
    ASSERT_EQ(WideInt2::resized(a.shifted_left(s)), mul_wide(a, two_to(s)));
    // Decimal output is consistent with multiplication by 10.
    ASSERT_EQ((a * WideInt(10)).to_string(), a.to_string() + "0");
  }
}

TEST(WideInt, ProductsOfTheLargestValuesFit) {
  const WideInt top = (two_to(1215) - 1).shifted_left(1) + 1;  // 2^1216 - 1
  const WideInt2 sq = mul_wide(top, top);
  EXPECT_EQ(sq.bit_length(), 2432u);
  EXPECT_EQ(div_exact(sq, top), WideInt2::resized(top));
  EXPECT_EQ(WideInt::resized(div_exact(sq, top)), top);
  EXPECT_EQ(mul_wide(top, -top), -sq);
  EXPECT_EQ(top + (-top), WideInt(0));
  // (2^1216 - 1)^2 = 2^2432 - 2^1217 + 1.
  const WideInt2 expected = WideInt2(1).shifted_left(2431) - WideInt2(1).shifted_left(1216) +
                            WideInt2(1).shifted_left(2431) - WideInt2(1).shifted_left(1216) + 1;
  EXPECT_EQ(sq, expected);
}

// ---------------------------------------------------------------------------------------------
// Distance to the barycentre

TEST(ExactGeometry, SquaredDistanceToBarycentre) {
  const uint32_t a[2] = {0, 0}, b[2] = {2, 0}, w[2] = {1, 1};
  const uint32_t* face[2] = {a, b};
  EXPECT_TRUE(squared_distance_to_barycentre(face, 2, w, 2) == 4);  // 2^2 * 1
  EXPECT_TRUE(squared_distance_to_barycentre(face, 1, w, 2) == 2);
  // Extremes: 17 points at the origin, w at the far corner, 16 dimensions.
  std::vector<uint32_t> zero(16, 0), far(16, kTop);
  std::vector<const uint32_t*> origin(17, zero.data());
  const u128 m = u128(17) * kTop;
  EXPECT_TRUE(squared_distance_to_barycentre(origin.data(), 17, far.data(), 16) == 16 * m * m);
  // Random faces against the definition.
  std::mt19937_64 rng(3);
  for (int it = 0; it < 2000; ++it) {
    const uint32_t d = 1 + uint32_t(rng() % 16), k = 1 + uint32_t(rng() % 17);
    const std::vector<uint32_t> c = random_simplex(rng, k, d, int(rng() % 4));  // k + 1 rows
    const std::vector<const uint32_t*> rows = rows_of(c, d);
    u128 expected = 0;
    for (uint32_t x = 0; x < d; ++x) {
      i128 s = i128(k) * c[k * d + x];
      for (uint32_t i = 0; i < k; ++i) s -= c[i * d + x];
      expected += u128(s * s);
    }
    ASSERT_TRUE(squared_distance_to_barycentre(rows.data(), k, rows[k], d) == expected);
  }
}

// ---------------------------------------------------------------------------------------------
// Volumes

TEST(ExactGeometry, VolumeKnownValues) {
  EXPECT_EQ(volume({0, 0, 3, 4}, 2), WideInt(25));         // segment: |e|^2
  EXPECT_EQ(volume({0, 0, 1, 0, 0, 1}, 2), WideInt(1));    // (2! area)^2 = 1
  EXPECT_EQ(volume({0, 0, 5, 0, 5, 5}, 2), WideInt(625));  // half a square of side 5
  for (uint32_t s : {1u, 1000u, 1u << 29, kTop}) {
    const WideInt s2 = WideInt(s) * WideInt(s);
    // Equilateral triangle of squared side 2 s^2: 4 area^2 = 3 s^4.
    EXPECT_EQ(volume({s, 0, 0, 0, s, 0, 0, 0, s}, 3), WideInt(3) * s2 * s2);
    // Regular tetrahedron of squared edge 2 s^2: (3! vol)^2 = 4 s^6.
    EXPECT_EQ(volume({0, 0, 0, s, s, 0, s, 0, s, 0, s, s}, 3), WideInt(4) * power(s2, 3));
  }
  // Corner and standard simplices in 16-D, at the largest coordinate: s^(2k) and (k+1) s^(2k).
  const WideInt s2 = WideInt(kTop) * WideInt(kTop);
  for (uint32_t k = 1; k <= 16; ++k) {
    EXPECT_EQ(volume(corner_simplex(k, 16, kTop), 16), power(s2, k)) << k;
    if (k < 16) {
      EXPECT_EQ(volume(regular_simplex(k, 16, kTop), 16), WideInt(k + 1) * power(s2, k));
    }
  }
  // Unit simplices of every dimension.
  for (uint32_t k = 1; k <= 16; ++k) EXPECT_EQ(volume(corner_simplex(k, k, 1), k), WideInt(1));
  EXPECT_EQ(volume(corner_simplex(16, 16, kTop), 16).bit_length(), 960u);
}

TEST(ExactGeometry, VolumeDegenerate) {
  EXPECT_EQ(volume({7, 7, 7, 7}, 2), WideInt(0));                            // coincident
  EXPECT_EQ(volume({1, 2, 3, 1, 2, 3, 1, 2, 3}, 3), WideInt(0));             // three times the same point
  EXPECT_EQ(volume({0, 0, 0, 1, 1, 1, 3, 3, 3}, 3), WideInt(0));             // collinear
  EXPECT_EQ(volume({0, 0, kTop, kTop, kTop / 3, kTop / 3}, 2), WideInt(0));  // kTop = 3 * 357913941
  EXPECT_EQ(volume({0, 0, 0, 4, 0, 0, 0, 4, 0, 4, 4, 0}, 3), WideInt(0));    // coplanar (k = d)
  EXPECT_EQ(volume({0, 0, 1, 0, 0, 1, 1, 1}, 2), WideInt(0));                // k > d: a square in 2-D
  // Coplanar tetrahedron in 16-D (general elimination).
  std::vector<uint32_t> c(4 * 16, 5);
  c[16 + 3] = kTop;
  c[32 + 7] = kTop;
  c[48 + 3] = kTop;
  c[48 + 7] = kTop;
  c[48 + 0] = 5;  // p3 - p0 = (p1 - p0) + (p2 - p0)
  EXPECT_EQ(volume(c, 16), WideInt(0));
  EXPECT_TRUE(is_infinite(circumradius(c, 16)));
  EXPECT_TRUE(is_infinite(aspect(c, 16)));
  EXPECT_EQ(gram_determinant(nullptr, 0, 3), WideInt(1));
  const int64_t v[4] = {1, 2, 3, 4};
  EXPECT_EQ(gram_determinant(v, 2, 1), WideInt(0));  // k > d
  EXPECT_EQ(gram_determinant(v, 1, 4), WideInt(30));
}

TEST(ExactGeometry, NearlyCollinearTriangleAtTheGridLimit) {
  // p2 is within a few units of the midpoint of p0 p1, 2^30 apart. |e1 x e2|^2 is the exact
  // Gram determinant; the double evaluation of p r - q^2 cancels 2^120-sized terms.
  const std::vector<uint32_t> c = {1, 2, 3, 1073741823, 1073741822, 1073741820, 536870909, 536870909, 536870909};
  const std::vector<int64_t> e = edges_of(c, 3);
  const i128 x = i128(e[1]) * e[5] - i128(e[2]) * e[4], y = i128(e[2]) * e[3] - i128(e[0]) * e[5],
             z = i128(e[0]) * e[4] - i128(e[1]) * e[3];
  const i128 exact = x * x + y * y + z * z;
  EXPECT_EQ(volume(c, 3), WideInt::from_i128(exact));
  EXPECT_EQ(volume(c, 3).to_string(), "576460723312394653");
  EXPECT_EQ(gram_determinant_bareiss(e.data(), 2, 3), WideInt::from_i128(exact));
  double p = 0, q = 0, r = 0;
  for (int i = 0; i < 3; ++i) {
    p += double(e[i]) * double(e[i]);
    r += double(e[3 + i]) * double(e[3 + i]);
    q += double(e[i]) * double(e[3 + i]);
  }
  EXPECT_GT(std::abs(p * r - q * q - double(exact)), 0.5 * double(exact));  // doubles are far off
  // The circumradius is huge but finite and the same on both paths.
  const ExactRational r2 = circumradius(c, 3);
  ASSERT_FALSE(is_infinite(r2));
  EXPECT_EQ(r2.num, circumradius_general(c, 3).num);
  EXPECT_EQ(r2.den, circumradius_general(c, 3).den);
  EXPECT_EQ(log2_floor_scaled(r2, 0), 119);  // R^2 = 2^119.75
}

TEST(ExactGeometry, VolumeMatchesCauchyBinet) {
  std::mt19937_64 rng(5);
  struct Shape {
    uint32_t k, d;
  };
  const Shape shapes[] = {{1, 1}, {1, 16}, {2, 2},   {2, 3},   {2, 16},  {3, 3}, {3, 4},  {3, 16}, {4, 5},
                          {5, 5}, {6, 8},  {15, 16}, {16, 16}, {12, 13}, {8, 9}, {4, 16}, {14, 15}};
  for (const Shape& s : shapes) {
    for (int kind = 0; kind < 4; ++kind) {
      for (int it = 0; it < 3; ++it) {
        const std::vector<uint32_t> c = random_simplex(rng, s.k, s.d, kind);
        const std::vector<int64_t> e = edges_of(c, s.d);
        const W40 expected = cauchy_binet(e, s.k, s.d);
        const WideInt v = volume(c, s.d);
        ASSERT_EQ(W40::resized(v), expected) << s.k << " " << s.d << " " << kind;
        ASSERT_EQ(gram_determinant(e.data(), s.k, s.d), v);
        ASSERT_EQ(gram_determinant_bareiss(e.data(), s.k, s.d), v);
      }
    }
  }
  // Nearly degenerate in 16-D: p3 close to p1 + p2 - p0, everything near 2^30.
  for (int it = 0; it < 20; ++it) {
    std::vector<uint32_t> c = random_simplex(rng, 3, 16, 1);
    for (uint32_t x = 0; x < 16; ++x) {
      const int64_t t = int64_t(c[16 + x]) + c[32 + x] - c[x] + int64_t(rng() % 3) - 1;
      c[48 + x] = uint32_t(std::min<int64_t>(std::max<int64_t>(t, 0), kTop));
    }
    const std::vector<int64_t> e = edges_of(c, 16);
    ASSERT_EQ(W40::resized(volume(c, 16)), cauchy_binet(e, 3, 16));
  }
}

// ---------------------------------------------------------------------------------------------
// Circumradius

TEST(ExactGeometry, CircumradiusKnownValues) {
  // Segment: (L / 2)^2.
  EXPECT_EQ(compare(circumradius({0, 0, 3, 4}, 2), rational(25, 4)), 0);
  // Right triangle 3-4-5 (times t): R = hypotenuse / 2.
  for (uint32_t t : {1u, 7u, 1u << 27}) {
    const WideInt t2 = WideInt(t) * WideInt(t);
    EXPECT_EQ(compare(circumradius({0, 0, 0, 3 * t, 0, 0, 0, 4 * t, 0}, 3), rational(WideInt(25) * t2, 4)), 0);
  }
  for (uint32_t s : {1u, 3u, 1000u, kTop}) {
    const WideInt s2 = WideInt(s) * WideInt(s);
    // Equilateral triangle of squared side a^2 = 2 s^2: R^2 = a^2 / 3.
    EXPECT_EQ(compare(circumradius({s, 0, 0, 0, s, 0, 0, 0, s}, 3), rational(WideInt(2) * s2, 3)), 0);
    // Regular tetrahedron, a^2 = 2 s^2: R^2 = 3 a^2 / 8.
    EXPECT_EQ(compare(circumradius({0, 0, 0, s, s, 0, s, 0, s, 0, s, s}, 3), rational(WideInt(6) * s2, 8)), 0);
    // Half square: R = diagonal / 2.
    EXPECT_EQ(compare(circumradius({0, 0, s, 0, s, s}, 2), rational(s2, 2)), 0);
  }
  // Regular simplices in 16-D: R^2 = a^2 k / (2 (k + 1)) = s^2 k / (k + 1); corner simplices:
  // the circumcentre is (s/2, ..., s/2), R^2 = k s^2 / 4.
  for (uint32_t s : {2u, kTop}) {
    const WideInt s2 = WideInt(s) * WideInt(s);
    for (uint32_t k = 1; k <= 16; ++k) {
      if (k < 16) {
        EXPECT_EQ(compare(circumradius(regular_simplex(k, 16, s), 16), rational(s2 * k, k + 1)), 0);
      }
      EXPECT_EQ(compare(circumradius(corner_simplex(k, 16, s), 16), rational(s2 * k, 4)), 0);
    }
  }
  // The point has radius 0.
  const uint32_t p[2] = {4, 5};
  const uint32_t* one[1] = {p};
  EXPECT_EQ(compare(circumradius_squared(one, 0, 2), rational(0, 1)), 0);
}

TEST(ExactGeometry, CircumradiusDegenerateIsInfinite) {
  EXPECT_TRUE(is_infinite(circumradius({3, 3, 3, 3}, 2)));
  EXPECT_TRUE(is_infinite(circumradius({0, 0, 0, 1, 1, 1, 3, 3, 3}, 3)));
  EXPECT_TRUE(is_infinite(circumradius({0, 0, 0, 1, 1, 1, 3, 3, 3}, 3)));
  EXPECT_TRUE(is_infinite(circumradius({0, 0, 0, 4, 0, 0, 0, 4, 0, 4, 4, 0}, 3)));  // coplanar
  EXPECT_TRUE(is_infinite(circumradius({0, 0, 0, 4, 0, 0, 0, 4, 0, 4, 4, 0}, 3)));
  EXPECT_TRUE(is_infinite(circumradius({0, 0, 1, 0, 0, 1, 1, 1}, 2)));  // k > d
  EXPECT_TRUE(is_infinite(circumradius_general({0, 0, 0, 1, 1, 1, 3, 3, 3}, 3)));
  EXPECT_EQ(compare(circumradius({0, 0, 3, 3, 7, 7}, 2), infinite_rational()), 0);
  EXPECT_EQ(compare(circumradius({0, 0, 3, 3, 7, 8}, 2), infinite_rational()), -1);
}

// -det(D) / (2 det(CM)) computed from the Cayley-Menger matrices themselves, by brute force.
TEST(ExactGeometry, CircumradiusMatchesCayleyMenger) {
  std::mt19937_64 rng(9);
  struct Shape {
    uint32_t k, d;
  };
  const Shape shapes[] = {{1, 1}, {1, 5}, {2, 2}, {2, 3},  {2, 16},  {3, 3},  {3, 7},
                          {4, 4}, {5, 9}, {7, 7}, {8, 16}, {15, 16}, {16, 16}};
  for (const Shape& s : shapes) {
    for (int kind = 0; kind < 4; ++kind) {
      const std::vector<uint32_t> c = random_simplex(rng, s.k, s.d, kind);
      const uint32_t n = s.k + 1;
      std::vector<W40> dm(n * n), cm((n + 1) * (n + 1), W40(1));
      cm[0] = W40(0);
      for (uint32_t i = 0; i < n; ++i) {
        for (uint32_t j = 0; j < n; ++j) {
          u128 l2 = 0;
          for (uint32_t x = 0; x < s.d; ++x) {
            const int64_t t = int64_t(c[i * s.d + x]) - int64_t(c[j * s.d + x]);
            l2 += u128(t * t);
          }
          dm[i * n + j] = W40::from_u128(l2);
          cm[(i + 1) * (n + 1) + j + 1] = W40::from_u128(l2);
        }
      }
      const W40 det_d = determinant(dm, n), det_cm = determinant(cm, n + 1);
      const WideInt g = volume(c, s.d);
      // det(CM) = (-1)^(k+1) 2^k det(G).
      const W40 expected_cm = W40::resized(g).shifted_left(s.k);
      ASSERT_EQ(det_cm, s.k % 2 ? expected_cm : -expected_cm) << s.k << " " << s.d;
      const ExactRational r2 = circumradius(c, s.d);
      if (det_cm.is_zero()) {
        ASSERT_TRUE(is_infinite(r2));
        continue;
      }
      ASSERT_GT(r2.den.sign(), 0);
      // num / den == -det(D) / (2 det(CM)), and both fields equal the general path's.
      ASSERT_EQ(mul_wide(W40::resized(r2.num), det_cm.shifted_left(1)), mul_wide(-det_d, W40::resized(r2.den)));
      const ExactRational general = circumradius_general(c, s.d);
      ASSERT_EQ(r2.num, general.num);
      ASSERT_EQ(r2.den, general.den);
    }
  }
}

TEST(ExactGeometry, ClosedFormsMatchTheGeneralAlgorithm) {
  std::mt19937_64 rng(13);
  for (int it = 0; it < 3000; ++it) {
    const uint32_t k = 1 + uint32_t(rng() % 3);
    const uint32_t d = k == 3 ? 3 : k + uint32_t(rng() % (17 - k));
    int kind = int(rng() % 4);
    std::vector<uint32_t> c = random_simplex(rng, k, d, kind);
    if (it % 5 == 0) std::copy_n(c.begin(), d, c.begin() + d * (rng() % k + 1));  // coincident
    const std::vector<int64_t> e = edges_of(c, d);
    ASSERT_EQ(gram_determinant(e.data(), k, d), gram_determinant_bareiss(e.data(), k, d));
    const ExactRational a = circumradius(c, d), b = circumradius_general(c, d);
    ASSERT_EQ(a.num, b.num);
    ASSERT_EQ(a.den, b.den);
  }
}

// ---------------------------------------------------------------------------------------------
// Aspect ratio

TEST(ExactGeometry, AspectRatioKnownValues) {
  EXPECT_EQ(compare(aspect({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3), rational(16, 1)), 0);  // right isoceles
  for (uint32_t s : {1u, 5u, kTop}) {
    EXPECT_EQ(compare(aspect({s, 0, 0, 0, s, 0, 0, 0, s}, 3), rational(12, 1)), 0);  // equilateral
    EXPECT_EQ(compare(aspect({0, 0, 0, s, s, 0, s, 0, s, 0, s, s}, 3), rational(432, 1)), 0);
  }
  // Regular k-simplex: (k (k + 1))^k / (k + 1), whatever the scale.
  for (uint32_t k = 1; k < 16; ++k) {
    const WideInt expected_num = power(WideInt(k * (k + 1)), k);
    EXPECT_EQ(compare(aspect(regular_simplex(k, 16, kTop), 16), rational(expected_num, k + 1)), 0) << k;
  }
  // Scale invariance, and the ordering of shapes.
  EXPECT_EQ(compare(aspect({0, 0, 3, 0, 1, 2}, 2), aspect({0, 0, 300, 0, 100, 200}, 2)), 0);
  EXPECT_LT(compare(aspect({5, 0, 0, 0, 5, 0, 0, 0, 5}, 3), aspect({0, 0, 1, 0, 0, 1}, 2)), 0);
  EXPECT_LT(compare(aspect({0, 0, 1, 0, 0, 1}, 2), aspect({0, 0, 10, 0, 5, 1}, 2)), 0);
  EXPECT_TRUE(is_infinite(aspect({0, 0, 1, 1, 2, 2}, 2)));
  EXPECT_TRUE(is_infinite(aspect({9, 9, 9, 9}, 2)));
  // The largest numerator: 16-simplex at the grid's corners.
  const ExactRational big = aspect(corner_simplex(16, 16, kTop), 16);
  EXPECT_FALSE(is_infinite(big));
  EXPECT_LE(big.num.bit_length(), 1138u);
}

// ---------------------------------------------------------------------------------------------
// Comparison and log2

TEST(ExactGeometry, CompareTiesAndInfinity) {
  EXPECT_EQ(compare(rational(1, 2), rational(2, 4)), 0);
  EXPECT_EQ(compare(rational(1, 3), rational(1, 2)), -1);
  EXPECT_EQ(compare(rational(2, 3), rational(1, 2)), 1);
  EXPECT_EQ(compare(rational(0, 5), rational(0, 7)), 0);
  EXPECT_EQ(compare(rational(-1, -2), rational(1, 2)), 0);
  EXPECT_EQ(compare(rational(1, -2), rational(0, 1)), -1);
  const ExactRational inf = infinite_rational();
  const WideInt huge = two_to(1200);
  EXPECT_EQ(compare(inf, inf), 0);
  EXPECT_EQ(compare(inf, ExactRational{WideInt(7), WideInt(0)}), 0);
  EXPECT_EQ(compare(inf, rational(huge, 1)), 1);
  EXPECT_EQ(compare(rational(huge, 1), inf), -1);
  EXPECT_EQ(compare(rational(huge, huge - 1), rational(huge + 1, huge)), 1);
  EXPECT_EQ(compare(rational(huge * 3, huge * 6), rational(1, 2)), 0);
  // Equal values from different shapes: two congruent triangles placed differently.
  EXPECT_EQ(compare(circumradius({0, 0, 4, 0, 0, 3}, 2), circumradius({10, 10, 10, 14, 7, 10}, 2)), 0);
}

// 2^L <= q^(2^f) < 2^(L + 1), checked directly.
void expect_log2_bracket(const ExactRational& q, uint32_t f, int32_t l) {
  using Big = BasicWideInt<80>;
  Big n = Big::resized(q.num), d = Big::resized(q.den);
  for (uint32_t i = 0; i < f; ++i) {
    n = n * n;
    d = d * d;
  }
  auto at_least = [&](int64_t e) {  // n / d >= 2^e
    return e >= 0 ? d.shifted_left(uint32_t(e)) <= n : d <= n.shifted_left(uint32_t(-e));
  };
  EXPECT_TRUE(at_least(l)) << q.num.to_string() << "/" << q.den.to_string() << " f=" << f;
  EXPECT_FALSE(at_least(int64_t(l) + 1)) << q.num.to_string() << "/" << q.den.to_string();
}

TEST(ExactGeometry, Log2FloorScaledHandComputed) {
  struct Case {
    int64_t num, den;
    int32_t f0, f1, f2;
  };
  // floor(2^f log2 q), e.g. log2 3 = 1.58496: 1, 3, 6; log2(1/3): -2, -4, -7.
  const Case cases[] = {
      {1, 1, 0, 0, 0},
      {2, 1, 1, 2, 4},
      {3, 1, 1, 3, 6},
      {1, 3, -2, -4, -7},
      {3, 4, -1, -1, -2},
      {4, 3, 0, 0, 1},
      {1, 2, -1, -2, -4},
      {5, 2, 1, 2, 5},
      {1024, 1, 10, 20, 40},
      {1023, 1, 9, 19, 39},
      {7, 7, 0, 0, 0},
      {1, 1000000, -20, -40, -80},
      // Just below and above 2^(1/4), 2^(1/2), 2^(3/4) = 1.189207115, 1.414213562, 1.681792830.
      {1189207115, 1000000000, 0, 0, 0},
      {1189207116, 1000000000, 0, 0, 1},
      {1414213562, 1000000000, 0, 0, 1},
      {1414213563, 1000000000, 0, 1, 2},
      {1681792830, 1000000000, 0, 1, 2},
      {1681792831, 1000000000, 0, 1, 3},
      {1000000000, 1189207116, -1, -1, -2},
      {1000000000, 1189207115, -1, -1, -1},
  };
  for (const Case& c : cases) {
    const ExactRational q = rational(c.num, c.den);
    EXPECT_EQ(log2_floor_scaled(q, 0), c.f0) << c.num << "/" << c.den;
    EXPECT_EQ(log2_floor_scaled(q, 1), c.f1) << c.num << "/" << c.den;
    EXPECT_EQ(log2_floor_scaled(q, 2), c.f2) << c.num << "/" << c.den;
    EXPECT_EQ(log2_floor_scaled(q, 9), c.f2);  // f is capped at kMaxLog2FractionBits
    for (uint32_t f = 0; f <= 2; ++f) expect_log2_bracket(q, f, log2_floor_scaled(q, f));
  }
  // Exact powers of two, of both signs of exponent, up to the capacity.
  for (uint32_t e : {0u, 1u, 63u, 64u, 500u, 1215u}) {
    EXPECT_EQ(log2_floor_scaled(rational(two_to(e), 1), 2), int32_t(4 * e));
    EXPECT_EQ(log2_floor_scaled(rational(1, two_to(e)), 2), -int32_t(4 * e));
    if (e + 3 < 1216) {
      EXPECT_EQ(log2_floor_scaled(rational(two_to(e).shifted_left(3), 8), 1), int32_t(2 * e));
    }
  }
  const WideInt top = (two_to(1215) - 1).shifted_left(1) + 1;  // 2^1216 - 1
  EXPECT_EQ(log2_floor_scaled(rational(top, 1), 2), 4863);
  EXPECT_EQ(log2_floor_scaled(rational(1, top), 2), -4864);
  EXPECT_EQ(log2_floor_scaled(rational(top, top), 2), 0);
  EXPECT_EQ(log2_floor_scaled(rational(top, 1), 0), 1215);
  EXPECT_EQ(log2_floor_scaled(rational(-top, -1), 0), 1215);
  // Sentinels.
  EXPECT_EQ(log2_floor_scaled(rational(0, 5), 1), kLog2OfZero);
  EXPECT_EQ(log2_floor_scaled(rational(-3, 5), 1), kLog2OfZero);
  EXPECT_EQ(log2_floor_scaled(infinite_rational(), 2), kLog2OfInfinity);
}

TEST(ExactGeometry, Log2FloorScaledIsMonotoneAndExact) {
  std::mt19937_64 rng(17);
  std::vector<ExactRational> qs;
  for (int it = 0; it < 400; ++it) {
    const uint32_t nb = 1 + uint32_t(rng() % (it < 200 ? 40 : 1200));
    const uint32_t db = 1 + uint32_t(rng() % (it < 200 ? 40 : 1200));
    qs.push_back(rational(random_wide(rng, nb), random_wide(rng, db)));
  }
  // Neighbours that differ by a hair.
  for (int it = 0; it < 50; ++it) {
    const WideInt n = random_wide(rng, 1100), d = random_wide(rng, 1100);
    qs.push_back(rational(n, d));
    qs.push_back(rational(n + 1, d));
    qs.push_back(rational(n, d + 1));
  }
  qs.push_back(infinite_rational());
  qs.push_back(rational(0, 1));
  std::sort(qs.begin(), qs.end(), [](const ExactRational& a, const ExactRational& b) { return compare(a, b) < 0; });
  for (uint32_t f = 0; f <= 2; ++f) {
    int32_t last = INT32_MIN;
    for (const ExactRational& q : qs) {
      const int32_t l = log2_floor_scaled(q, f);
      ASSERT_LE(last, l);
      last = l;
      if (!is_infinite(q) && !q.num.is_zero()) expect_log2_bracket(q, f, l);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Inputs outside the supported range are defined.

TEST(ExactGeometry, OutOfRangeInputsCountAsDegenerate) {
  const uint32_t big = 1u << 30;
  EXPECT_EQ(volume({0, 0, big, 0, 0, 5}, 2), WideInt(0));
  EXPECT_TRUE(is_infinite(circumradius({0, 0, big, 0, 0, 5}, 2)));
  EXPECT_TRUE(is_infinite(aspect({0, 0, UINT32_MAX, 0, 0, 5}, 2)));
  const std::vector<uint32_t> c17 = corner_simplex(1, 17, 3);
  EXPECT_EQ(volume(c17, 17), WideInt(0));  // d > 16
  const int64_t v[2] = {int64_t(1) << 30, 1};
  EXPECT_EQ(gram_determinant(v, 1, 2), WideInt(0));
  const int64_t w[2] = {-(int64_t(1) << 30) + 1, 1};
  EXPECT_EQ(gram_determinant(w, 1, 2), WideInt(int64_t(kTop) * kTop + 1));
  EXPECT_EQ(squared_volume_scaled(nullptr, 3, 0), WideInt(0));  // d = 0
}

}  // namespace
}  // namespace gencode
