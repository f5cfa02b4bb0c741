// The signed-circumsphere prior for cells of any dimension k >= 2 (tetrahedra and beyond; the
// triangle case has a faster equivalent in circumcentre_key.h): the Delaunay criterion of
// Lewiner et al., GEncode, section 5, generalised with Cayley-Menger/Gram algebra and kept exact.
//
// For the front face tau (k vertices t0..t_{k-1}, edge vectors u_i = t_i - t0, Gram matrix G,
// b_i = |u_i|^2) and an apex w (v = w - t0, s_i = u_i . v), the circumcentre of tau + w lies at
// the signed height h over tau's own circumcentre, towards w, with
//   h = P / (2 sqrt(Q)),  P = det [[G, b], [s^T, v.v]] / det G  (the power of w against tau's
//   circumsphere), Q = det [[G, s], [s^T, v.v]] / det G  (w's squared distance to tau's span).
// So sign(h) = sign(Pn) with Pn = det [[G, b], [s^T, v.v]], and h^2 ~ Pn^2 / Qn, Qn = det
// [[G, s], [s^T, v.v]], up to factors common to all candidates of the face. The side of w
// against the face's existing apex c (t = c - t0, r_i = u_i . t) is the sign of
// det [[G, r], [s^T, v.t]] (the product of their components normal to tau's span).
// Determinants are computed by fraction-free Bareiss elimination on WideInts: exact.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "exact/circumcentre_key.h"
#include "exact/wide_int.h"

namespace gencode {

// det of an n x n matrix (row-major, destroyed), exactly; n <= 17.
inline WideInt exact_determinant(WideInt* m, uint32_t n) {
  int sign = 1;
  WideInt previous(1);
  for (uint32_t p = 0; p < n; ++p) {
    if (m[p * n + p].is_zero()) {
      uint32_t r = p + 1;
      while (r < n && m[r * n + p].is_zero()) ++r;
      if (r == n) return WideInt(0);
      for (uint32_t j = 0; j < n; ++j) std::swap(m[p * n + j], m[r * n + j]);
      sign = -sign;
    }
    for (uint32_t i = p + 1; i < n; ++i)
      for (uint32_t j = p + 1; j < n; ++j) {
        const auto num = mul_wide(m[i * n + j], m[p * n + p]) - mul_wide(m[i * n + p], m[p * n + j]);
        m[i * n + j] = WideInt::resized(div_exact(num, previous));
      }
    previous = m[p * n + p];
  }
  return sign > 0 ? m[(n - 1) * n + (n - 1)] : -m[(n - 1) * n + (n - 1)];
}

struct CircumsphereKey {
  uint32_t vertex;
  int8_t same_side, degenerate, h_sign;
  WideInt pn, qn;  // h^2 ~ pn^2 / qn
  // pn^2 / qn in binary64 (within a factor 1 + 2^-49), or NaN when out of its range: a filter
  // for the exact comparison, as CircumcentreKey::approx.
  double approx = NAN;
};

// |x| in binary64 times 2^-shift from its leading 64 bits: a truncation (below 2^-63 relative)
// and one rounding; infinity or 0 beyond binary64's range.
template <uint32_t L>
double wide_to_double(const BasicWideInt<L>& x, int32_t shift = 0) {
  const uint32_t length = x.bit_length();
  if (length == 0) return 0.0;
  const uint32_t low = length > 64 ? length - 64 : 0;
  uint64_t top = x.limb(low / 64) >> (low % 64);
  if (low % 64 != 0) top |= x.limb(low / 64 + 1) << (64 - low % 64);
  return std::ldexp(double(top), int32_t(low) - shift);
}

inline double circumsphere_approx(const WideInt& pn, const WideInt& qn) {
  const double p = wide_to_double(pn), q = wide_to_double(qn);
  const double r = p * p / q;
  return r > 0x1p-1000 && r < 0x1p1000 ? r : NAN;
}

inline bool circumsphere_less(const CircumsphereKey& x, const CircumsphereKey& y) {
  if (x.same_side != y.same_side) return x.same_side < y.same_side;
  if (x.degenerate != y.degenerate) return x.degenerate < y.degenerate;
  if (!x.degenerate) {
    if (x.h_sign != y.h_sign) return x.h_sign < y.h_sign;
    if (x.h_sign != 0) {
      // |h_x| vs |h_y|: pn_x^2 qn_y vs pn_y^2 qn_x; binary64 decides clear gaps (relative
      // 2^-40, far above the approximations' 2 * 2^-49), exact products the rest.
      constexpr double kShrink = 1.0 - 0x1p-40;
      int c;
      if (x.approx < y.approx * kShrink) c = -1;  // false for NaN
      else if (y.approx < x.approx * kShrink) c = 1;
      else c = compare(mul_wide(mul_wide(x.pn, x.pn), y.qn), mul_wide(mul_wide(y.pn, y.pn), x.qn));
      if (c != 0) return x.h_sign > 0 ? c < 0 : c > 0;
    }
  }
  return x.vertex < y.vertex;
}

// The face tau's part of the keys, computed once per near list.
class CircumsphereFace {
 public:
  // tau: k points; c: the existing apex. d coordinates each.
  // coordinate_bits: every point is below 2^coordinate_bits per axis (it decides whether the
  // 128-bit path is exact).
  void set(const uint32_t* const* tau, uint32_t k, const uint32_t* c, uint32_t d, uint32_t coordinate_bits = 30) {
    span_bits_ = coordinate_bits;
    k_ = k;
    d_ = d;
    m_ = k - 1;
    t0_ = tau[0];
    u_.assign(size_t(m_) * d, 0);
    for (uint32_t i = 0; i < m_; ++i)
      for (uint32_t a = 0; a < d; ++a) u_[i * d + a] = int64_t(tau[i + 1][a]) - int64_t(tau[0][a]);
    gram_.assign(size_t(m_) * m_, WideInt(0));
    b_.assign(m_, WideInt(0));
    for (uint32_t i = 0; i < m_; ++i)
      for (uint32_t j = 0; j < m_; ++j) gram_[i * m_ + j] = WideInt::from_i128(dot(&u_[i * d], &u_[j * d]));
    for (uint32_t i = 0; i < m_; ++i) b_[i] = gram_[i * m_ + i];
    t_.resize(d);
    for (uint32_t a = 0; a < d; ++a) t_[a] = int64_t(c[a]) - int64_t(t0_[a]);
    r_.resize(m_);
    for (uint32_t i = 0; i < m_; ++i) r_[i] = WideInt::from_i128(dot(&u_[i * d], t_.data()));
    radius_ready_ = false;
    adjugate_ = m_ <= kMaxAdjugate;
    if (adjugate_) prepare_adjugate();
  }

