// The near list and the priors (Lewiner et al., GEncode, section 5, "Geometric priors"): for a
// front face tau, the kNearCount valid vertices nearest to tau's barycentre (in (G, index)
// order, within range 0), ordered by the prior: Prior::Distance keeps that order;
// Prior::Circumradius orders by the signed circumradius (the Delaunay criterion, exact:
// exact/circumcentre_key.h for triangles, exact/circumsphere_key.h above); AspectRatio and
// Volume by the cell's shape (exact/exact_geometry.h). Prior::Delaunay, the default, orders as
// Circumradius and heads the list with the face's Delaunay apex, the exact empty-sphere vertex
// beyond the face, searched for past the list (delaunay_search); whether there is one is the end
// marker's context, and the gap between the first two entries' circumcentre heights the first
// place's (the tie row).
//
// The decoder asks for one place of a list (apex), usually the first: for triangles with the
// circumradius order it selects that entry without sorting, and with the Delaunay prior
// delaunay_context computes the contexts and the head of the list before the place is decoded;
// the list gathered for a face is kept until the next attach (forget).
//
// Header-only: the decoder's hot loop; every call must inline into it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "connectivity/apex_ranges.h"
#include "connectivity/candidate_query.h"
#include "connectivity/constants.h"
#include "connectivity/front.h"
#include "connectivity/range_arithmetic.h"
#include "exact/circumcentre_key.h"
#include "exact/circumsphere_key.h"
#include "exact/exact_geometry.h"
#include "gencode.h"

namespace gencode {
namespace connectivity {

class NearList {
 public:
  NearList(Front& front, ApexRanges& ranges, Prior prior)
      : front_(front), ranges_(ranges), coords_(front.coords()), d_(front.dimension()), k_(front.k()),
        bits_(front.bits()), prior_(prior) {
    sphere_order_ = prior == Prior::Circumradius || prior == Prior::Delaunay;
    circumcentre_prior_ = sphere_order_ && 2 * bits_ + bit_length(d_ - 1) <= 62;
    circumcentre_narrow64_ = 2 * bits_ + bit_length(d_) <= 30;
  }

  // After every attach: the exclusions change, so no list gathered before holds.
  void forget() {
    head_face_ = context_.face = UINT32_MAX;
    gathered_face_ = UINT32_MAX;
  }

