// Apex ranges (Lewiner et al., GEncode, section 4: "the geometric range"): how an apex outside
// the near list is named, by the range (a shell of G around the face, or of the cell's
// circumradius) that holds it and its rank there in (G, index) order; and, the same way, method
// 1's seed vertices by their rank in distance. Range r of a face holds the values v with
// floor(L16(v) / s) = range_base + r (range_arithmetic.h), range 0 everything below too.
//
// Header-only: the decoder walks a range for every apex outside the near list.
#pragma once

#include <cmath>
#include <cstdint>

#include "connectivity/constants.h"
#include "connectivity/front.h"
#include "connectivity/header.h"
#include "connectivity/range_arithmetic.h"
#include "connectivity/symbols.h"
#include "exact/circumcentre_key.h"
#include "exact/circumsphere_key.h"
#include "gencode.h"

namespace gencode {

namespace connectivity {

class ApexRanges {
 public:
  ApexRanges(Front& front, const ConnectivityOptions& options)
      : front_(front), coords_(front.coords()), d_(front.dimension()), k_(front.k()), bits_(front.bits()) {
    step_ = range_step_of(options);
    range_zero_ = (kOctave + step_ - 1) / step_;
    circumradius_ranges_ = options.range_kind == RangeKind::Circumradius;
  }

  // Range 0's bound: the least G outside it (the near list's ball).
  u128 ball_bound(uint32_t face) const { return threshold_ceil((range_base(face) + 1) * step_); }

  // Range 0 is the whole ball around tau out to twice its normalisation (where good meshes put
  // their apexes, and the prior ranks them); ranges 1, 2, ... are the shells beyond, 2^-m
  // octaves of G wide. Nearby apexes thus cost no range information at all.
  int64_t range_index(uint32_t face, u128 g) const {
    const int64_t r = quantised_log(g) - range_base(face);
    return r > 0 ? r : 0;
  }

  // The range of apex w for face: of G (distance ranges), or of X = 4 k^2 R^2 (circumradius
  // ranges); kRawApex when the cell tau * w is degenerate (no circumradius) or the index is
  // beyond what a range symbol can name: such an apex is coded raw.
  int64_t range_of(uint32_t face, uint32_t w) {
    if (!circumradius_ranges_) {
      const int64_t r = range_index(face, front_.g(face, w));
      return r <= kMaxRangeDelta ? r : kRawApex;
    }
    radius_setup(face);
    if (!radius_of(w, radius_)) return kRawApex;
    const int64_t r = floor_div(radius_log16(radius_), step_) - range_base(face);
    return r <= 0 ? 0 : r <= kMaxRangeDelta ? r : kRawApex;
  }

  // The candidate of range r and rank `rank` (valid vertices in the range by (G, index)), or
  // UINT32_MAX when the range holds fewer.
  uint32_t ranked_candidate(uint32_t face, int64_t r, uint32_t rank) {
    return nth_of([&](auto&& visit) { visit_range(face, r, visit); }, rank);
  }
  // The rank of apex in its range r, or kMaxRank when it is kMaxRank or more (or when r names
  // no range: kRawApex).
  uint32_t rank_of(uint32_t face, int64_t r, uint32_t apex) {
    if (r < 0 || r > kMaxRangeDelta) return kMaxRank;
    return rank_in([&](auto&& visit) { visit_range(face, r, visit); }, apex);
  }
  // Method 1's seeds: the rank of v among the vertices not in prefix (count of them) ordered by
  // (|count v - sum(prefix)|^2, index), or kMaxRank when it is kMaxRank or more; and the vertex
  // of a rank (UINT32_MAX when there is none). At most kMaxRank + count vertices are visited.
  uint32_t seed_rank(const uint32_t* prefix, uint32_t count, uint32_t v) {
    return rank_in([&](auto&& visit) { visit_by_distance(prefix, count, visit); }, v);
  }
  uint32_t seed_vertex(const uint32_t* prefix, uint32_t count, uint32_t rank) {
    return nth_of([&](auto&& visit) { visit_by_distance(prefix, count, visit); }, rank);
  }
  // Calls visit(v) for the candidates of range r in (G, v) order while it returns true.
  // Distance ranges: the valid vertices whose G lies in the range's shell. Circumradius ranges:
  // the valid vertices whose cell tau * v has X = 4 k^2 R^2 in the shell; since G <= X (v lies
  // on the circumsphere, whose centre is within R of tau's barycentre), they lie in the ball G <
  // ceil(the shell's upper bound), walked in (G, v) order for at most kMaxRank vertices (every
  // vertex counts, valid or not, in the shell or not: the bound on the decoder's work).
  template <class Visit>
  void visit_range(uint32_t face, int64_t r, Visit&& visit) {
    if (r < 0 || r > kMaxRangeDelta) return;
    const int64_t j = range_base(face) + r;
    const int64_t v_lo = j * step_, v_hi = (j + 1) * step_;
    const u128 hi = threshold_ceil(v_hi);
    int64_t centre[kMaxDimension];
    front_.face_centre(face, centre);
    if (!circumradius_ranges_) {
      const u128 lo = r == 0 ? 0 : threshold_ceil(v_lo);
      if (lo >= hi) return;
      front_.query().nearest_first(centre, int64_t(k_), lo, hi,
                                   [&](u128, uint32_t v) { return front_.excluded(face, v) ? true : visit(v); });
      return;
    }
    radius_setup(face);
    uint32_t visits = 0;
    front_.query().nearest_first(centre, int64_t(k_), 0, hi, [&](u128, uint32_t v) {
      if (visits++ == kMaxRank) return false;
      if (front_.excluded(face, v) || !radius_of(v, radius_)) return true;
      if ((r > 0 && radius_compare(radius_, v_lo) < 0) || radius_compare(radius_, v_hi) >= 0) return true;
      return visit(v);
    });
  }