  // The squared circumradius of tau + w for the key of w (not degenerate), for the Delaunay prior's search
  // bound, as circumcentre_radius2 for triangles. R^2 = rho^2 + h^2 with rho^2 = T / (4 det G),
  // T = -det [[G, b], [b^T, 0]] (tau's own circumradius) and h^2 = Pn^2 / (4 Qn det G), so
  // R^2 = (T Qn + Pn^2) / (4 Qn det G), exact integers; the quotient is taken in binary64 from
  // their leading 64 bits: within a factor 1 + 2^-50 (a truncation below 2^-63 and a rounding
  // per operand, one division). Infinity when it is beyond binary64's range.
  double radius2(const CircumsphereKey& key) {
    WideInt2 num, den;
    if (!radius2_fraction(key, num, den)) return HUGE_VAL;
    const int32_t shift = int32_t(std::max(num.bit_length(), den.bit_length())) - 900;
    return 0.25 * (wide_to_double(num, std::max(shift, 0)) / wide_to_double(den, std::max(shift, 0)));
  }

  // The same R^2 exactly: R^2 = num / (4 den) with num = T Qn + Pn^2 >= 0 and den = Qn det G > 0;
  // false (num, den unspecified) when the cell is degenerate (den <= 0). Every value is below
  // 2^2277: it fits WideInt2.
  bool radius2_fraction(const CircumsphereKey& key, WideInt2& num, WideInt2& den) {
    radius2_prepare();
    num = mul_wide(tau_radius_, key.qn) + mul_wide(key.pn, key.pn);
    den = mul_wide(key.qn, det_gram_);
    return den.sign() > 0 && num.sign() >= 0;
  }

  // The signed height h = 0.5 Pn / sqrt(Qn det G) in binary64 (the tie context's definition:
  // each integer by wide_to_double, the operations in this order), for a key that is beyond
  // tau and not degenerate.
  double height(const CircumsphereKey& key) {
    radius2_prepare();
    const double p = wide_to_double(key.pn);
    return 0.5 * (key.pn.sign() < 0 ? -p : p) / std::sqrt(wide_to_double(key.qn) * wide_to_double(det_gram_));
  }

 private:
  void radius2_prepare() {
    if (!radius_ready_) {
      radius_ready_ = true;
      if (adjugate_) {
        tau_radius_ = WideInt(0);  // b^T adj(G) b
        for (uint32_t i = 0; i < m_; ++i) tau_radius_ += b_[i] * adj_b_[i];
      } else {
        work_.assign(gram_.begin(), gram_.end());
        det_gram_ = exact_determinant(work_.data(), m_);
        s_ = b_;  // det [[G, b], [b^T, 0]]: the bordered form with s = b and corner 0
        tau_radius_ = -bordered(b_, WideInt(0));
      }
    }
  }