  // The near list of face: the first kNearCount valid candidates of range 0 (the ball) by
  // (G, index), reordered by the prior (the signed circumradius for triangles, else G itself).
  const std::vector<uint32_t>& list(uint32_t face) {
    if (face == context_.face) {
      // delaunay_context(face) ran since the last attach: its gathered list (which gather_near
      // still holds), search and tie row are this list's (the search starts from the same best
      // key, so it ends the same).
      gather_near(face);
      circumcentre_sort<kNearCount>(circle(face), coords_, d_, near_.data(), uint32_t(near_.size()));
      if (context_.improved) {
        if (near_.size() == kNearCount) near_.pop_back();
        near_.insert(near_.begin(), context_.apex);
      }
      delaunay_found_ = context_.found;
      tie_row_ = context_.tie_row;
      return near_;
    }
    gather_near(face);
    delaunay_found_ = false;
    tie_row_ = kTieRows - 1;
    // The Delaunay prior's search goes on past the list: from its last G when it is full, else from range
    // 0's bound (the list holds every valid candidate below it).
    const u128 from = near_kept_ == kNearCount ? near_last_g_ : near_hi_;
    const int64_t* centre = near_centre_;
    if (k_ >= 2 && sphere_order_ && (near_.size() > 1 || prior_ == Prior::Delaunay) && !(k_ == 2 && circumcentre_prior_)) {
      // Cells above triangles (and triangles on grids too fine for the 128-bit path): the
      // general exact circumsphere key.
      const uint32_t* tau = front_.sorted_vertices(face);
      const uint32_t* points[kMaxCellSize];
      for (uint32_t i = 0; i < k_; ++i) points[i] = coords_ + size_t(tau[i]) * d_;
      sphere_face_.set(points, k_, coords_ + size_t(front_.first_apex(face)) * d_, d_, bits_);
      sphere_keys_.clear();
      for (uint32_t v : near_) sphere_keys_.push_back(sphere_face_.key(coords_ + size_t(v) * d_, v));
      std::sort(sphere_keys_.begin(), sphere_keys_.end(), circumsphere_less);
      for (size_t i = 0; i < near_.size(); ++i) near_[i] = sphere_keys_[i].vertex;
      if (prior_ == Prior::Delaunay) {
        const CircumsphereKey* first = sphere_keys_.empty() ? nullptr : &sphere_keys_[0];
        delaunay_search(face, centre, from, first,
                        [&](uint32_t v, CircumsphereKey& key) {
                          sphere_face_.key_unless_same_side(coords_ + size_t(v) * d_, v, key, true);
                        },
                        [&](const CircumsphereKey& x) { return sphere_face_.radius2(x); });
        if (near_.size() >= 2) {
          const CircumsphereKey x = sphere_face_.key(coords_ + size_t(near_[0]) * d_, near_[0]);
          const CircumsphereKey y = sphere_face_.key(coords_ + size_t(near_[1]) * d_, near_[1]);
          if (beyond(x) && beyond(y)) set_tie_row(face, sphere_face_.height(x), sphere_face_.height(y));
        }
      }
    }
    if ((prior_ == Prior::AspectRatio || prior_ == Prior::Volume) && near_.size() > 1) reorder_by_shape(face);
    if (k_ == 2 && circumcentre_prior_ && (near_.size() > 1 || prior_ == Prior::Delaunay)) {
      const CircumcentreFace circ = circle(face);
      const uint32_t count = uint32_t(near_.size());
      circumcentre_sort<kNearCount>(circ, coords_, d_, near_.data(), count);
      if (prior_ == Prior::Delaunay) {
        const uint32_t* tau = front_.sorted_vertices(face);
        const u128 uu = front_.squared_length(tau[0], tau[1]);
        const CircumcentreKey first = count ? circ.key(coords_ + size_t(near_[0]) * d_, near_[0]) : CircumcentreKey{};
        delaunay_search(face, centre, from, count ? &first : nullptr,
                        [&](uint32_t v, CircumcentreKey& key) { key = circ.key(coords_ + size_t(v) * d_, v); },
                        [&](const CircumcentreKey& x) { return circumcentre_radius2(x, uu); });
        if (near_.size() >= 2) {
          const CircumcentreKey x = circ.key(coords_ + size_t(near_[0]) * d_, near_[0]);
          const CircumcentreKey y = circ.key(coords_ + size_t(near_[1]) * d_, near_[1]);
          if (beyond(x) && beyond(y)) set_tie_row(face, circumcentre_height(x, uu), circumcentre_height(y, uu));
        }
      }
    }
    return near_;
  }

  // list(face)[place], or UINT32_MAX beyond the list: what the decoder needs. For triangles
  // with the circumcentre prior (where list is gather_near then circumcentre_sort), that
  // element alone is selected (circumcentre_select).
  uint32_t apex(uint32_t face, uint32_t place) {
    if (place == 0 && face == head_face_) return head_first_;  // delaunay_context found it
    if (!(k_ == 2 && prior_ == Prior::Circumradius && circumcentre_prior_)) {
      const auto& near = list(face);
      return place < near.size() ? near[place] : UINT32_MAX;
    }
    gather_near(face);
    if (place >= near_.size()) return UINT32_MAX;
    if (near_.size() == 1) return near_[0];
    return circumcentre_select<kNearCount>(circle(face), coords_, d_, near_.data(), uint32_t(near_.size()), place);
  }