  // floor(L16(x) / s) for an integer x (L16(0) = -2^16).
  int64_t quantised_log(u128 x) const { return floor_div(log_index(x, 16), step_); }
  // The range index's origin: range r holds the values with quantised_log = range_base + r
  // (range 0 also all below): floor(L16(N) / s) + ceil(2^16 / s), about an octave above N.
  int64_t range_base(uint32_t face) const { return quantised_log(front_.norm(face)) + range_zero_; }

 private:
  template <class Visit>
  void visit_by_distance(const uint32_t* prefix, uint32_t count, Visit&& visit) {
    int64_t centre[kMaxDimension];
    for (uint32_t a = 0; a < d_; ++a) {
      int64_t sum = 0;
      for (uint32_t i = 0; i < count; ++i) sum += coords_[size_t(prefix[i]) * d_ + a];
      centre[a] = sum;
    }
    front_.query().nearest_first(centre, int64_t(count), 0, ~u128(0), [&](u128, uint32_t w) {
      return std::find(prefix, prefix + count, w) != prefix + count ? true : visit(w);
    });
  }

  // Circumradius ranges. X(tau, w) = 4 k^2 R^2 of the cell tau * w, exact as a fraction: k = 1,
  // X = G (R is half the edge); triangles on narrow grids, X = 4 uu (D + e^2) / D from the
  // circumcentre key; otherwise X = k^2 (T Qn + Pn^2) / (Qn det G) from the circumsphere key.
  // A binary64 approximation (within a relative 2^-46) decides the comparisons with the shell
  // bounds unless it is within 2^-40 of one; exact fractions decide the rest.
  struct Radius {
    double approx;
    u128 g;               // k = 1
    CircumcentreKey tri;  // triangles on narrow grids
    CircumsphereKey sphere;
  };
  void radius_setup(uint32_t face) {
    radius_face_ = face;
    const uint32_t* tau = front_.sorted_vertices(face);
    radius_triangle_ = k_ == 2 && 2 * bits_ + bit_length(d_ - 1) <= 62;  // circumcentre_key's bound, any prior
    if (k_ == 1) {
      front_.face_centre(face, radius_centre_);
    } else if (radius_triangle_) {
      radius_uu_ = front_.squared_length(tau[0], tau[1]);
    } else {
      const uint32_t* points[kMaxCellSize];
      for (uint32_t i = 0; i < k_; ++i) points[i] = coords_ + size_t(tau[i]) * d_;
      radius_sphere_.set(points, k_, coords_ + size_t(front_.first_apex(radius_face_)) * d_, d_, bits_);
    }
  }
  // X for apex w of the face of the last radius_setup; false when the cell is degenerate.
  bool radius_of(uint32_t w, Radius& x) {
    const uint32_t* tau = front_.sorted_vertices(radius_face_);
    const uint32_t* p = coords_ + size_t(w) * d_;
    if (k_ == 1) {
      x.g = front_.scaled_distance(w, radius_centre_);
      x.approx = u128_to_double(x.g);
      return x.g != 0;
    }
    const double scale = 4.0 * double(k_) * double(k_);
    if (radius_triangle_) {
      x.tri = circumcentre_key(coords_ + size_t(tau[0]) * d_, coords_ + size_t(tau[1]) * d_, p,
                               coords_ + size_t(front_.first_apex(radius_face_)) * d_, d_, w);
      if (x.tri.degenerate) return false;
      x.approx = scale * circumcentre_radius2(x.tri, radius_uu_);
      return true;
    }
    radius_sphere_.key_unless_same_side(p, w, x.sphere, false);
    if (x.sphere.degenerate) return false;
    x.approx = scale * radius_sphere_.radius2(x.sphere);
    return x.approx != HUGE_VAL;  // HUGE_VAL: no valid fraction (a degenerate face; not expected)
  }
  // X = num / den exactly (den > 0); false when degenerate.
  bool radius_fraction(Radius& x, WideInt2& num, WideInt2& den) {
    if (k_ == 1) {
      num = WideInt2::from_u128(x.g);
      den = WideInt2(1);
      return true;
    }
    if (radius_triangle_) {
      num = (WideInt2::from_u128(x.tri.den) + WideInt2::from_u128(x.tri.num)) * WideInt2::from_u128(radius_uu_) *
            WideInt2(4);
      den = WideInt2::from_u128(x.tri.den);
      return true;
    }
    if (!radius_sphere_.radius2_fraction(x.sphere, num, den)) return false;
    num = num * WideInt2(uint64_t(k_) * k_);
    return true;
  }
  // sign(X - threshold(v)).
  int radius_compare(Radius& x, int64_t v) {
    const double t = std::ldexp(double(kOctave + (v & (kOctave - 1))), int((v >> 16) - 16));
    if (std::isfinite(x.approx) && std::isfinite(t)) {
      if (x.approx < t * (1.0 - 0x1p-40)) return -1;
      if (x.approx > t * (1.0 + 0x1p-40)) return 1;
    }
    WideInt2 num, den;
    if (!radius_fraction(x, num, den)) return 1;  // not reached: degenerate cells are skipped
    return compare_to_threshold(num, den, v);
  }
  // L16(X) = the largest v >= 0 with threshold(v) <= X (X >= N >= 1), exactly: from the binary64
  // estimate, corrected by exact comparisons; by bisection when binary64 cannot hold X.
  int64_t radius_log16(Radius& x) {
    int64_t v;
    if (std::isfinite(x.approx) && x.approx >= 1.0) {
      int e;
      const double mantissa = std::frexp(x.approx, &e);  // in [0.5, 1)
      v = int64_t(e - 1) * kOctave + int64_t((2.0 * mantissa - 1.0) * double(kOctave));
      while (v > 0 && radius_compare(x, v) < 0) --v;
      while (radius_compare(x, v + 1) >= 0) ++v;
      return v;
    }
    WideInt2 num, den;
    radius_fraction(x, num, den);
    int64_t lo = 0, hi = (int64_t(num.bit_length()) - int64_t(den.bit_length()) + 2) * kOctave;  // threshold(hi) > X
    while (hi - lo > 1) {
      const int64_t mid = lo + (hi - lo) / 2;
      (compare_to_threshold(num, den, mid) >= 0 ? lo : hi) = mid;
    }
    return lo;
  }