 public:
  CircumsphereKey key(const uint32_t* w, uint32_t vertex) {
    CircumsphereKey key;
    key_unless_same_side(w, vertex, key, false);
    return key;
  }

  // The key of w, or (stop_if_same_side) only its same_side = 1 when w is on c's side: the
  // Delaunay search needs no more of those.
  void key_unless_same_side(const uint32_t* w, uint32_t vertex, CircumsphereKey& key, bool stop_if_same_side) {
    key.vertex = vertex;
    int64_t v[kMaxKeyDimension];
    for (uint32_t a = 0; a < d_; ++a) v[a] = int64_t(w[a]) - int64_t(t0_[a]);
    if (narrow_) {
      // The same values in 128 bits (narrow_: every term provably fits).
      i128 s[kMaxAdjugate];
      for (uint32_t i = 0; i < m_; ++i) s[i] = dot(&u_[i * d_], v);
      const i128 vv = dot(v, v), vt = dot(v, t_.data());
      i128 side = vt * det128_;
      for (uint32_t i = 0; i < m_; ++i) side -= s[i] * adj_r128_[i];
      key.same_side = side >= 0 ? 1 : 0;
      if (key.same_side && stop_if_same_side) return;
      i128 pn = vv * det128_, qn = pn;
      for (uint32_t i = 0; i < m_; ++i) {
        pn -= s[i] * adj_b128_[i];
        i128 row = 0;
        for (uint32_t j = 0; j < m_; ++j) row += adj128_[i * m_ + j] * s[j];
        qn -= s[i] * row;
      }
      key.pn = WideInt::from_i128(pn);
      key.qn = WideInt::from_i128(qn);
      key.degenerate = qn == 0;
      key.h_sign = int8_t((pn > 0) - (pn < 0));
      // The filter's approximation (any within 2^-49 will do): two-halves conversions.
      const double pd = u128_to_double(pn < 0 ? 0 - (unsigned __int128)pn : (unsigned __int128)pn);
      const double r = qn > 0 ? pd * pd / u128_to_double((unsigned __int128)qn) : 0.0;
      key.approx = r > 0x1p-1000 && r < 0x1p1000 ? r : NAN;
      return;
    }
    s_.resize(m_);
    for (uint32_t i = 0; i < m_; ++i) s_[i] = WideInt::from_i128(dot(&u_[i * d_], v));
    const WideInt vv = WideInt::from_i128(dot(v, v));
    const WideInt vt = WideInt::from_i128(dot(v, t_.data()));
    key.same_side = (adjugate_ ? bordered_by_adjugate(adj_r_, vt) : bordered(r_, vt)).sign() >= 0 ? 1 : 0;
    if (key.same_side && stop_if_same_side) return;
    if (adjugate_) {
      key.pn = bordered_by_adjugate(adj_b_, vv);
      // s^T adj(G) s: the quadratic form, adj(G) symmetric.
      for (uint32_t i = 0; i < m_; ++i) {
        WideInt row(0);
        for (uint32_t j = 0; j < m_; ++j) row += adj_[i * m_ + j] * s_[j];
        adj_s_[i] = row;
      }
      key.qn = bordered_by_adjugate(adj_s_, vv);
    } else {
      key.pn = bordered(b_, vv);
      key.qn = bordered(s_, vv);
    }
    key.degenerate = key.qn.is_zero();
    key.h_sign = int8_t(key.pn.sign());
    key.approx = key.degenerate ? NAN : circumsphere_approx(key.pn, key.qn);
  }