  // The Delaunay prior, for the decoder: what list(face) would leave in delaunay_found() and
  // tie_row(), and (for apex) its first entry when that is known without the whole list.
  // Triangles on narrow grids need only the keys beyond the face: the list's order puts those
  // first, its first entry is their best (or the Delaunay apex the search then finds), and the
  // tie row only looks at the first two entries when both are beyond. Other cells build the list.
  void delaunay_context(uint32_t face) {
    head_face_ = UINT32_MAX;
    if (!(k_ == 2 && circumcentre_prior_)) {
      list(face);
      if (!near_.empty()) head_face_ = face, head_first_ = near_[0];
      return;
    }
    gather_near(face);
    context_.face = face;
    delaunay_found_ = false;
    tie_row_ = kTieRows - 1;
    const CircumcentreFace circ = circle(face);
    // The best two keys beyond the face (same_side 0), in circumcentre_less order.
    CircumcentreKey best[2];
    uint32_t beyond_count = 0;
    for (uint32_t v : near_) {
      const CircumcentreFace::Dots dots = circ.dots(coords_ + size_t(v) * d_);
      if (circ.same_side(dots)) continue;
      const CircumcentreKey key = circ.key(dots, v, 0);
      if (beyond_count == 0 || circumcentre_less(key, best[0])) {
        best[1] = best[0];
        best[0] = key;
      } else if (beyond_count == 1 || circumcentre_less(key, best[1])) {
        best[1] = key;
      }
      ++beyond_count;
    }
    const uint32_t* tau = front_.sorted_vertices(face);
    const u128 uu = front_.squared_length(tau[0], tau[1]);
    const u128 from = near_kept_ == kNearCount ? near_last_g_ : near_hi_;
    const uint32_t before = near_.empty() ? UINT32_MAX : near_[0];
    delaunay_search(face, near_centre_, from, beyond_count ? &best[0] : nullptr,
                    [&](uint32_t v, CircumcentreKey& key) { key = circ.key(coords_ + size_t(v) * d_, v); },
                    [&](const CircumcentreKey& x) { return circumcentre_radius2(x, uu); });
    const bool improved = !near_.empty() && near_[0] != before;  // the search put its apex first
    const CircumcentreKey* x = improved ? nullptr : beyond_count ? &best[0] : nullptr;
    const CircumcentreKey* y = improved ? (beyond_count ? &best[0] : nullptr) : beyond_count > 1 ? &best[1] : nullptr;
    CircumcentreKey apex_key;
    if (improved) apex_key = circ.key(coords_ + size_t(near_[0]) * d_, near_[0]), x = &apex_key;
    if (x && y && beyond(*x) && beyond(*y)) set_tie_row(face, circumcentre_height(*x, uu), circumcentre_height(*y, uu));
    if (improved || beyond_count) head_face_ = face, head_first_ = improved ? near_[0] : best[0].vertex;
    context_.improved = improved;
    context_.apex = improved ? near_[0] : 0;
    context_.found = delaunay_found_;
    context_.tie_row = tie_row_;
  }

  // The Delaunay prior: the model row of the near list's first place. Quantisation (and, on meshes that
  // are not Delaunay, the mesher) moves near-cocircular apexes past each other, so the first
  // entry is wrong mostly when the second's circumcentre height is close to it: rows 0 to 4 for
  // a gap, relative to the face's longest edge, below 2^-8, 2^-6, 2^-4, 2^-2 or more; row 5
  // when the list has no two entries beyond the face. Binary64, exactly as the spec defines it.
  uint32_t tie_row() const { return tie_row_; }
  // The Delaunay prior only: whether the last list's face has a Delaunay apex.
  bool delaunay_found() const { return delaunay_found_; }

