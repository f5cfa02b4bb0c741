// The signed-circumradius prior for triangles: the Delaunay criterion of greedy surface
// reconstruction (Lewiner et al., GEncode, section 5, "Delaunay constraint"; ball pivoting),
// made exact and one-sided. For the front edge tau = (a, b) and a candidate apex w, h(w) is the
// signed offset, towards w, of the circumcentre of (a, b, w) from the midpoint of ab: the apex
// of the empty-circle triangle on w's side has the smallest h. Candidates on the side of the
// edge's existing triangle come after all others. Exact integer arithmetic:
//   u = b - a, v = w - a, uu = u.u, vv = v.v, uv = u.v, D = uu vv - uv^2 (4 x area^2),
//   h = |u| (vv - uv) / (2 sqrt(D)), so sign(h) = sign(vv - uv) and h^2 ~ (vv - uv)^2 / D;
//   the side of w against the existing apex c: sign((w-a).(c-a) uu - (w-a).u (c-a).u).
// Valid when 2 * bits + log2(d) <= 62: every dot product then stays below 2^62, D and
// (vv - uv)^2 below 2^126, and their cross products are compared in 256 bits.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "exact/int128.h"

namespace gencode {

// The key of one candidate, compared by circumcentre_less.
struct CircumcentreKey {
  uint32_t vertex;
  int8_t same_side;   // 1 when w is on the existing triangle's side of ab (or on its line)
  int8_t degenerate;  // 1 when a, b, w are collinear: h is infinite
  int8_t h_sign;      // sign of h
  u128 num, den;      // h^2 = uu * num / (4 den): num = (vv - uv)^2, den = D
  int64_t e;          // vv - uv
  double approx;      // circumcentre_approx(num, den): a filter for the exact comparison
};

// num / den in binary64: the two conversions (u128_to_double) and the division round, so the
// value is within a factor (1 + 2^-53)^5 < 1 + 2^-50 of the exact ratio (no overflow or
// underflow: both are integers below 2^126, den >= 1).
inline double circumcentre_approx(u128 num, u128 den) { return den ? u128_to_double(num) / u128_to_double(den) : 0.0; }

// num_x / den_x against num_y / den_y, exactly: -1, 0 or 1. The binary64 approximations decide
// when they differ by more than their error can explain (a relative gap of 2^-40, far above
// 2 * 2^-50 plus the rounding of the product); only near-ties take the 256-bit products.
inline int compare_ratios(const CircumcentreKey& x, const CircumcentreKey& y) {
  constexpr double kShrink = 1.0 - 1.0 / double(uint64_t(1) << 40);
  if (x.approx < y.approx * kShrink) return -1;
  if (y.approx < x.approx * kShrink) return 1;
  return compare_u256(mul_u128(x.num, y.den), mul_u128(y.num, x.den));
}

// Smaller keys are more likely apexes: other side first, then increasing h (negative h, a
// circumcentre behind the edge, first), degenerate triangles last; equal keys by vertex index.
// (The side, degeneracy and sign of h combine into one group number, compared at once:
// side 0 before 1, then h < 0, h = 0, h > 0, degenerate.)
inline bool circumcentre_less(const CircumcentreKey& x, const CircumcentreKey& y) {
  const int gx = 4 * x.same_side + (x.degenerate ? 3 : x.h_sign + 1);
  const int gy = 4 * y.same_side + (y.degenerate ? 3 : y.h_sign + 1);
  if (gx != gy) return gx < gy;
  if ((gx & 1) == 0) {  // h != 0, not degenerate: |h_x| vs |h_y|, num_x * den_y vs num_y * den_x
    const int c = compare_ratios(x, y);
    if (c != 0) return x.h_sign > 0 ? c < 0 : c > 0;
  }
  return x.vertex < y.vertex;
}

// The signed height of the circumcentre of (a, b, w) over ab's midpoint, in binary64, as the tie
// context defines it for every cell size: h = 0.5 P / sqrt(Q det G) with, for a triangle,
// P = uu e, Q = D, det G = uu (each converted by binary64_of; the operations in this order).
inline double circumcentre_height(const CircumcentreKey& k, u128 uu) {
  const u128 p = uu * u128(k.e < 0 ? uint64_t(0) - uint64_t(k.e) : uint64_t(k.e));  // < 2^125
  const double pd = binary64_of(p);
  return 0.5 * (k.e < 0 ? -pd : pd) / std::sqrt(binary64_of(k.den) * binary64_of(uu));
}

// The squared circumradius of the triangle (a, b, w) of key k (not degenerate), uu = |b - a|^2,
// for the Delaunay prior's search bound: R^2 = uu (D + e^2) / (4 D), in binary64 within a factor 1 + 2^-48
// (four conversions of two roundings at most, one sum, one product, one division).
inline double circumcentre_radius2(const CircumcentreKey& k, u128 uu) {
  const double den = u128_to_double(k.den);
  return 0.25 * u128_to_double(uu) * ((den + u128_to_double(k.num)) / den);
}

// The part of the keys that depends on the face alone (u = b - a, t = c - a, uu = u.u, tu =
// t.u), computed once for a face's whole near list. a, b, c: grid points of d coordinates; c is
// the existing apex across ab. Under the validity bound every dot product is below 2^62 in
// magnitude (64-bit), and the side's products below 2^124 (128-bit).
class CircumcentreFace {
 public:
  // narrow64: the grid satisfies 2 bits + bit_length(d) <= 30 (14-bit grids in 3D), so that every
  // dot product is below 2^30 in magnitude and the side's and D's products fit in int64: the
  // key then takes 64-bit products and signed conversions (the same values).
  void set(const uint32_t* a, const uint32_t* b, const uint32_t* c, uint32_t d, bool narrow64 = false) {
    a_ = a;
    d_ = d;
    narrow64_ = narrow64;
    uu_ = tu_ = 0;
    for (uint32_t i = 0; i < d; ++i) {
      u_[i] = int64_t(b[i]) - int64_t(a[i]);
      t_[i] = int64_t(c[i]) - int64_t(a[i]);
      uu_ += u_[i] * u_[i];
      tu_ += t_[i] * u_[i];
    }
  }

