// The near list and the priors (Lewiner et al., GEncode, section 5, "Geometric priors"): for a
// front face tau, the kNearCount valid vertices nearest to tau's barycentre (in (G, index)
// order, within range 0), ordered by the prior: Prior::Distance keeps that order;
// Prior::Circumradius orders by the signed circumradius (the Delaunay criterion, exact:
// exact/circumcentre_key.h for triangles, exact/circumsphere_key.h above); AspectRatio and
// Volume by the cell's shape (exact/exact_geometry.h). Prior::Delaunay, the default, orders as
// Circumradius and heads the list with the face's Delaunay apex, the exact empty-sphere vertex
// beyond the face, searched for past the list (delaunay_search); whether there is one is the end
// marker's context, and the gap between the first two entries' circumcentre heights the first
// place's (the tie row): the search and the tie row are delaunay_apex.h.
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
#include "connectivity/delaunay_apex.h"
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
      : front_(front),
        ranges_(ranges),
        coords_(front.coords()),
        d_(front.dimension()),
        k_(front.k()),
        bits_(front.bits()),
        prior_(prior) {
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
    if (k_ >= 2 && sphere_order_ && (near_.size() > 1 || prior_ == Prior::Delaunay) &&
        !(k_ == 2 && circumcentre_prior_)) {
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
        delaunay_search(
            face, centre, from, first,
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
        delaunay_search(
            face, centre, from, count ? &first : nullptr,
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
    delaunay_search(
        face, near_centre_, from, beyond_count ? &best[0] : nullptr,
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

  // The Delaunay prior: the model row of the near list's first place (tie_row_of,
  // delaunay_apex.h); kTieRows - 1 when the list has no two entries beyond the face.
  uint32_t tie_row() const { return tie_row_; }
  // The Delaunay prior only: whether the last list's face has a Delaunay apex.
  bool delaunay_found() const { return delaunay_found_; }

 private:
  template <class Key>
  static bool beyond(const Key& key) {
    return !key.same_side && !key.degenerate;
  }
  void set_tie_row(uint32_t face, double h0, double h1) { tie_row_ = tie_row_of(k_, h0, h1, front_.norm(face)); }

  // The Delaunay prior: find_delaunay_apex (delaunay_apex.h) from the list's state, its apex
  // put first.
  template <class Key, class KeyOf, class Radius2>
  void delaunay_search(uint32_t face, const int64_t* centre, u128 from, const Key* first, KeyOf&& key_of,
                       Radius2&& radius2) {
    Key best_key;
    bool improved = false;
    delaunay_found_ = find_delaunay_apex(front_, face, centre, from, first, near_, key_of, radius2, best_key, improved);
    if (!improved) return;
    if (near_.size() == kNearCount) near_.pop_back();
    near_.insert(near_.begin(), best_key.vertex);
  }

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
  // next attach (the decoder's apex() after delaunay_context) finds the same list: it is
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
    c.set(front_.point(tau[0]), front_.point(tau[1]), front_.point(front_.first_apex(face)), d_,
          circumcentre_narrow64_);
    return c;
  }

  Front& front_;
  ApexRanges& ranges_;
  const uint32_t* coords_;
  uint32_t d_, k_, bits_;
  Prior prior_;
  bool circumcentre_prior_ = false;     // the triangle fast path applies
  bool circumcentre_narrow64_ = false;  // and its keys fit 64-bit products (CircumcentreFace::set)
  bool sphere_order_ = false;           // Circumradius or Delaunay: the list in circumsphere order
  std::vector<uint32_t> near_;
  bool delaunay_found_ = false;
  int64_t near_centre_[kMaxDimension];  // gather_near's face centre, range 0 bound, count, last G
  u128 near_hi_ = 0, near_last_g_ = 0;
  uint32_t near_kept_ = 0;
  uint32_t gathered_face_ = UINT32_MAX, gathered_[kNearCount];  // gather_near's last face and list
  std::pair<u128, uint32_t> near_best_[kNearCount];             // gather_near's query output
  uint32_t head_face_ = UINT32_MAX, head_first_ = 0;            // delaunay_context's face and first entry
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