 private:
  static constexpr uint32_t kMaxKeyDimension = 16;  // the codec's largest ambient dimension
  static __int128 dot(const int64_t* x, const int64_t* y, uint32_t d) {
    __int128 s = 0;
    for (uint32_t a = 0; a < d; ++a) s += __int128(x[a]) * y[a];
    return s;
  }
  __int128 dot(const int64_t* x, const int64_t* y) const { return dot(x, y, d_); }
  // Small faces (m <= kMaxAdjugate) take the bordered determinants from the adjugate of G,
  // det [[G, x], [s^T, z]] = z det G - s^T adj(G) x (the cofactor expansion along the last row
  // and column; it holds for singular G too): per face the m^2 cofactors, per candidate a few
  // dot products instead of three (m + 1) x (m + 1) eliminations. The same exact values.
  static constexpr uint32_t kMaxAdjugate = 6;
  void prepare_adjugate() {
    adj_.assign(size_t(m_) * m_, WideInt(0));
    if (m_ == 1) {
      adj_[0] = WideInt(1);
    } else {
      const uint32_t n = m_ - 1;
      for (uint32_t i = 0; i < m_; ++i)
        for (uint32_t j = 0; j < m_; ++j) {
          // adj(G)_ij = (-1)^(i+j) det(G without row j and column i).
          work_.assign(size_t(n) * n, WideInt(0));
          for (uint32_t r = 0, o = 0; r < m_; ++r) {
            if (r == j) continue;
            for (uint32_t c = 0; c < m_; ++c)
              if (c != i) work_[o++] = gram_[r * m_ + c];
          }
          const WideInt minor = exact_determinant(work_.data(), n);
          adj_[i * m_ + j] = (i + j) & 1 ? -minor : minor;
        }
    }
    det_gram_ = WideInt(0);
    for (uint32_t j = 0; j < m_; ++j) det_gram_ += gram_[j] * adj_[j * m_];
    adj_b_.assign(m_, WideInt(0));
    adj_r_.assign(m_, WideInt(0));
    adj_s_.assign(m_, WideInt(0));
    for (uint32_t i = 0; i < m_; ++i)
      for (uint32_t j = 0; j < m_; ++j) {
        adj_b_[i] += adj_[i * m_ + j] * b_[j];
        adj_r_[i] += adj_[i * m_ + j] * r_[j];
      }
    // 128 bits suffice when every product and sum does: with |s_i|, |v.v|, |v.t| < 2^e (every
    // coordinate difference is below 2^span), a the bit length of adj(G)'s entries and ab that
    // of det G, adj(G) b and adj(G) r, every term is below 2^(2e + a) or 2^(e + ab), and each sum
    // has at most m^2 + m + 1 <= 43 of them.
    uint32_t a = 0;
    for (const WideInt& x : adj_) a = std::max(a, x.bit_length());
    uint32_t ab = det_gram_.bit_length();
    for (uint32_t i = 0; i < m_; ++i) ab = std::max({ab, adj_b_[i].bit_length(), adj_r_[i].bit_length()});
    const uint32_t e = 2 * span_bits_ + 5;  // |s_i|, v.v, v.t < d * 2^(2 span) <= 2^(2 span + 4)
    const uint32_t terms = 6;               // log2 of m^2 + m + 1 <= 43 terms, rounded up
    // s^T adj s: 2e + a; v.v det G, v.t det G, s . adj b, s . adj r: e + ab.
    narrow_ = 2 * e + a + terms <= 126 && e + ab + terms <= 126;
    if (!narrow_) return;
    for (uint32_t i = 0; i < m_ * m_; ++i) adj128_[i] = to_i128(adj_[i]);
    for (uint32_t i = 0; i < m_; ++i) adj_b128_[i] = to_i128(adj_b_[i]), adj_r128_[i] = to_i128(adj_r_[i]);
    det128_ = to_i128(det_gram_);
  }
  static i128 to_i128(const WideInt& x) {
    const i128 magnitude = i128((unsigned __int128)x.limb(0) | ((unsigned __int128)x.limb(1) << 64));
    return x.sign() < 0 ? -magnitude : magnitude;
  }
  // z det G - s . column, column = adj(G) x.
  WideInt bordered_by_adjugate(const std::vector<WideInt>& column, const WideInt& corner) const {
    WideInt sum = corner * det_gram_;
    for (uint32_t i = 0; i < m_; ++i) sum -= s_[i] * column[i];
    return sum;
  }
  // det [[G, column], [s^T, corner]].
  WideInt bordered(const std::vector<WideInt>& column, const WideInt& corner) {
    const uint32_t n = m_ + 1;
    work_.assign(size_t(n) * n, WideInt(0));
    for (uint32_t i = 0; i < m_; ++i) {
      for (uint32_t j = 0; j < m_; ++j) work_[i * n + j] = gram_[i * m_ + j];
      work_[i * n + m_] = column[i];
      work_[m_ * n + i] = s_[i];
    }
    work_[m_ * n + m_] = corner;
    return exact_determinant(work_.data(), n);
  }
  uint32_t k_ = 0, d_ = 0, m_ = 0;
  bool radius_ready_ = false, adjugate_ = false, narrow_ = false;
  uint32_t span_bits_ = 0;  // bit length of the largest |coordinate difference| a candidate can have
  i128 adj128_[kMaxAdjugate * kMaxAdjugate], adj_b128_[kMaxAdjugate], adj_r128_[kMaxAdjugate], det128_ = 0;
  std::vector<WideInt> adj_, adj_b_, adj_r_, adj_s_;
  WideInt det_gram_, tau_radius_;
  const uint32_t* t0_ = nullptr;
  std::vector<int64_t> u_, t_;
  std::vector<WideInt> gram_, b_, r_, s_, work_;
};

}  // namespace gencode