  // The candidate's dot products with v = w - a: v.v, u.v, t.v.
  struct Dots {
    int64_t vv, uv, tv;
  };
  Dots dots(const uint32_t* w) const {
    Dots p{0, 0, 0};
    for (uint32_t i = 0; i < d_; ++i) {
      const int64_t v = int64_t(w[i]) - int64_t(a_[i]);
      p.vv += v * v;
      p.uv += u_[i] * v;
      p.tv += t_[i] * v;
    }
    return p;
  }
  // Side: sign(v.t uu - v.u t.u) > 0 when w is on c's side; 0 (on the line ab) counts as c's side.
  int8_t same_side(const Dots& p) const {
    if (narrow64_) return p.tv * uu_ - p.uv * tu_ >= 0 ? 1 : 0;
    return i128(p.tv) * uu_ - i128(p.uv) * tu_ >= 0 ? 1 : 0;
  }

  CircumcentreKey key(const uint32_t* w, uint32_t vertex) const { return key(dots(w), vertex); }
  CircumcentreKey key(const Dots& p, uint32_t vertex) const { return key(p, vertex, same_side(p)); }
  // The same with the side already known (side == same_side(p)).
  CircumcentreKey key(const Dots& p, uint32_t vertex, int8_t side) const {
    CircumcentreKey k;
    k.vertex = vertex;
    k.same_side = side;
    const int64_t e = p.vv - p.uv;  // |e| < 2^63
    k.h_sign = int8_t((e > 0) - (e < 0));
    k.e = e;
    if (narrow64_) {  // |e| < 2^31, D < 2^60: signed 64-bit throughout
      const int64_t D = uu_ * p.vv - p.uv * p.uv, num = e * e;
      k.degenerate = D == 0;
      k.num = u128(num);
      k.den = u128(D);
      k.approx = D ? double(num) / double(D) : 0.0;  // two roundings and a division: within 1 + 2^-51
      return k;
    }
    // D = uu vv - uv^2 >= 0 (Cauchy-Schwarz); every term < 2^124 under the validity bound.
    const u128 muv = u128(p.uv < 0 ? -p.uv : p.uv);
    const u128 D = u128(uu_) * u128(p.vv) - muv * muv;
    k.degenerate = D == 0;
    const uint64_t me = e < 0 ? uint64_t(0) - uint64_t(e) : uint64_t(e);
    k.num = u128(me) * me;
    k.den = D;
    k.approx = circumcentre_approx(k.num, k.den);
    return k;
  }

