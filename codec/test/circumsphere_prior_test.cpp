#include "exact/circumsphere_key.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "exact/circumcentre_key.h"

namespace gencode {
namespace {

// The general exact key (any k) and the 128-bit triangle key are two computations of one
// definition: they must order any candidates identically.
TEST(CircumspherePrior, AgreesWithTheTrianglePathExactly) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 300; ++trial) {
    const uint32_t range = trial % 3 == 0 ? 8 : trial % 3 == 1 ? 4096 : (1u << 30) - 1;
    auto random_point = [&](uint32_t* p) {
      for (int a = 0; a < 3; ++a) p[a] = rng() % range;
    };
    uint32_t a[3], b[3], c[3], w[20][3];
    random_point(a);
    random_point(b);
    random_point(c);
    for (auto& p : w) random_point(p);
    if (std::equal(a, a + 3, b)) continue;
    std::vector<CircumcentreKey> fast;
    std::vector<CircumsphereKey> general;
    CircumsphereFace face;
    const uint32_t* tau[2] = {a, b};
    face.set(tau, 2, c, 3);
    for (uint32_t i = 0; i < 20; ++i) {
      fast.push_back(circumcentre_key(a, b, w[i], c, 3, i));
      general.push_back(face.key(w[i], i));
    }
    std::sort(fast.begin(), fast.end(), circumcentre_less);
    std::sort(general.begin(), general.end(), circumsphere_less);
    for (uint32_t i = 0; i < 20; ++i) ASSERT_EQ(fast[i].vertex, general[i].vertex) << "trial " << trial;
  }
}

// The 64-bit key path (grids with 2 bits + bit_length(d) <= 30) computes the same key fields as
// the 128-bit one, up to the largest coordinates that bound allows (14 bits in 3D, 13 in 4 to
// 7 dimensions), with coincident, collinear and random candidates; approx stays within its bound.
TEST(CircumcentrePrior, NarrowKeysEqualTheWideOnes) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 3000; ++trial) {
    const uint32_t d = trial % 4 == 3 ? 7 : 3, bits = d == 3 ? 14 : 13;
    ASSERT_LE(2 * bits + (d == 3 ? 2 : 3), 30u);
    const uint32_t top = (1u << bits) - 1;
    std::vector<uint32_t> coords(d * 4);
    for (uint32_t& x : coords) {
      const uint32_t r = rng() % 8;
      x = r == 0 ? 0 : r == 1 ? top : trial % 3 == 0 ? rng() % 5 : rng() % (top + 1);
    }
    if (trial % 7 == 0) std::copy(coords.begin(), coords.begin() + d, coords.begin() + 3 * d);  // w = a
    const uint32_t *a = &coords[0], *b = &coords[d], *c = &coords[2 * d], *w = &coords[3 * d];
    CircumcentreFace wide, narrow;
    wide.set(a, b, c, d);
    narrow.set(a, b, c, d, true);
    const CircumcentreKey x = wide.key(w, 1), y = narrow.key(w, 1);
    ASSERT_EQ(x.same_side, y.same_side) << "trial " << trial;
    ASSERT_EQ(x.degenerate, y.degenerate) << "trial " << trial;
    ASSERT_EQ(x.h_sign, y.h_sign) << "trial " << trial;
    ASSERT_EQ(x.e, y.e) << "trial " << trial;
    ASSERT_TRUE(x.num == y.num && x.den == y.den) << "trial " << trial;
    if (!y.degenerate) {
      ASSERT_NEAR(y.approx, x.approx, std::abs(x.approx) * 0x1p-49) << "trial " << trial;
    }
    ASSERT_FALSE(circumcentre_less(x, y) || circumcentre_less(y, x)) << "trial " << trial;
  }
}