  // near_list's candidates in (G, index) order, into near_; the face's centre, range 0's bound,

  // Over an enumeration in a fixed order (enumerate(visit) calls visit(v) while it returns
  // true): the position of target (kMaxRank when it is kMaxRank or more), and the vertex at a
  // position below kMaxRank (UINT32_MAX when there is none). Both stop within kMaxRank visits.
  template <class Enumerate>
  static uint32_t rank_in(Enumerate&& enumerate, uint32_t target) {
    uint32_t rank = 0;
    bool found = false;
    enumerate([&](uint32_t v) {
      if (v == target) return !(found = true);
      return ++rank < kMaxRank;
    });
    return found ? rank : kMaxRank;
  }
  template <class Enumerate>
  static uint32_t nth_of(Enumerate&& enumerate, uint32_t rank) {
    uint32_t found = UINT32_MAX, seen = 0;
    enumerate([&](uint32_t v) {
      if (seen++ == rank) found = v;
      return found == UINT32_MAX && seen < kMaxRank;
    });
    return found;
  }

  Front& front_;
  const uint32_t* coords_;
  uint32_t d_, k_, bits_;
  int64_t step_ = kOctave, range_zero_ = 1;  // the range step s and ceil(2^16 / s)
  bool circumradius_ranges_ = false;
  // Circumradius ranges: the face of the last radius_setup and its parts.
  uint32_t radius_face_ = 0;
  bool radius_triangle_ = false;
  u128 radius_uu_ = 0;
  int64_t radius_centre_[kMaxDimension] = {};
  CircumsphereFace radius_sphere_;
  Radius radius_;
};

}  // namespace connectivity
}  // namespace gencode