 private:
  template <class Key>
  static bool beyond(const Key& key) { return !key.same_side && !key.degenerate; }
  void set_tie_row(uint32_t face, double h0, double h1) {
    const double gap = double(k_) * (h1 - h0) / std::sqrt(binary64_of(front_.norm(face)));
    tie_row_ = gap < 0x1p-8 ? 0 : gap < 0x1p-6 ? 1 : gap < 0x1p-4 ? 2 : gap < 0x1p-2 ? 3 : 4;  // NaN: 4
  }

  // The Delaunay prior: the Delaunay apex of face, the valid vertex beyond the face (same_side 0, not
  // degenerate) of smallest circumsphere key, searched in the ball G < 8 N(tau) (where every
  // reconstructable corpus mesh has it) and put first in the near list. The near list already
  // holds the candidates with (G, v) below its last; the search goes on from there in (G, v)
  // order, and stops at the reach of the best so far (no better vertex lies farther: see
  // reach()) or after kDelaunayVisits vertices (a bound on the work per face that hostile
  // streams cannot lift). Exact: keys compare exactly; the reach only ends the search early
  // where no better key can lie.
  template <class Key, class KeyOf, class Radius2>
  void delaunay_search(uint32_t face, const int64_t* centre, u128 from, const Key* first, KeyOf&& key_of,
                       Radius2&& radius2) {
    const u128 cap = front_.norm(face) * 8;
    const double spread = face_spread(face, centre);
    bool found = first && !first->same_side && !first->degenerate;
    Key best_key, key;
    u128 bound = cap;
    if (found) best_key = *first, bound = reach(radius2(best_key), spread, cap);
    uint32_t visits = 0;
    bool improved = false;
    auto step = [&](u128 g, uint32_t v) {
      if (g >= bound || visits++ == kDelaunayVisits) return false;
      if (std::find(near_.begin(), near_.end(), v) != near_.end() || front_.excluded(face, v)) return true;
      key_of(v, key);
      if (key.same_side || key.degenerate || (found && !less_key(key, best_key))) return true;
      best_key = key;
      found = improved = true;
      bound = reach(radius2(best_key), spread, cap);
      return true;
    };
    if (from < bound && !annulus_in_order(centre, from, bound, step))
      front_.query().nearest_first(centre, int64_t(k_), from, cap, step);
    delaunay_found_ = found;
    if (!improved) return;
    if (near_.size() == kNearCount) near_.pop_back();
    near_.insert(near_.begin(), best_key.vertex);
  }
  // Calls step(G, v) for the points with lo <= G < hi in (G, v) order until it returns false, as
  // nearest_first(centre, k, lo, ...) would (step stops by itself at G >= hi: its bound only
  // shrinks), from the uniform grid: one ball query, its points sorted as packed keys G * 2^32 +
  // v. False, with nothing called, when the grid cannot answer, hi > 2^32 or the annulus holds
  // more than kAnnulusPoints points: then nearest_first does it (a best-first kd walk, whose
  // heap traffic made it ~50k instructions a call on the surfaces).
  static constexpr uint32_t kAnnulusPoints = 128;
  template <class Step>
  bool annulus_in_order(const int64_t* centre, u128 lo, u128 hi, Step& step) {
    if (hi > (u128(1) << 32)) return false;
    uint64_t keys[kAnnulusPoints];
    uint32_t count = 0;
    bool overflow = false;
    auto collect = [&](u128 g, uint32_t v) {
      if (g < lo) return;
      if (count == kAnnulusPoints) overflow = true;
      else keys[count++] = uint64_t(g) << 32 | v;
    };
    if (!front_.query().ball_in_grid(centre, int64_t(k_), hi, collect) || overflow) return false;
    std::sort(keys, keys + count);
    for (uint32_t i = 0; i < count; ++i)
      if (!step(u128(keys[i] >> 32), uint32_t(keys[i]))) break;
    return true;
  }
  // sigma^2 = the mean squared distance of tau's vertices to their barycentre, exactly
  // sum_i |k t_i - S|^2 / k^3, in binary64 (within a factor 1 + 2^-50).
  double face_spread(uint32_t face, const int64_t* centre) const {
    const uint32_t* tau = front_.sorted_vertices(face);
    u128 sum = 0;
    for (uint32_t i = 0; i < k_; ++i) sum += front_.scaled_distance(tau[i], centre);
    return u128_to_double(sum) / (double(k_) * double(k_) * double(k_));
  }
  // An integer above every G(tau, w') = k^2 |w' - b|^2 of a far-side w' whose key precedes the
  // best's (b: tau's barycentre, R: the best cell's circumradius). w' lies on its own sphere
  // through tau, whose centre c' sits at height h' <= h over tau's circumcentre c_tau; with
  // |c_tau - b|^2 = rho^2 - sigma^2 (tau's vertices lie on its circumsphere, radius rho <= R):
  // for h' >= 0, |w' - b| <= R' + |c' - b| = R' + sqrt(R'^2 - sigma^2) <= R + sqrt(R^2 - sigma^2);
  // for h' < 0, w' is on the cap beyond tau, within rho of c_tau, and |w' - b| < rho +
  // sqrt(rho^2 - sigma^2), no more. So G < k^2 (R + sqrt(R^2 - sigma^2))^2. In binary64 R^2 and
  // sigma^2 are within 2^-48 (relative) of their values: widened by 2^-44 each way before the
  // subtraction and by 2^-40 after the last product, the result bounds the exact one.
  u128 reach(double radius2, double spread, u128 cap) const {
    const double r2 = radius2 * (1.0 + 0x1p-44), s2 = spread * (1.0 - 0x1p-44);
    const double offset2 = r2 > s2 ? r2 - s2 : 0.0;
    const double root = std::sqrt(r2) + std::sqrt(offset2 * (1.0 + 0x1p-44));
    const double value = double(k_) * double(k_) * root * root * (1.0 + 0x1p-40);
    if (!(value < 0x1p125)) return cap;  // also NaN
    const u128 r = (value < 0x1p63 ? u128(int64_t(value)) : u128(value)) + 2;  // the same truncation, inline below 2^63
    return r < cap ? r : cap;
  }
  static bool less_key(const CircumcentreKey& x, const CircumcentreKey& y) { return circumcentre_less(x, y); }
  static bool less_key(const CircumsphereKey& x, const CircumsphereKey& y) { return circumsphere_less(x, y); }