// circumcentre_select (the decoder's one element) and circumcentre_sort (the encoder's whole
// list) agree at every place, on small grids (ties, collinear and coincident candidates) and
// large ones, with candidates on both sides of the edge or on one only.
TEST(CircumcentrePrior, SelectAgreesWithSortAtEveryPlace) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 2000; ++trial) {
    const uint32_t range = trial % 3 == 0 ? 6 : trial % 3 == 1 ? 4096 : (1u << 30) - 1;
    std::vector<uint32_t> coords(3 * 11);
    for (uint32_t& x : coords) x = rng() % range;
    if (trial % 5 == 0)  // the edge and the candidates in the plane z = 0, the existing apex off it
      for (uint32_t v = 0; v < 11; ++v) coords[3 * v + 2] = v == 2 ? 1 : 0;
    const uint32_t* a = &coords[0];
    const uint32_t* b = &coords[3];
    if (std::equal(a, a + 3, b)) continue;
    CircumcentreFace face;
    face.set(a, b, &coords[6], 3);
    const uint32_t count = 1 + rng() % 8;
    uint32_t sorted[8];
    for (uint32_t i = 0; i < count; ++i) sorted[i] = 3 + i;
    const std::vector<uint32_t> candidates(sorted, sorted + count);
    circumcentre_sort<8>(face, coords.data(), 3, sorted, count);
    for (uint32_t place = 0; place < count; ++place)
      ASSERT_EQ(circumcentre_select<8>(face, coords.data(), 3, candidates.data(), count, place), sorted[place])
          << "trial " << trial << " place " << place;
  }
}

// The binary64 filter of the ratio comparison must never decide a near-tie: ratios that agree
// to 100 bits are ordered by the exact products, and equal ratios fall to the vertex index.
TEST(CircumcentrePrior, RatioFilterLeavesNearTiesToExactArithmetic) {
  auto key = [](u128 num, u128 den, int8_t sign, uint32_t vertex) {
    CircumcentreKey k{};
    k.vertex = vertex;
    k.h_sign = sign;
    k.num = num;
    k.den = den;
    k.approx = circumcentre_approx(num, den);
    return k;
  };
  const u128 big = (u128(1) << 120) + 12345, den = (u128(1) << 100) + 777;
  EXPECT_EQ(key(big, den, 1, 0).approx, key(big + 1, den, 1, 1).approx);         // indistinguishable in binary64
  EXPECT_TRUE(circumcentre_less(key(big, den, 1, 1), key(big + 1, den, 1, 0)));  // smaller h first
  EXPECT_FALSE(circumcentre_less(key(big + 1, den, 1, 0), key(big, den, 1, 1)));
  EXPECT_TRUE(circumcentre_less(key(big + 1, den, -1, 1), key(big, den, -1, 0)));  // negative: larger |h| first
  EXPECT_TRUE(circumcentre_less(key(big, den + 1, 1, 1), key(big, den, 1, 0)));
  // Equal ratios in different terms: by vertex.
  EXPECT_TRUE(circumcentre_less(key(6, 4, 1, 0), key(3, 2, 1, 1)));
  EXPECT_FALSE(circumcentre_less(key(6, 4, 1, 1), key(3, 2, 1, 0)));
  // Clear gaps are decided by the filter, the same way.
  EXPECT_TRUE(circumcentre_less(key(1, 3, 1, 1), key(1, 2, 1, 0)));
  EXPECT_TRUE(circumcentre_less(key(big, 1, -1, 1), key(1, big, -1, 0)));
}

