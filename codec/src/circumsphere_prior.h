// The signed-circumsphere prior for cells of any dimension k >= 2 (tetrahedra and beyond; the
// triangle case has a faster equivalent in circumcentre_prior.h): the Delaunay criterion of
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
#include <cstdint>
#include <vector>

#include "wide_int.h"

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
};

inline bool circumsphere_less(const CircumsphereKey& x, const CircumsphereKey& y) {
  if (x.same_side != y.same_side) return x.same_side < y.same_side;
  if (x.degenerate != y.degenerate) return x.degenerate < y.degenerate;
  if (!x.degenerate) {
    if (x.h_sign != y.h_sign) return x.h_sign < y.h_sign;
    if (x.h_sign != 0) {
      // |h_x| vs |h_y|: pn_x^2 qn_y vs pn_y^2 qn_x.
      const int c = compare(mul_wide(mul_wide(x.pn, x.pn), y.qn), mul_wide(mul_wide(y.pn, y.pn), x.qn));
      if (c != 0) return x.h_sign > 0 ? c < 0 : c > 0;
    }
  }
  return x.vertex < y.vertex;
}

// The face tau's part of the keys, computed once per near list.
class CircumsphereFace {
 public:
  // tau: k points; c: the existing apex. d coordinates each.
  void set(const uint32_t* const* tau, uint32_t k, const uint32_t* c, uint32_t d) {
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
  }

  CircumsphereKey key(const uint32_t* w, uint32_t vertex) {
    std::vector<int64_t>& v = v_;
    v.resize(d_);
    for (uint32_t a = 0; a < d_; ++a) v[a] = int64_t(w[a]) - int64_t(t0_[a]);
    s_.resize(m_);
    for (uint32_t i = 0; i < m_; ++i) s_[i] = WideInt::from_i128(dot(&u_[i * d_], v.data()));
    const WideInt vv = WideInt::from_i128(dot(v.data(), v.data()));
    const WideInt vt = WideInt::from_i128(dot(v.data(), t_.data()));
    CircumsphereKey key;
    key.vertex = vertex;
    key.pn = bordered(b_, vv);
    key.qn = bordered(s_, vv);
    key.same_side = bordered(r_, vt).sign() >= 0 ? 1 : 0;
    key.degenerate = key.qn.is_zero();
    key.h_sign = int8_t(key.pn.sign());
    return key;
  }

 private:
  static __int128 dot(const int64_t* x, const int64_t* y, uint32_t d) {
    __int128 s = 0;
    for (uint32_t a = 0; a < d; ++a) s += __int128(x[a]) * y[a];
    return s;
  }
  __int128 dot(const int64_t* x, const int64_t* y) const { return dot(x, y, d_); }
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
  const uint32_t* t0_ = nullptr;
  std::vector<int64_t> u_, t_, v_;
  std::vector<WideInt> gram_, b_, r_, s_, work_;
};

}  // namespace gencode