  // The mesh-quality priors of the paper's section 5, for cells of any dimension: AspectRatio puts
  // the candidates w whose cell tau * w has the smallest aspect ratio first (S^k / ((k!)^2
  // vol^2), the paper's triangle ratio generalised), Volume those whose cell has the largest
  // volume first ("the cell volume, for faster computation"). Exact; ties keep the (G, index)
  // order (an insertion sort, stable, over at most kNearCount entries: no allocation).
  void reorder_by_shape(uint32_t face) {
    const uint32_t* tau = front_.sorted_vertices(face);
    const uint32_t* points[kMaxCellSize];
    for (uint32_t i = 0; i < k_; ++i) points[i] = coords_ + size_t(tau[i]) * d_;
    const size_t n = near_.size();
    for (size_t i = 0; i < n; ++i) {
      points[k_] = coords_ + size_t(near_[i]) * d_;
      if (prior_ == Prior::AspectRatio) shape_keys_[i] = aspect_ratio(points, k_, d_);
      else {
        const WideInt v2 = squared_volume_scaled(points, k_, d_);  // vol^2 ascending, 0 (degenerate) last
        shape_keys_[i] = v2.is_zero() ? infinite_rational() : ExactRational{v2, WideInt(1)};
      }
    }
    // 1 / vol^2 ascending is vol descending; a degenerate cell (den 0) counts as infinite: last.
    uint32_t order[kNearCount];
    for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
    for (size_t i = 1; i < n; ++i)
      for (size_t j = i; j > 0 && compare(shape_keys_[order[j]], shape_keys_[order[j - 1]]) < 0; --j)
        std::swap(order[j], order[j - 1]);
    uint32_t sorted[kNearCount];
    for (size_t i = 0; i < n; ++i) sorted[i] = near_[order[i]];
    std::copy(sorted, sorted + n, near_.begin());
  }