 private:
  static constexpr uint32_t kMaxD = 16;  // the format's largest dimension
  const uint32_t* a_ = nullptr;
  uint32_t d_ = 0;
  bool narrow64_ = false;
  int64_t u_[kMaxD], t_[kMaxD], uu_ = 0, tu_ = 0;
};

// candidates[0, count) (count <= kMax: vertex indices, points at coords + d * index) sorted by
// circumcentre_less: an insertion sort of their places, so that the 64-byte keys stay where
// they were computed. (circumcentre_less is a strict total order: vertex indices break every
// tie, so any correct sort gives this order.)
template <uint32_t kMax>
void circumcentre_sort(const CircumcentreFace& face, const uint32_t* coords, uint32_t d, uint32_t* candidates,
                       uint32_t count) {
  CircumcentreKey keys[kMax];
  uint8_t order[kMax];
  for (uint32_t i = 0; i < count; ++i) {
    keys[i] = face.key(coords + size_t(candidates[i]) * d, candidates[i]);
    uint32_t j = i;
    for (; j > 0 && circumcentre_less(keys[i], keys[order[j - 1]]); --j) order[j] = order[j - 1];
    order[j] = uint8_t(i);
  }
  for (uint32_t i = 0; i < count; ++i) candidates[i] = keys[order[i]].vertex;
}

// The element at `place` (< count) of circumcentre_sort's order, without sorting: every
// candidate beyond ab (same_side 0) comes before every one on the existing triangle's side, so
// the place-th is the place-th of its side alone, and only that side's keys are computed (the
// side needs two of the three dot products). Then a selection sort stopped at the place: most
// apexes are first in the list, and cost count - 1 comparisons.
template <uint32_t kMax>
uint32_t circumcentre_select(const CircumcentreFace& face, const uint32_t* coords, uint32_t d,
                             const uint32_t* candidates, uint32_t count, uint32_t place) {
  CircumcentreFace::Dots dots[kMax];
  int8_t side[kMax];
  uint32_t beyond = 0;
  for (uint32_t i = 0; i < count; ++i) {
    dots[i] = face.dots(coords + size_t(candidates[i]) * d);
    side[i] = face.same_side(dots[i]);
    beyond += side[i] == 0;
  }
  const int8_t wanted = place < beyond ? 0 : 1;
  if (wanted) place -= beyond;
  CircumcentreKey keys[kMax];
  uint32_t m = 0;
  for (uint32_t i = 0; i < count; ++i)
    if (side[i] == wanted) keys[m++] = face.key(dots[i], candidates[i]);
  uint8_t order[kMax];
  for (uint32_t i = 0; i < m; ++i) order[i] = uint8_t(i);
  for (uint32_t j = 0; j <= place; ++j) {
    uint32_t best = j;
    for (uint32_t i = j + 1; i < m; ++i)
      if (circumcentre_less(keys[order[i]], keys[order[best]])) best = i;
    std::swap(order[j], order[best]);
  }
  return keys[order[place]].vertex;
}

// One key alone (tests): the face's part and the candidate's.
inline CircumcentreKey circumcentre_key(const uint32_t* a, const uint32_t* b, const uint32_t* w, const uint32_t* c,
                                        uint32_t d, uint32_t vertex) {
  CircumcentreFace face;
  face.set(a, b, c, d);
  return face.key(w, vertex);
}

}  // namespace gencode