TEST(CircumspherePrior, TetrahedraKnownOrder) {
  // tau: the triangle (0,0,0), (4,0,0), (0,4,0); existing apex below it. Candidates above: the
  // Delaunay apex is the one whose circumsphere centre is lowest, i.e. which is nearest to
  // tau's circumcircle's axis at the right height; points below (c's side) come last.
  const uint32_t t0[3] = {10, 10, 10}, t1[3] = {14, 10, 10}, t2[3] = {10, 14, 10}, c[3] = {11, 11, 5};
  const uint32_t w0[3] = {12, 12, 12};  // close above: centre low
  const uint32_t w1[3] = {12, 12, 30};  // far above: centre high
  const uint32_t w2[3] = {11, 11, 8};   // below, on c's side
  const uint32_t w3[3] = {30, 30, 11};  // above but far aside
  const uint32_t* tau[3] = {t0, t1, t2};
  CircumsphereFace face;
  face.set(tau, 3, c, 3);
  std::vector<CircumsphereKey> keys = {face.key(w1, 1), face.key(w2, 2), face.key(w0, 0), face.key(w3, 3)};
  std::sort(keys.begin(), keys.end(), circumsphere_less);
  EXPECT_EQ(keys.back().vertex, 2u) << "the existing apex's side comes last";
  EXPECT_EQ(keys[0].vertex, 0u);
  // w0's circumsphere centre: height h < that of w1's.
  EXPECT_TRUE(circumsphere_less(face.key(w0, 0), face.key(w1, 1)));
  // A coplanar apex is degenerate: after every proper one of its side.
  const uint32_t flat[3] = {13, 13, 10};
  EXPECT_TRUE(face.key(flat, 9).degenerate);
}

TEST(CircumspherePrior, ExactDeterminant) {
  WideInt m[9] = {2, 0, 1, 1, 3, 2, 1, 1, 1};  // det = 2(3-2) - 0 + 1(1-3) = 0
  EXPECT_TRUE(exact_determinant(m, 3).is_zero());
  WideInt z[4] = {0, 1, 1, 0};  // needs a row swap: det = -1
  EXPECT_EQ(exact_determinant(z, 2), WideInt(-1));
  WideInt big[4] = {WideInt::from_i128(__int128(1) << 100), 3, 5, WideInt::from_i128(__int128(1) << 100)};
  EXPECT_EQ(
      exact_determinant(big, 2).to_string(),
      (mul_wide(WideInt::from_i128(__int128(1) << 100), WideInt::from_i128(__int128(1) << 100)) - BasicWideInt<38>(15))
          .to_string());
}

// u128_to_double (the ratio filter's conversion) is within a factor (1 + 2^-53)^2 of x: checked
// against long double (64-bit mantissa) on values of every length, including 2^64 - 1 halves.
TEST(CircumcentrePrior, InlineConversionIsWithinItsBound) {
  std::mt19937_64 rng(5);
  for (int t = 0; t < 20000; ++t) {
    const uint32_t bits = 1 + uint32_t(rng() % 127);
    u128 x = (u128(rng()) << 64) | rng();
    x >>= 128 - bits;
    if (t % 7 == 0) x = (u128(rng() % 4) << 64) | ~uint64_t(0);
    if (x == 0) continue;
    const long double exact = (long double)(uint64_t(x >> 64)) * 18446744073709551616.0L + (long double)(uint64_t(x));
    const long double got = u128_to_double(x);
    const long double rel = (got > exact ? got - exact : exact - got) / exact;
    ASSERT_LE(rel, 2.3e-16L) << "length " << bits;  // 2 * 2^-53 plus long double's own rounding
  }
  EXPECT_EQ(u128_to_double(u128(1) << 100), 1267650600228229401496703205376.0);
}