  // the list's length and its last G stay for the Delaunay search. The same face again before the
  // next attach (the decoder's near_apex after delaunay_context) finds the same list: it is
  // copied back, as the callers reorder near_.
  void gather_near(uint32_t face) {
    if (face == gathered_face_) {
      near_.assign(gathered_, gathered_ + near_kept_);
      return;
    }
    near_.clear();
    near_hi_ = ranges_.ball_bound(face);  // range 0 of G: the ball
    front_.face_centre(face, near_centre_);
    std::pair<u128, uint32_t>* best = near_best_;  // a member: a local array was zeroed each call
    const uint32_t* tau = front_.sorted_vertices(face);
    const uint32_t first_apex = front_.first_apex(face);
    CandidateQuery::Exclusion exclusion;  // excluded(tau, first_apex, v) as data
    exclusion.vertices = tau;
    exclusion.count = k_;
    if (front_.manifold()) exclusion.extra = first_apex, exclusion.closed = front_.closed();
    near_kept_ = front_.query().nearest(near_centre_, int64_t(k_), near_hi_, kNearCount, exclusion, best);
    for (uint32_t i = 0; i < near_kept_; ++i) near_.push_back(gathered_[i] = best[i].second);
    near_last_g_ = near_kept_ ? best[near_kept_ - 1].first : 0;
    gathered_face_ = face;
  }
  // A triangle face's circumcentre prior: its edge and the apex of its existing triangle.
  CircumcentreFace circle(uint32_t face) const {
    const uint32_t* tau = front_.sorted_vertices(face);
    CircumcentreFace c;
    c.set(coords_ + size_t(tau[0]) * d_, coords_ + size_t(tau[1]) * d_, coords_ + size_t(front_.first_apex(face)) * d_, d_,
          circumcentre_narrow64_);
    return c;
  }

  Front& front_;
  ApexRanges& ranges_;
  const uint32_t* coords_;
  uint32_t d_, k_, bits_;
  Prior prior_;
  bool circumcentre_prior_ = false;  // the triangle fast path applies
  bool circumcentre_narrow64_ = false;  // and its keys fit 64-bit products (CircumcentreFace::set)
  bool sphere_order_ = false;        // Circumradius or Delaunay: the list in circumsphere order
  std::vector<uint32_t> near_;
  bool delaunay_found_ = false;
  int64_t near_centre_[kMaxDimension];  // gather_near's face centre, range 0 bound, count, last G
  u128 near_hi_ = 0, near_last_g_ = 0;
  uint32_t near_kept_ = 0;
  uint32_t gathered_face_ = UINT32_MAX, gathered_[kNearCount];  // gather_near's last face and list
  std::pair<u128, uint32_t> near_best_[kNearCount];  // gather_near's query output
  uint32_t head_face_ = UINT32_MAX, head_first_ = 0;  // delaunay_context's face and first entry
  // What delaunay_context (the triangle path) found for its face, until the next attach (its
  // gathered list stays in gathered_): whether the search put a vertex first, which, and the
  // contexts.
  struct {
    uint32_t face = UINT32_MAX;
    bool improved = false, found = false;
    uint32_t apex = 0, tie_row = 0;
  } context_;
  uint32_t tie_row_ = kTieRows - 1;
  ExactRational shape_keys_[kNearCount];  // reorder_by_shape's keys
  CircumsphereFace sphere_face_;
  std::vector<CircumsphereKey> sphere_keys_;
};

}  // namespace connectivity
}  // namespace gencode