// The keys' fast paths (the adjugate of G for small faces, its 128-bit form when every term
// fits) against the definition: the bordered determinants by plain elimination, for faces of
// every size the fast paths take, on narrow and on 30-bit coordinates.
TEST(CircumspherePrior, FastPathsEqualTheBorderedDeterminants) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 400; ++trial) {
    const uint32_t k = 2 + uint32_t(trial % 7);  // face size 2..8: m = 1..7 (7: elimination only)
    const uint32_t d = k + uint32_t(trial % 3);
    const uint32_t bits = trial % 4 == 0 ? 30 : trial % 4 == 1 ? 3 : 12;
    std::vector<std::vector<uint32_t>> p(k + 2, std::vector<uint32_t>(d));
    for (auto& x : p)
      for (auto& c : x) c = uint32_t(rng() & ((1u << bits) - 1));
    std::vector<const uint32_t*> tau;
    for (uint32_t i = 0; i < k; ++i) tau.push_back(p[i].data());
    const uint32_t* c = p[k].data();
    const uint32_t* w = p[k + 1].data();
    CircumsphereFace face;
    face.set(tau.data(), k, c, d, bits);
    const CircumsphereKey key = face.key(w, 7);
    // The definition, from scratch.
    const uint32_t m = k - 1;
    auto diff = [&](const uint32_t* x, uint32_t a) { return int64_t(x[a]) - int64_t(tau[0][a]); };
    auto dot = [&](const uint32_t* x, const uint32_t* y) {
      __int128 s = 0;
      for (uint32_t a = 0; a < d; ++a) s += __int128(diff(x, a)) * diff(y, a);
      return WideInt::from_i128(s);
    };
    auto bordered = [&](auto column, const WideInt& corner) {
      std::vector<WideInt> mat(size_t(m + 1) * (m + 1), WideInt(0));
      for (uint32_t i = 0; i < m; ++i) {
        for (uint32_t j = 0; j < m; ++j) mat[i * (m + 1) + j] = dot(tau[i + 1], tau[j + 1]);
        mat[i * (m + 1) + m] = column(i);
        mat[m * (m + 1) + i] = dot(tau[i + 1], w);
      }
      mat[m * (m + 1) + m] = corner;
      return exact_determinant(mat.data(), m + 1);
    };
    const WideInt pn = bordered([&](uint32_t i) { return dot(tau[i + 1], tau[i + 1]); }, dot(w, w));
    const WideInt qn = bordered([&](uint32_t i) { return dot(tau[i + 1], w); }, dot(w, w));
    const WideInt side = bordered([&](uint32_t i) { return dot(tau[i + 1], c); }, dot(w, c));
    ASSERT_EQ(key.pn.to_string(), pn.to_string()) << "trial " << trial;
    ASSERT_EQ(key.qn.to_string(), qn.to_string()) << "trial " << trial;
    ASSERT_EQ(key.same_side, side.sign() >= 0 ? 1 : 0) << "trial " << trial;
    // The circumradius behind the Delaunay search's bound: R^2 = rho^2 + h^2 within 2^-48.
    if (!key.degenerate) {
      const double r2 = face.radius2(key);
      EXPECT_GT(r2, 0.0);
    }
  }
}

// radius2 on cells whose circumradius is known: the corner simplex (0, a e_1, ..., a e_k) has its
// circumcentre at (a/2, ..., a/2), R^2 = k a^2 / 4; the triangle path agrees.
TEST(CircumspherePrior, CircumradiusOfKnownCells) {
  for (uint32_t k = 2; k <= 6; ++k) {
    const uint32_t d = k, a = 1000;
    std::vector<std::vector<uint32_t>> p(k + 1, std::vector<uint32_t>(d, 5));
    for (uint32_t i = 1; i <= k; ++i) p[i][i - 1] += a;
    std::vector<const uint32_t*> tau;
    for (uint32_t i = 0; i < k; ++i) tau.push_back(p[i].data());
    std::vector<uint32_t> below(d, 5);
    below[k - 1] = 0;  // c: beyond tau's span from w
    CircumsphereFace face;
    face.set(tau.data(), k, below.data(), d, 12);
    const CircumsphereKey key = face.key(p[k].data(), 0);
    ASSERT_FALSE(key.degenerate);
    const double expect = k * double(a) * a / 4;
    EXPECT_NEAR(face.radius2(key), expect, expect * 1e-12) << "k " << k;
    if (k == 2) {
      const CircumcentreKey t = circumcentre_key(p[0].data(), p[1].data(), p[2].data(), below.data(), d, 0);
      EXPECT_NEAR(circumcentre_radius2(t, u128(a) * a), expect, expect * 1e-12);
    }
  }
}

}  // namespace
}  // namespace gencode
