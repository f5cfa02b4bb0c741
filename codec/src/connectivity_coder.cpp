// ConnectivityCoder: Lewiner et al., GEncode (2006), Algorithms 1 (gencode) and 2 (gdecode).
//
// Stream order (the spec's "Connectivity section" gives every field): the cells with a repeated
// vertex (not simplices: no face structure); then, component by component, a seed cell and the
// advancing front: the front face tau of largest key pops; for each uncoded cell tau * w
// incident to tau: a 1 ("another cell"), w's place in tau's near list (or, past it, the range
// index of w and its rank in that range), and an orientation flag; then a 0 (with the manifold
// prior, only for a face left without its second cell: a boundary flag). Once every cell is
// coded nothing more is written. Method 1 (format 0.4, what the encoder writes) range-codes all
// of it after a flags byte, seeds as an increment and ranks by distance; method 0 (formats 0.2
// and 0.3) wrote indices as raw bits after the coded part, and is still decoded.
//
// Prior 4 (the default) heads the near list with the face's Delaunay apex, the exact
// empty-sphere vertex beyond it, searched for past the 8 nearest; whether it exists is the end
// marker's context, and how close the runner-up's circumcentre lies is the first place's.
//
// Every geometric decision is exact integer arithmetic on grid coordinates: G(tau, w) =
// |k w - sum(tau)|^2 (k^2 times the squared distance to the barycentre) in 128 bits, the
// range index a fixed-point log2 of G (or of the cell's circumradius) over k^2 times tau's
// largest squared edge length; the binary64 values the spec defines (the tie rows) are
// computed in its order with contraction off.
#include "connectivity_coder.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "byte_io.h"
#include "candidate_query.h"
#include "circumcentre_prior.h"
#include "circumsphere_prior.h"
#include "exact_geometry.h"
#include "face_table.h"
#include "front_queue.h"
#include "range_coder.h"

namespace gencode {

namespace {

constexpr uint32_t kMaxCellSize = 17;
constexpr uint8_t kMethodAdvancingFront = 0;  // format 0.2: raw seeds and apexes after the coded part
// Format 0.4: one flags byte for topology, prior and range precision, and everything after the
// header range-coded (indices as bypass bits, seeds named by their rank, the short flush).
constexpr uint8_t kMethodPacked = 1;
constexpr int64_t kMaxRangeDelta = int64_t(1) << 20;  // |range index| beyond this is corrupt
// Ranks in a range are below this (normative): it bounds the decoder's work per cell. The
// encoder names an apex of a larger rank by its raw index instead.
constexpr uint32_t kMaxRank = 4096;
// The near list: the kNearCount valid candidates nearest to the face's barycentre, ordered by
// the prior. Most apexes are in it (first, for a good prior), and then cost neither range nor
// rank: only their place in the list.
constexpr uint32_t kNearCount = 8;
// Prior 4's Delaunay search visits at most this many vertices beyond the near list (normative).
constexpr uint32_t kDelaunayVisits = 512;
// Prior 4's models of the near list's first place: five by the gap between the first two
// entries' circumcentre heights, and one for lists without two entries beyond the face.
constexpr uint32_t kTieRows = 6;

uint32_t bit_length(uint64_t v) { return v ? 64u - uint32_t(__builtin_clzll(v)) : 0u; }
uint32_t bit_length128(u128 v) {
  const uint64_t hi = uint64_t(v >> 64);
  return hi ? 64 + bit_length(hi) : bit_length(uint64_t(v));
}

// Fixed-point log2 with m fraction bits: for x >= 1, e = floor(log2 x) and the m bits after
// x's leading one; monotone in x, exact. L(0) sits just below L(1) = 0.
int64_t log_index(u128 x, uint32_t m) {
  if (x == 0) return -(int64_t(1) << m);
  const uint32_t e = bit_length128(x) - 1;
  const u128 t = e >= m ? x >> (e - m) : x << (m - e);  // in [2^m, 2^(m+1))
  return (int64_t(e) << m) + int64_t(t - (u128(1) << m));
}

// Range quantisation (format 0.4 generalises the m fraction bits): the range index of a value x
// is floor(L16(x) / s), s the step in 2^-16 octaves (s = 2^(16 - m) gives L_m(x) exactly).
// L16 of an integer is log_index(x, 16); threshold(v) is the least real x with L16(x) >= v.
constexpr int64_t kOctave = int64_t(1) << 16;
constexpr uint32_t kMaxRangeStep = 1u << 20;
// The connectivity header's range byte: bit 7 the range kind, bit 6 "a varint step follows",
// else bits 0..5 the fraction bits m in {0, 1, 2}.
constexpr uint32_t kRangeCircumradius = 0x80;
constexpr uint32_t kRangeExplicitStep = 0x40;

int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// ceil(threshold(v)) for v >= 0, saturated at 2^127 (beyond every G: G < 2^73).
u128 threshold_ceil(int64_t v) {
  const int64_t e = v >> 16;
  const u128 a = u128(kOctave + (v & (kOctave - 1)));  // 2^16 + f, 17 bits
  if (e >= 16) return e - 16 > 127 - 17 ? u128(1) << 127 : a << (e - 16);
  const uint32_t s = uint32_t(16 - e);
  return (a + ((u128(1) << s) - 1)) >> s;
}

// sign(num / den - threshold(v)), exactly, for num >= 0, den > 0, v >= 0. threshold(v) =
// a 2^b with a = 2^16 + (v mod 2^16), b = (v >> 16) - 16: the bit lengths of num 2^max(0, -b)
// and a den 2^max(0, b) decide unless equal, and then both shifted values fit.
int compare_to_threshold(const WideInt2& num, const WideInt2& den, int64_t v) {
  if (num.is_zero()) return -1;
  const int64_t b = (v >> 16) - 16;
  const WideInt2 rhs = den * WideInt2(uint64_t(kOctave + (v & (kOctave - 1))));
  const int64_t shift_num = b < 0 ? -b : 0, shift_rhs = b > 0 ? b : 0;
  const int64_t length_num = int64_t(num.bit_length()) + shift_num, length_rhs = int64_t(rhs.bit_length()) + shift_rhs;
  if (length_num != length_rhs) return length_num < length_rhs ? -1 : 1;
  return compare(num.shifted_left(uint32_t(shift_num)), rhs.shifted_left(uint32_t(shift_rhs)));
}

// A monotone 64-bit image of a 128-bit value: its bit length, then the 32 bits after its
// leading one. The front's priority: equal images pop in push order.
uint64_t monotone_key(u128 x) {
  const uint32_t len = bit_length128(x);
  if (len == 0) return 0;
  const u128 top = len > 33 ? x >> (len - 33) : x << (33 - len);
  return (uint64_t(len) << 32) | (uint64_t(top) & 0xFFFFFFFFull);
}

uint64_t zigzag(int64_t v) { return v >= 0 ? uint64_t(v) << 1 : (uint64_t(-(v + 1)) << 1) | 1; }
int64_t unzigzag(uint64_t v) { return (v & 1) ? -int64_t(v >> 1) - 1 : int64_t(v >> 1); }

// Parity of the permutation taking tuple a to tuple b (same distinct elements): 0 even.
uint32_t permutation_parity(const uint32_t* a, const uint32_t* b, uint32_t n) {
  uint32_t pos[kMaxCellSize];
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j)
      if (b[j] == a[i]) pos[i] = j;
  uint32_t inversions = 0;
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = i + 1; j < n; ++j) inversions += pos[i] > pos[j];
  return inversions & 1;
}

// Range indices are coded as symbols of a binary tree of kRangeTreeBits levels (one model per
// tree node), offset so that the usual values sit mid-tree; the last symbol escapes to an
// Exp-Golomb code of the zigzagged index for the rare far apexes.
constexpr uint32_t kRangeTreeBits = 7;
constexpr uint32_t kRangeSymbols = 1u << kRangeTreeBits;
constexpr int64_t kRangeOffset = kRangeSymbols / 2;

struct Models {
  // [the face has a Delaunay apex (prior 4; always 0 for the others)][cells already coded on
  // this face: 0, 1, 2+]. A face without one has no vertex beyond it nearby: a boundary.
  BitModel another[2][3];
  BitModel near[kNearCount];  // unary place in the near list, kNearCount = not in it
  BitModel near_first[kTieRows];  // prior 4: the first place's bit, by the tie row
  BitModel range_tree[kRangeSymbols];
  BitModel range_escape[kExpGolombContexts];
  BitModel rank[kExpGolombContexts];
  BitModel orientation;
  // Method 1: the irregular count, the seeds' first vertices (as increments) and their other
  // vertices (as ranks).
  BitModel counts[kExpGolombContexts];
  BitModel seed_first[kExpGolombContexts];
  BitModel seed_rank[kExpGolombContexts];
};

// range == kRawApex: the escape symbol with zigzag value 0 (range 0 never needs the escape),
// meaning that the apex follows as a raw vertex index.
constexpr int64_t kRawApex = INT64_MIN;

void encode_range(RangeEncoder& enc, Models& m, int64_t range) {
  const int64_t u = range == kRawApex ? -1 : range + kRangeOffset;
  const uint32_t symbol = u >= 0 && u < int64_t(kRangeSymbols) - 1 ? uint32_t(u) : kRangeSymbols - 1;
  for (uint32_t node = 1, b = kRangeTreeBits; b-- > 0;) {
    const uint32_t bit = (symbol >> b) & 1;
    enc.encode(m.range_tree[node], bit);
    node = node * 2 + bit;
  }
  if (symbol == kRangeSymbols - 1) encode_exp_golomb(enc, m.range_escape, range == kRawApex ? 0 : uint32_t(zigzag(range)));
}

bool decode_range(RangeDecoder& dec, Models& m, int64_t& range) {
  uint32_t node = 1;
  for (uint32_t b = 0; b < kRangeTreeBits; ++b) node = node * 2 + dec.decode(m.range_tree[node]);
  const uint32_t symbol = node - kRangeSymbols;
  if (symbol < kRangeSymbols - 1) {
    range = int64_t(symbol) - kRangeOffset;
    return true;
  }
  uint32_t z = 0;
  if (!decode_exp_golomb(dec, m.range_escape, uint32_t(2 * kMaxRangeDelta), z)) return false;
  range = z == 0 ? kRawApex : unzigzag(z);
  return true;
}

// The state both sides share and update identically: the faces met so far, the front, the
// spatial index. Faces keep the oriented tuple of the cell that created them.
class Front {
 public:
  Front(const Quantization& grid, const uint32_t* coords, size_t n, uint32_t cell_size,
        const ConnectivityOptions& options, bool manifold, size_t expected_cells)
      : coords_(coords), d_(grid.dimension), k_(cell_size - 1), bits_(grid.bits),
        manifold_(manifold) {
    step_ = range_step_of(options);
    range_zero_ = (kOctave + step_ - 1) / step_;
    circumradius_ranges_ = options.range_kind == RangeKind::Circumradius;
    // A closed manifold has (k + 1) / 2 faces a cell; boundaries add some (a 10^6-triangle
    // height field about 0.1%): 1/16 more, so that the face arrays are not copied when full.
    const size_t expected_faces = expected_cells * (k_ + 1) / 2 + expected_cells / 16 + 16;
    faces_.reset(k_, expected_faces, n);
    if (k_ != 2) oriented_.reserve(expected_faces * k_);
    sign_.reserve(expected_faces);
    first_apex_.reserve(expected_faces);
    if (manifold_) cells_on_face_.reserve(expected_faces);
    queue_.reserve(expected_faces);
    query_.build(coords, n, d_, grid.bits);
    prior_ = options.prior;
    sphere_order_ = options.prior == Prior::Circumradius || options.prior == Prior::Delaunay;
    circumcentre_prior_ = sphere_order_ && 2 * grid.bits + bit_length(d_ - 1) <= 62;
    circumcentre_narrow64_ = 2 * grid.bits + bit_length(d_) <= 30;
    // G's terms: a centre is a sum of k grid points, so |k x - centre| < k 2^bits on each axis.
    scaled_narrow_ = u128(uint64_t(k_) << grid.bits) * (uint64_t(k_) << grid.bits) * d_ < (u128(1) << 64);
    if (manifold_) {
      closed_.assign(n / 8 + 3, 0);  // a bit per vertex, and the padding Exclusion::block reads
      open_faces_.assign(n, 0);
    }
  }

  // Adds a decoded cell: its faces not met before join the front, in tuple order. For the
  // manifold prior it also counts each face's cells and each vertex's one-sided faces.
  void attach(const uint32_t* cell) {
    if (k_ == 2)
      attach_k<2>(cell);  // triangles: constant trip counts
    else
      attach_k<0>(cell);
  }
  template <uint32_t K>
  void attach_k(const uint32_t* cell) {
    const uint32_t k = K ? K : k_;
    head_face_ = context_.face = UINT32_MAX;
    gathered_face_ = UINT32_MAX;  // the exclusions change
    uint32_t faces[kMaxCellSize][kMaxCellSize], sorted_faces[kMaxCellSize][kMaxCellSize];
    uint64_t hashes[kMaxCellSize];
    for (uint32_t i = 0; i <= k; ++i) {
      if (k == 2) {  // triangles: the edge opposite cell[i], unrolled
        faces[i][0] = cell[i == 0 ? 1 : 0];
        faces[i][1] = cell[i == 2 ? 1 : 2];
      } else {
        for (uint32_t j = 0, o = 0; j <= k; ++j)
          if (j != i) faces[i][o++] = cell[j];
      }
      hashes[i] = faces_.prepare<K>(faces[i], sorted_faces[i]);
    }
    for (uint32_t i = 0; i <= k; ++i) {
      const uint32_t* face = faces[i];
      const uint32_t* sorted = sorted_faces[i];
      bool created = false;
      const uint32_t id = faces_.find_or_insert_sorted<K>(sorted, hashes[i], created);
      if (!created) {
        if (manifold_ && cells_on_face_[id] == 1)
          for (uint32_t j = 0; j < k; ++j) --open_faces_[sorted[j]];
        if (manifold_ && cells_on_face_[id] < 3) ++cells_on_face_[id];  // 3: more than a manifold allows
        continue;
      }
      if (k == 2) {
        sign_.push_back(uint8_t((i & 1) | (face[0] != sorted[0]) << 1));  // an edge: sorted or reversed
      } else {
        append(oriented_, face, k);
        sign_.push_back(uint8_t(i & 1));
      }
      first_apex_.push_back(cell[i]);
      if (manifold_) {
        cells_on_face_.push_back(1);
        for (uint32_t j = 0; j < k; ++j) ++open_faces_[sorted[j]];
      }
      queue_.push(face_key(sorted), id);
    }
    if (manifold_)
      for (uint32_t j = 0; j <= k; ++j) {  // now used
        const uint32_t v = cell[j];
        const uint8_t bit = uint8_t(1u << (v & 7));
        closed_[v >> 3] = open_faces_[v] == 0 ? closed_[v >> 3] | bit : closed_[v >> 3] & ~bit;
      }
  }

  // Whether w can never be an apex of face: a vertex of the face, or one the manifold prior
  // filters out. (A raw apex must pass the same test.)
  bool excluded(uint32_t face, uint32_t w) const { return excluded(faces_.sorted_vertices(face), first_apex_[face], w); }
  // The same with the face's vertices tau and first apex at hand (the near-list search tests
  // many w against one face).
  bool excluded(const uint32_t* tau, uint32_t first_apex, uint32_t w) const {
    if (k_ == 2) {
      if (tau[0] == w || tau[1] == w) return true;
    } else {
      for (uint32_t i = 0; i < k_; ++i)  // k is small: a scan beats a binary search
        if (tau[i] == w) return true;
    }
    return manifold_ && (w == first_apex || ((closed_[w >> 3] >> (w & 7)) & 1));
  }

  // Manifold prior: a face with two cells is complete and is skipped without a symbol.
  bool complete(uint32_t face) const { return manifold_ && cells_on_face_[face] >= 2; }

  bool empty() const { return queue_.empty(); }
  // The next pop is the newest face (created a moment ago, so in cache) or the heap's top,
  // whose per-face data is anywhere in arrays of megabytes: it is fetched while this face is
  // worked on (at 10^6 triangles the first read of a popped face's first apex was a cache
  // miss that cost 8% of the decode).
  uint32_t pop() {
    const uint32_t face = queue_.pop();
    const uint32_t next = queue_.heap_top();
    if (next != UINT32_MAX) {
      __builtin_prefetch(faces_.sorted_vertices(next));
      __builtin_prefetch(first_apex_.data() + next);
      if (manifold_) __builtin_prefetch(cells_on_face_.data() + next);
    }
    return face;
  }
  const uint32_t* sorted_vertices(uint32_t face) const { return faces_.sorted_vertices(face); }

  // G(tau, w) = |k w - sum(tau)|^2.
  u128 prior(uint32_t face, uint32_t w) const {
    int64_t centre[kMaxDimension];
    face_centre(face, centre);
    return scaled_distance(w, centre);
  }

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
      const int64_t r = range_index(face, prior(face, w));
      return r <= kMaxRangeDelta ? r : kRawApex;
    }
    radius_setup(face);
    if (!radius_of(w, radius_)) return kRawApex;
    const int64_t r = floor_div(radius_log16(radius_), step_) - range_base(face);
    return r <= 0 ? 0 : r <= kMaxRangeDelta ? r : kRawApex;
  }

  // The near list of face: the first kNearCount valid candidates of range 0 (the ball) by
  // (G, index), reordered by the prior (the signed circumradius for triangles, else G itself).
  const std::vector<uint32_t>& near_list(uint32_t face) {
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
    // Prior 4's search goes on past the list: from its last G when it is full, else from range
    // 0's bound (the list holds every valid candidate below it).
    const u128 from = near_kept_ == kNearCount ? near_last_g_ : near_hi_;
    const int64_t* centre = near_centre_;
    if (k_ >= 2 && sphere_order_ && (near_.size() > 1 || prior_ == Prior::Delaunay) && !(k_ == 2 && circumcentre_prior_)) {
      // Cells above triangles (and triangles on grids too fine for the 128-bit path): the
      // general exact circumsphere key.
      const uint32_t* tau = faces_.sorted_vertices(face);
      const uint32_t* points[kMaxCellSize];
      for (uint32_t i = 0; i < k_; ++i) points[i] = coords_ + size_t(tau[i]) * d_;
      sphere_face_.set(points, k_, coords_ + size_t(first_apex_[face]) * d_, d_, bits_);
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
        const uint32_t* tau = faces_.sorted_vertices(face);
        const u128 uu = squared_length(tau[0], tau[1]);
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

  // near_list(face)[place], or UINT32_MAX beyond the list: what the decoder needs. For triangles
  // with the circumcentre prior (where near_list is gather_near then circumcentre_sort), that
  // element alone is selected (circumcentre_select).
  uint32_t near_apex(uint32_t face, uint32_t place) {
    if (place == 0 && face == head_face_) return head_first_;  // delaunay_context found it
    if (!(k_ == 2 && prior_ == Prior::Circumradius && circumcentre_prior_)) {
      const auto& near = near_list(face);
      return place < near.size() ? near[place] : UINT32_MAX;
    }
    gather_near(face);
    if (place >= near_.size()) return UINT32_MAX;
    if (near_.size() == 1) return near_[0];
    return circumcentre_select<kNearCount>(circle(face), coords_, d_, near_.data(), uint32_t(near_.size()), place);
  }

  // Prior 4, for the decoder: what near_list(face) would leave in delaunay_found() and
  // tie_row(), and (for near_apex) its first entry when that is known without the whole list.
  // Triangles on narrow grids need only the keys beyond the face: the list's order puts those
  // first, its first entry is their best (or the Delaunay apex the search then finds), and the
  // tie row only looks at the first two entries when both are beyond. Other cells build the list.
  void delaunay_context(uint32_t face) {
    head_face_ = UINT32_MAX;
    if (!(k_ == 2 && circumcentre_prior_)) {
      near_list(face);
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
    const uint32_t* tau = faces_.sorted_vertices(face);
    const u128 uu = squared_length(tau[0], tau[1]);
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

  // Prior 4: the model row of the near list's first place. Quantisation (and, on meshes that
  // are not Delaunay, the mesher) moves near-cocircular apexes past each other, so the first
  // entry is wrong mostly when the second's circumcentre height is close to it: rows 0 to 4 for
  // a gap, relative to the face's longest edge, below 2^-8, 2^-6, 2^-4, 2^-2 or more; row 5
  // when the list has no two entries beyond the face. Binary64, exactly as the spec defines it.
  uint32_t tie_row() const { return tie_row_; }
  template <class Key>
  static bool beyond(const Key& key) { return !key.same_side && !key.degenerate; }
  void set_tie_row(uint32_t face, double h0, double h1) {
    const double gap = double(k_) * (h1 - h0) / std::sqrt(binary64_of(norm(face)));
    tie_row_ = gap < 0x1p-8 ? 0 : gap < 0x1p-6 ? 1 : gap < 0x1p-4 ? 2 : gap < 0x1p-2 ? 3 : 4;  // NaN: 4
  }

  // Prior 4 only: whether the last near list's face has a Delaunay apex.
  bool delaunay_found() const { return delaunay_found_; }

  // Prior 4: the Delaunay apex of face, the valid vertex beyond the face (same_side 0, not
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
    const u128 cap = norm(face) * 8;
    const double spread = face_spread(face, centre);
    bool found = first && !first->same_side && !first->degenerate;
    Key best_key, key;
    u128 bound = cap;
    if (found) best_key = *first, bound = reach(radius2(best_key), spread, cap);
    uint32_t visits = 0;
    bool improved = false;
    auto step = [&](u128 g, uint32_t v) {
      if (g >= bound || visits++ == kDelaunayVisits) return false;
      if (std::find(near_.begin(), near_.end(), v) != near_.end() || excluded(face, v)) return true;
      key_of(v, key);
      if (key.same_side || key.degenerate || (found && !less_key(key, best_key))) return true;
      best_key = key;
      found = improved = true;
      bound = reach(radius2(best_key), spread, cap);
      return true;
    };
    if (from < bound && !annulus_in_order(centre, from, bound, step))
      query_.nearest_first(centre, int64_t(k_), from, cap, step);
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
    if (!query_.ball_in_grid(centre, int64_t(k_), hi, collect) || overflow) return false;
    std::sort(keys, keys + count);
    for (uint32_t i = 0; i < count; ++i)
      if (!step(u128(keys[i] >> 32), uint32_t(keys[i]))) break;
    return true;
  }
  // sigma^2 = the mean squared distance of tau's vertices to their barycentre, exactly
  // sum_i |k t_i - S|^2 / k^3, in binary64 (within a factor 1 + 2^-50).
  double face_spread(uint32_t face, const int64_t* centre) const {
    const uint32_t* tau = faces_.sorted_vertices(face);
    u128 sum = 0;
    for (uint32_t i = 0; i < k_; ++i) sum += scaled_distance(tau[i], centre);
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

  // The mesh-quality priors of the paper's section 5, for cells of any dimension: prior 2 puts
  // the candidates w whose cell tau * w has the smallest aspect ratio first (S^k / ((k!)^2
  // vol^2), the paper's triangle ratio generalised), prior 3 those whose cell has the largest
  // volume first ("the cell volume, for faster computation"). Exact; ties keep the (G, index)
  // order (an insertion sort, stable, over at most kNearCount entries: no allocation).
  void reorder_by_shape(uint32_t face) {
    const uint32_t* tau = faces_.sorted_vertices(face);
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

  // The cell tau * w whose orientation continues the creating cell's consistently: it induces on
  // tau the opposite of the orientation the creating cell induced. (tau, w) induces (-1)^k.
  void base_tuple(uint32_t face, uint32_t w, uint32_t* out) const {
    const uint32_t* oriented = k_ == 2 ? faces_.sorted_vertices(face) : oriented_.data() + size_t(face) * k_;
    std::copy(oriented, oriented + k_, out);
    out[k_] = w;
    const int induced = (k_ & 1) ? -1 : 1;
    const int creator = (sign_[face] & 1) ? -1 : 1;
    const bool reversed = (sign_[face] >> 1) & 1;  // edges: the creating cell's order is the sorted one reversed
    if ((induced != -creator) != reversed) std::swap(out[0], out[1]);
  }

 private:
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

 public:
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
    face_centre(face, centre);
    if (!circumradius_ranges_) {
      const u128 lo = r == 0 ? 0 : threshold_ceil(v_lo);
      if (lo >= hi) return;
      query_.nearest_first(centre, int64_t(k_), lo, hi, [&](u128, uint32_t v) {
        return excluded(face, v) ? true : visit(v);
      });
      return;
    }
    radius_setup(face);
    uint32_t visits = 0;
    query_.nearest_first(centre, int64_t(k_), 0, hi, [&](u128, uint32_t v) {
      if (visits++ == kMaxRank) return false;
      if (excluded(face, v) || !radius_of(v, radius_)) return true;
      if ((r > 0 && radius_compare(radius_, v_lo) < 0) || radius_compare(radius_, v_hi) >= 0) return true;
      return visit(v);
    });
  }

  template <class Visit>
  void visit_by_distance(const uint32_t* prefix, uint32_t count, Visit&& visit) {
    int64_t centre[kMaxDimension];
    for (uint32_t a = 0; a < d_; ++a) {
      int64_t sum = 0;
      for (uint32_t i = 0; i < count; ++i) sum += coords_[size_t(prefix[i]) * d_ + a];
      centre[a] = sum;
    }
    query_.nearest_first(centre, int64_t(count), 0, ~u128(0), [&](u128, uint32_t w) {
      return std::find(prefix, prefix + count, w) != prefix + count ? true : visit(w);
    });
  }

  // floor(L16(x) / s) for an integer x (L16(0) = -2^16).
  int64_t quantised_log(u128 x) const { return floor_div(log_index(x, 16), step_); }
  // The range index's origin: range r holds the values with quantised_log = range_base + r
  // (range 0 also all below): floor(L16(N) / s) + ceil(2^16 / s), about an octave above N.
  int64_t range_base(uint32_t face) const { return quantised_log(norm(face)) + range_zero_; }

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
    const uint32_t* tau = faces_.sorted_vertices(face);
    radius_triangle_ = k_ == 2 && 2 * bits_ + bit_length(d_ - 1) <= 62;  // circumcentre_key's bound, any prior
    if (k_ == 1) {
      face_centre(face, radius_centre_);
    } else if (radius_triangle_) {
      radius_uu_ = squared_length(tau[0], tau[1]);
    } else {
      const uint32_t* points[kMaxCellSize];
      for (uint32_t i = 0; i < k_; ++i) points[i] = coords_ + size_t(tau[i]) * d_;
      radius_sphere_.set(points, k_, coords_ + size_t(first_apex_[radius_face_]) * d_, d_, bits_);
    }
  }
  // X for apex w of the face of the last radius_setup; false when the cell is degenerate.
  bool radius_of(uint32_t w, Radius& x) {
    const uint32_t* tau = faces_.sorted_vertices(radius_face_);
    const uint32_t* p = coords_ + size_t(w) * d_;
    if (k_ == 1) {
      x.g = scaled_distance(w, radius_centre_);
      x.approx = u128_to_double(x.g);
      return x.g != 0;
    }
    const double scale = 4.0 * double(k_) * double(k_);
    if (radius_triangle_) {
      x.tri = circumcentre_key(coords_ + size_t(tau[0]) * d_, coords_ + size_t(tau[1]) * d_, p,
                               coords_ + size_t(first_apex_[radius_face_]) * d_, d_, w);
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
  // the list's length and its last G stay for prior 4's search. The same face again before the
  // next attach (the decoder's near_apex after delaunay_context) finds the same list: it is
  // copied back, as the callers reorder near_.
  void gather_near(uint32_t face) {
    if (face == gathered_face_) {
      near_.assign(gathered_, gathered_ + near_kept_);
      return;
    }
    near_.clear();
    near_hi_ = threshold_ceil((range_base(face) + 1) * step_);  // range 0 of G: the ball
    face_centre(face, near_centre_);
    std::pair<u128, uint32_t>* best = near_best_;  // a member: a local array was zeroed each call
    const uint32_t* tau = faces_.sorted_vertices(face);
    const uint32_t first_apex = first_apex_[face];
    CandidateQuery::Exclusion exclusion;  // excluded(tau, first_apex, v) as data
    exclusion.vertices = tau;
    exclusion.count = k_;
    if (manifold_) exclusion.extra = first_apex, exclusion.closed = closed_.data();
    near_kept_ = query_.nearest(near_centre_, int64_t(k_), near_hi_, kNearCount, exclusion, best);
    for (uint32_t i = 0; i < near_kept_; ++i) near_.push_back(gathered_[i] = best[i].second);
    near_last_g_ = near_kept_ ? best[near_kept_ - 1].first : 0;
    gathered_face_ = face;
  }
  // A triangle face's circumcentre prior: its edge and the apex of its existing triangle.
  CircumcentreFace circle(uint32_t face) const {
    const uint32_t* tau = faces_.sorted_vertices(face);
    CircumcentreFace c;
    c.set(coords_ + size_t(tau[0]) * d_, coords_ + size_t(tau[1]) * d_, coords_ + size_t(first_apex_[face]) * d_, d_,
          circumcentre_narrow64_);
    return c;
  }

 private:
  void face_centre(uint32_t face, int64_t* centre) const {
    const uint32_t* tau = faces_.sorted_vertices(face);
    if (k_ == 2 && d_ == 3) {  // an edge in 3D, unrolled
      const uint32_t *p = coords_ + size_t(tau[0]) * 3, *q = coords_ + size_t(tau[1]) * 3;
      for (uint32_t a = 0; a < 3; ++a) centre[a] = int64_t(p[a]) + q[a];
      return;
    }
    for (uint32_t a = 0; a < d_; ++a) {
      int64_t s = 0;
      for (uint32_t i = 0; i < k_; ++i) s += coords_[size_t(tau[i]) * d_ + a];
      centre[a] = s;
    }
  }
  u128 scaled_distance(uint32_t v, const int64_t* centre) const {
    if (scaled_narrow_) {  // every |k x - centre| < k 2^bits: the sum fits 64 bits (see the constructor)
      uint64_t s = 0;
      for (uint32_t a = 0; a < d_; ++a) {
        const int64_t t = int64_t(k_) * int64_t(coords_[size_t(v) * d_ + a]) - centre[a];
        s += uint64_t(t) * uint64_t(t);
      }
      return s;
    }
    u128 s = 0;
    for (uint32_t a = 0; a < d_; ++a) {
      const int64_t t = int64_t(k_) * int64_t(coords_[size_t(v) * d_ + a]) - centre[a];
      const uint64_t u = uint64_t(t < 0 ? -t : t);
      s += u128(u) * u;
    }
    return s;
  }
  // Coordinates are below 2^30 (kMaxBits) on at most 16 axes: each t^2 < 2^60, the sum < 2^64.
  u128 squared_length(uint32_t u, uint32_t v) const {
    static_assert(kMaxBits <= 30 && kMaxDimension <= 16, "64-bit squared lengths");
    uint64_t s = 0;
    for (uint32_t a = 0; a < d_; ++a) {
      const int64_t t = int64_t(coords_[size_t(u) * d_ + a]) - int64_t(coords_[size_t(v) * d_ + a]);
      s += uint64_t(t) * uint64_t(t);
    }
    return s;
  }
  u128 longest_edge(const uint32_t* tau) const {
    if (k_ == 2) return squared_length(tau[0], tau[1]);  // an edge: itself
    u128 best = 0;
    for (uint32_t i = 0; i < k_; ++i)
      for (uint32_t j = i + 1; j < k_; ++j) best = std::max(best, squared_length(tau[i], tau[j]));
    return best;
  }
  // The range's normalisation: k^2 times tau's largest squared edge (1 for a vertex face).
  // A popped face asks for it several times (its range 0, the search's cap, the tie row): the
  // last face's value is kept.
  u128 norm(uint32_t face) const {
    if (k_ == 1) return 1;
    if (face != norm_face_) {
      norm_face_ = face;
      norm_ = u128(k_) * k_ * std::max<u128>(longest_edge(faces_.sorted_vertices(face)), 1);
    }
    return norm_;
  }
  uint64_t face_key(const uint32_t* sorted) const { return k_ == 1 ? 0 : monotone_key(longest_edge(sorted)); }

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
  bool manifold_;
  FaceTable faces_;
  std::vector<uint8_t> cells_on_face_;  // manifold prior only: 1 or 2
  std::vector<uint32_t> first_apex_;    // the apex of the cell that created the face
  // Manifold prior only, a bit per vertex (bit v % 8 of byte v / 8): in a cell, and no face with
  // one cell (used, and open_faces_ 0). Only a cell's vertices change either, so attach updates
  // it for them.
  std::vector<uint8_t> closed_;
  std::vector<uint32_t> open_faces_;    // manifold prior only, per vertex: faces with one cell
  // Per face: its vertices in the creating cell's order (not for edges), and that cell's sign
  // (bit 0) and, for edges, whether that order is the sorted one reversed (bit 1).
  std::vector<uint32_t> oriented_;
  std::vector<uint8_t> sign_;
  FrontQueue queue_;
  CandidateQuery query_;
  std::vector<uint32_t> near_;
  bool circumcentre_prior_ = false;  // the triangle fast path applies
  bool scaled_narrow_ = false;  // scaled_distance's sums fit 64 bits
  bool circumcentre_narrow64_ = false;  // and its keys fit 64-bit products (CircumcentreFace::set)
  bool sphere_order_ = false;        // prior 1 or 4: the near list in circumsphere order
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
  mutable uint32_t norm_face_ = UINT32_MAX;  // norm()'s last face and its value
  mutable u128 norm_ = 0;
  uint32_t tie_row_ = kTieRows - 1;
  Prior prior_ = Prior::Circumradius;
  ExactRational shape_keys_[kNearCount];  // reorder_by_shape's keys
  CircumsphereFace sphere_face_;
  std::vector<CircumsphereKey> sphere_keys_;
};

// The range byte (and step) of method 0's header: bit 7 set for circumradius ranges; then either
// m in {0, 1, 2} (the step 2^(16 - m): every stream before these kinds), or 0x40 and the step s
// as a varint after the byte. (Method 1 packs the same choices into its flags byte.)
// Method 1's flags byte (and step): bit 0 topology, bits 1-3 prior, bits 4-5 the range precision
// m in {0, 1, 2} or 3 for a step s as a varint after the byte, bit 6 zero, bit 7 circumradius
// ranges. (The same choices as the range byte above, in four bits.)
void write_packed_flags(ByteWriter& w, const ConnectivityOptions& options, bool manifold) {
  const uint32_t s = range_step_of(options), kind = options.range_kind == RangeKind::Circumradius ? 1 : 0;
  uint32_t code = 3;
  for (uint32_t m = 0; m <= 2; ++m)
    if (s == uint32_t(kOctave >> m)) code = m;
  w.u8(uint8_t((manifold ? 1 : 0) | (uint32_t(options.prior) << 1) | (code << 4) | (kind << 7)));
  if (code == 3) w.varint(s);
}
// The range byte that method 1's flags stand for (bit 6 set when they are malformed).
uint32_t range_byte_of_flags(uint32_t flags) {
  const uint32_t code = (flags >> 4) & 3;
  return (flags & 0x80) | (code == 3 ? kRangeExplicitStep : code) | ((flags & 0x40) ? 0x7F : 0);
}

// Fills options' range fields from the header; an error text, or empty.
std::string read_range_header(uint32_t byte, uint64_t step, ConnectivityOptions& options) {
  const uint32_t low = byte & 0x7F;
  options.range_kind = (byte & kRangeCircumradius) ? RangeKind::Circumradius : RangeKind::Distance;
  if (low == kRangeExplicitStep) {
    if (step < 1 || step > kMaxRangeStep)
      return "range step " + std::to_string(step) + " (1 .. " + std::to_string(kMaxRangeStep) + ")";
    options.range_step = uint32_t(step);
  } else if (low <= 2) {
    options.range_precision = low;
  } else {
    return "range precision " + std::to_string(byte);
  }
  return {};
}

bool has_repeated_vertex(const uint32_t* cell, uint32_t size) {
  for (uint32_t i = 0; i < size; ++i)
    for (uint32_t j = i + 1; j < size; ++j)
      if (cell[i] == cell[j]) return true;
  return false;
}

}  // namespace

namespace {

// The encoder's view of the input: regular cells (distinct vertices), the irregular rest, and
// for every face the regular cells that contain it.
struct Incidence {
  std::vector<uint32_t> regular, irregular;
  FaceTable faces;
  std::vector<uint32_t> offsets, incident;
  std::vector<std::pair<uint32_t, uint32_t>> seed_order;  // (smallest vertex, regular cell)
  bool at_most_two = true;                                 // no face in more than two cells
};

void build_incidence(const uint32_t* cells, size_t cell_count, uint32_t cell_size, Incidence& in) {
  const uint32_t k = cell_size - 1;
  for (uint32_t c = 0; c < cell_count; ++c)
    (has_repeated_vertex(cells + size_t(c) * cell_size, cell_size) ? in.irregular : in.regular).push_back(c);
  in.faces.reset(k, in.regular.size() * cell_size / 2 + 16);
  std::vector<uint32_t> face_of(in.regular.size() * cell_size);
  uint32_t face[kMaxCellSize], sorted[kMaxCellSize];
  for (size_t r = 0; r < in.regular.size(); ++r) {
    const uint32_t* cell = cells + size_t(in.regular[r]) * cell_size;
    for (uint32_t i = 0; i <= k; ++i) {
      for (uint32_t j = 0, o = 0; j <= k; ++j)
        if (j != i) face[o++] = cell[j];
      bool created;
      face_of[r * cell_size + i] = in.faces.find_or_insert(face, sorted, created);
    }
  }
  in.offsets.assign(in.faces.size() + 1, 0);
  in.incident.resize(face_of.size());
  for (uint32_t f : face_of) ++in.offsets[f + 1];
  for (size_t f = 0; f < in.faces.size(); ++f) {
    in.at_most_two &= in.offsets[f + 1] <= 2;
    in.offsets[f + 1] += in.offsets[f];
  }
  std::vector<uint32_t> fill(in.offsets.begin(), in.offsets.end() - 1);
  for (size_t e = 0; e < face_of.size(); ++e) in.incident[fill[face_of[e]]++] = uint32_t(e / cell_size);
  in.seed_order.resize(in.regular.size());
  for (size_t r = 0; r < in.regular.size(); ++r) {
    const uint32_t* cell = cells + size_t(in.regular[r]) * cell_size;
    in.seed_order[r] = {*std::min_element(cell, cell + cell_size), uint32_t(r)};
  }
  std::sort(in.seed_order.begin(), in.seed_order.end());
}

// One encoding pass. With the manifold prior it returns false as soon as the input turns out
// not to satisfy it (a face with a third cell, or an apex that the prior filters out).
bool encode_pass(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                 uint32_t cell_size, const uint32_t* cells, const Incidence& in, const ConnectivityOptions& options,
                 bool manifold, uint32_t method, std::vector<uint8_t>& coded_bytes, std::vector<uint8_t>& raw_bytes,
                 std::vector<uint32_t>* decoded_cells) {
  const uint32_t k = cell_size - 1;
  const uint32_t index_bits = bit_length(vertex_count > 0 ? vertex_count - 1 : 0);
  RangeEncoder enc(coded_bytes);
  RawBitWriter raw;
  Models models;
  const bool packed = method == kMethodPacked;
  auto put_index = [&](uint32_t v) {
    if (!packed) raw.put_bits(v, index_bits);
    else if (index_bits > 0) enc.encode_bypass(v, index_bits);
  };
  if (packed) encode_exp_golomb(enc, models.counts, uint32_t(in.irregular.size()));
  // decoded_cells gets what the decoder will output, in its order: the irregular cells, then
  // each seed and each attached tuple.
  if (decoded_cells) decoded_cells->clear();
  auto emit = [&](const uint32_t* cell) {
    if (decoded_cells) decoded_cells->insert(decoded_cells->end(), cell, cell + cell_size);
  };
  for (uint32_t c : in.irregular) {
    for (uint32_t j = 0; j < cell_size; ++j) put_index(cells[size_t(c) * cell_size + j]);
    emit(cells + size_t(c) * cell_size);
  }

  Front front(grid, grid_coords, vertex_count, cell_size, options, manifold, in.regular.size());
  std::vector<uint8_t> coded(in.regular.size(), 0);
  size_t remaining = in.regular.size(), next_seed = 0;
  struct Pending {
    uint32_t near;  // place in the near list, kNearCount when not in it
    int64_t range;  // when not in it: the range (or kRawApex) and rank
    uint32_t rank, cell, apex;
  };
  std::vector<Pending> pending;
  uint32_t tuple[kMaxCellSize];
  // The end marker's context row: prior 4 asks whether the face has a Delaunay apex.
  const bool delaunay = options.prior == Prior::Delaunay && k >= 2;
  auto another_row = [&](uint32_t f) -> uint32_t {
    if (!delaunay) return 0;
    front.near_list(f);
    return front.delaunay_found() ? 1 : 0;
  };
  uint32_t previous_first = 0;
  while (remaining > 0) {
    while (coded[in.seed_order[next_seed].second]) ++next_seed;
    const uint32_t seed = in.seed_order[next_seed].second;
    const uint32_t* seed_cell = cells + size_t(in.regular[seed]) * cell_size;
    std::copy(seed_cell, seed_cell + cell_size, tuple);
    if (!packed) {
      for (uint32_t j = 0; j < cell_size; ++j) raw.put_bits(seed_cell[j], index_bits);
    } else {
      // The smallest vertex first (seeds come in increasing order of it: an increment), then
      // each next vertex the one of least rank by distance from the ones before.
      std::iter_swap(tuple, std::min_element(tuple, tuple + cell_size));
      encode_exp_golomb(enc, models.seed_first, tuple[0] - previous_first);
      previous_first = tuple[0];
      for (uint32_t i = 1; i < cell_size; ++i) {
        uint32_t best = i, best_rank = kMaxRank;
        for (uint32_t j = i; j < cell_size; ++j) {
          const uint32_t rank = front.seed_rank(tuple, i, tuple[j]);
          if (rank < best_rank) best = j, best_rank = rank;
        }
        std::swap(tuple[i], tuple[best]);
        if (best_rank < kMaxRank - 1) {
          encode_exp_golomb(enc, models.seed_rank, best_rank);
        } else {
          encode_exp_golomb(enc, models.seed_rank, kMaxRank - 1);  // the escape: a raw index
          put_index(tuple[i]);
        }
      }
      const uint32_t flip = permutation_parity(seed_cell, tuple, cell_size);
      enc.encode_bypass(flip, 1);
      if (flip) std::swap(tuple[0], tuple[1]);
    }
    coded[seed] = 1;
    --remaining;
    emit(tuple);
    front.attach(tuple);
    while (remaining > 0 && !front.empty()) {
      const uint32_t f = front.pop();
      if (front.complete(f)) continue;
      const uint32_t sf = in.faces.find_sorted(front.sorted_vertices(f));
      pending.clear();
      if (sf != UINT32_MAX) {
        const uint32_t* tau = front.sorted_vertices(f);
        for (uint32_t e = in.offsets[sf]; e < in.offsets[sf + 1]; ++e) {
          const uint32_t r = in.incident[e];
          if (coded[r]) continue;
          const uint32_t* cell = cells + size_t(in.regular[r]) * cell_size;
          uint32_t apex = cell[0];
          for (uint32_t j = 0; j < cell_size; ++j)
            if (!std::binary_search(tau, tau + k, cell[j])) apex = cell[j];
          if (front.excluded(f, apex)) return false;  // filtered out by the manifold prior
          const auto& near = front.near_list(f);
          const auto in_near = std::find(near.begin(), near.end(), apex);
          if (in_near != near.end()) {
            const uint32_t place = uint32_t(in_near - near.begin());
            pending.push_back({place, 0, 0, r, apex});
            continue;
          }
          const int64_t range = front.range_of(f, apex);
          const uint32_t rank = front.rank_of(f, range, apex);
          if (rank >= kMaxRank)  // a crowded range: the raw index instead
            pending.push_back({kNearCount, kRawApex, 0, r, apex});
          else
            pending.push_back({kNearCount, range, rank, r, apex});
        }
        std::sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
          if (a.near != b.near) return a.near < b.near;
          if (a.range != b.range) return a.range < b.range;
          return a.rank != b.rank ? a.rank < b.rank : a.cell < b.cell;
        });
      }
      if (manifold && pending.size() > 1) return false;
      uint32_t count = 0;
      for (const Pending& p : pending) {
        enc.encode(models.another[another_row(f)][std::min(count, 2u)], 1);
        const uint32_t tie = delaunay ? front.tie_row() : 0;  // another_row(f) built f's near list
        for (uint32_t i = 0; i < kNearCount; ++i) {
          enc.encode(i == 0 && delaunay ? models.near_first[tie] : models.near[i], i < p.near);
          if (i >= p.near) break;
        }
        if (p.near == kNearCount) {
          encode_range(enc, models, p.range);
          if (p.range == kRawApex)
            put_index(p.apex);
          else
            encode_exp_golomb(enc, models.rank, p.rank);
        }
        front.base_tuple(f, p.apex, tuple);
        const uint32_t flip = permutation_parity(cells + size_t(in.regular[p.cell]) * cell_size, tuple, cell_size);
        enc.encode(models.orientation, flip);
        if (flip) std::swap(tuple[0], tuple[1]);
        emit(tuple);
        front.attach(tuple);
        coded[p.cell] = 1;
        --remaining;
        ++count;
        if (remaining == 0) break;
      }
      // The end marker; with the manifold prior a face takes one cell at most, and the marker
      // only follows an empty face: it is the paper's boundary flag.
      if (remaining > 0 && !(manifold && count == 1)) enc.encode(models.another[another_row(f)][std::min(count, 2u)], 0);
    }
  }
  if (packed) enc.finish_short();
  else enc.finish();
  raw_bytes = raw.finish();
  return true;
}

}  // namespace

void connectivity_range_probe(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                              uint32_t cell_size, const ConnectivityOptions& options, const uint32_t* cell,
                              uint32_t omitted, int64_t range, std::vector<uint32_t>& candidates,
                              std::vector<int64_t>& ranges) {
  Front front(grid, grid_coords, vertex_count, cell_size, options, false, 1);
  front.attach(cell);  // faces 0 .. k in order: face `omitted` lacks cell[omitted]
  candidates.clear();
  front.visit_range(omitted, range, [&](uint32_t v) {
    candidates.push_back(v);
    return true;
  });
  ranges.assign(vertex_count, kRawApex);
  for (uint32_t v = 0; v < vertex_count; ++v)
    if (!front.excluded(omitted, v)) ranges[v] = front.range_of(omitted, v);
}

uint32_t range_step_of(const ConnectivityOptions& options) {
  if (options.range_step != 0) return options.range_step <= kMaxRangeStep ? options.range_step : 0;
  return options.range_precision <= 16 ? uint32_t(kOctave >> options.range_precision) : 0;
}

void connectivity_encode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                         uint32_t cell_size, const uint32_t* cells, size_t cell_count,
                         const ConnectivityOptions& options, std::vector<uint8_t>& out,
                         std::vector<uint32_t>* decoded_cells) {
  Incidence in;
  build_incidence(cells, cell_count, cell_size, in);
  std::vector<uint8_t> coded_bytes, raw_bytes;
  bool manifold = in.at_most_two;
  const uint32_t method = kMethodPacked;
  if (manifold && !encode_pass(grid, grid_coords, vertex_count, cell_size, cells, in, options, true, method,
                               coded_bytes, raw_bytes, decoded_cells)) {
    manifold = false;
    coded_bytes.clear();
  }
  if (!manifold)
    encode_pass(grid, grid_coords, vertex_count, cell_size, cells, in, options, false, method, coded_bytes,
                raw_bytes, decoded_cells);
  ByteWriter w(out);
  w.u8(uint8_t(method));
  w.u8(uint8_t(cell_size));
  w.varint(cell_count);
  write_packed_flags(w, options, manifold);
  w.bytes(coded_bytes.data(), coded_bytes.size());
}

namespace {

// Where connectivity_decode puts the cells: make_room(n) for the header's n indices (false: no
// room), then append(p, m) as cells are decoded (n in all at most). A vector grows only with the
// cells decoded: a hostile header's count costs reserved memory, not written memory.
struct VectorCells {
  std::vector<uint32_t>& cells;
  bool make_room(size_t n) {
    cells.reserve(n);
    return true;
  }
  void append(const uint32_t* p, size_t m) { gencode::append(cells, p, m); }
};
struct BufferCells {
  uint32_t* cells;
  size_t capacity, used = 0;
  bool make_room(size_t n) const { return n <= capacity; }
  void append(const uint32_t* p, size_t m) {
    std::copy(p, p + m, cells + used);
    used += m;
  }
};

template <class Cells>
Status decode_cells(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count, const uint8_t* data,
                    size_t size, const Limits& limits, uint32_t& cell_size, Cells& cells) {
  ByteReader r(data, size);
  const uint32_t method = r.u8();
  cell_size = r.u8();
  const uint64_t cell_count = r.varint();
  if (method != kMethodAdvancingFront && method != kMethodPacked && !r.failed())
    return Status::failure("connectivity section: unknown method " + std::to_string(method));
  const bool packed = method == kMethodPacked;
  uint32_t precision = 0, topology = 0, prior = 0;
  uint64_t irregular = 0, coded_size = 0, step = 0;
  if (packed) {
    const uint32_t flags = r.u8();
    topology = flags & 1;
    prior = (flags >> 1) & 7;
    precision = range_byte_of_flags(flags);
    if ((precision & 0x7F) == kRangeExplicitStep) step = r.varint();
    coded_size = r.remaining();
  } else {
    precision = r.u8();
    if ((precision & 0x7F) == kRangeExplicitStep) step = r.varint();
    topology = r.u8();
    prior = r.u8();
    irregular = r.varint();
    coded_size = r.varint();
  }
  if (r.failed()) return Status::failure("connectivity section: truncated header");
  if (cell_size < 2 || cell_size > kMaxCellSize || cell_size - 1 > grid.dimension)
    return Status::failure("connectivity section: cells of " + std::to_string(cell_size) +
                           " vertices in dimension " + std::to_string(grid.dimension));
  ConnectivityOptions options;
  options.prior = Prior(prior);  // checked below, before it is used
  const std::string range_error = read_range_header(precision, step, options);
  if (!range_error.empty()) return Status::failure("connectivity section: " + range_error);
  if (topology > 1) return Status::failure("connectivity section: unknown topology " + std::to_string(topology));
  const bool manifold = topology == 1;
  if (prior > 4) return Status::failure("connectivity section: unknown prior " + std::to_string(prior));
  if (cell_count > limits.max_cells || cell_count > limits.max_cells_per_byte * (uint64_t(size) + 1))
    return Status::failure("connectivity section: " + std::to_string(cell_count) +
                           " cells exceed the decoder's limits");
  if (cell_count > 0 && vertex_count == 0) return Status::failure("connectivity section: cells without vertices");
  if (coded_size > r.remaining()) return Status::failure("connectivity section: the coded part is larger than the section");
  const uint8_t* coded = data + r.position();
  RangeDecoder dec(coded, size_t(coded_size), packed ? kVirtualZeros : 0);
  RawBitReader raw(coded + coded_size, r.remaining() - size_t(coded_size));
  const uint32_t index_bits = bit_length(vertex_count > 0 ? vertex_count - 1 : 0);
  Models models;
  if (packed) {
    uint32_t count = 0;
    if (!decode_exp_golomb(dec, models.counts, uint32_t(std::min<uint64_t>(cell_count, UINT32_MAX)), count))
      return Status::failure("connectivity section: more irregular cells than cells");
    irregular = count;
  }
  if (irregular > cell_count) return Status::failure("connectivity section: more irregular cells than cells");
  if (!cells.make_room(size_t(cell_count) * cell_size))
    return Status::failure("connectivity section: " + std::to_string(cell_count) + " cells exceed the output");

  auto read_index = [&](uint32_t& v) {
    if (packed) {
      v = index_bits > 0 ? dec.decode_bypass(index_bits) : 0;
      return v < vertex_count && !dec.overrun();
    }
    v = raw.get_bits(index_bits);
    return v < vertex_count && !raw.overrun();
  };
  for (uint64_t c = 0; c < irregular; ++c)
    for (uint32_t j = 0; j < cell_size; ++j) {
      uint32_t v;
      if (!read_index(v)) return Status::failure("connectivity section: bad or truncated irregular cell");
      cells.append(&v, 1);
    }

  Front front(grid, grid_coords, vertex_count, cell_size, options, manifold,
              size_t(cell_count - irregular));
  const bool delaunay = options.prior == Prior::Delaunay && cell_size >= 3;
  uint64_t remaining = cell_count - irregular;
  uint32_t tuple[kMaxCellSize];
  uint32_t previous_first = 0;
  while (remaining > 0) {
    if (!packed) {
      for (uint32_t j = 0; j < cell_size; ++j)
        if (!read_index(tuple[j])) return Status::failure("connectivity section: bad or truncated seed cell");
    } else {
      uint32_t step = 0;
      if (!decode_exp_golomb(dec, models.seed_first, uint32_t(vertex_count - 1 - previous_first), step))
        return Status::failure("connectivity section: a seed vertex beyond the vertices");
      tuple[0] = previous_first += step;
      for (uint32_t i = 1; i < cell_size; ++i) {
        uint32_t rank = 0;
        if (!decode_exp_golomb(dec, models.seed_rank, kMaxRank - 1, rank))
          return Status::failure("connectivity section: a seed rank out of bounds");
        if (rank == kMaxRank - 1) {
          if (!read_index(tuple[i])) return Status::failure("connectivity section: bad or truncated seed cell");
        } else if ((tuple[i] = front.seed_vertex(tuple, i, rank)) == UINT32_MAX) {
          return Status::failure("connectivity section: a seed rank beyond the vertices");
        }
      }
      if (dec.decode_bypass(1)) std::swap(tuple[0], tuple[1]);
      if (dec.overrun()) return Status::failure("connectivity section is truncated");
    }
    if (has_repeated_vertex(tuple, cell_size)) return Status::failure("connectivity section: seed cell repeats a vertex");
    cells.append(tuple, cell_size);
    --remaining;
    front.attach(tuple);
    while (remaining > 0 && !front.empty()) {
      const uint32_t f = front.pop();
      if (front.complete(f)) continue;
      for (uint32_t count = 0; remaining > 0 && !(manifold && count == 1); ++count) {
        // Prior 4 needs the near list first: whether it found a Delaunay apex is the end
        // marker's context. The others build it only for an apex in it.
        if (delaunay) front.delaunay_context(f);
        const uint32_t row = delaunay && front.delaunay_found() ? 1 : 0;
        if (!dec.decode(models.another[row][std::min(count, 2u)])) break;
        uint32_t place = 0, apex = 0;
        if (delaunay && dec.decode(models.near_first[front.tie_row()])) {
          ++place;
          while (place < kNearCount && dec.decode(models.near[place])) ++place;
        } else if (!delaunay) {
          while (place < kNearCount && dec.decode(models.near[place])) ++place;
        }
        if (place < kNearCount) {
          apex = front.near_apex(f, place);
          if (apex == UINT32_MAX) return Status::failure("connectivity section: a place beyond the near list");
        } else {
          int64_t range = 0;
          uint32_t rank = 0;
          if (!decode_range(dec, models, range))
            return Status::failure("connectivity section: range index out of bounds");
          if (range == kRawApex) {
            if (!read_index(apex) || front.excluded(f, apex))
              return Status::failure("connectivity section: a bad raw apex");
          } else {
            if (!decode_exp_golomb(dec, models.rank, kMaxRank - 1, rank) ||
                (apex = front.ranked_candidate(f, range, rank)) == UINT32_MAX)
              return Status::failure("connectivity section: an apex rank beyond its candidates");
          }
        }
        front.base_tuple(f, apex, tuple);
        if (dec.decode(models.orientation)) std::swap(tuple[0], tuple[1]);
        if (dec.overrun()) return Status::failure("connectivity section is truncated");
        cells.append(tuple, cell_size);
        front.attach(tuple);
        --remaining;
      }
    }
  }
  if (dec.overrun() || raw.overrun()) return Status::failure("connectivity section is truncated");
  if (raw.bytes_used() != raw.size())
    return Status::failure("connectivity section: unused bytes after the raw bits");
  if (packed && !dec.consumed_all()) return Status::failure("connectivity section: unused bytes after the coded part");
  return Status::success();
}

}  // namespace

Status connectivity_decode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                           const uint8_t* data, size_t size, const Limits& limits, uint32_t& cell_size,
                           std::vector<uint32_t>& cells) {
  cells.clear();
  VectorCells into{cells};
  const Status st = decode_cells(grid, grid_coords, vertex_count, data, size, limits, cell_size, into);
  if (!st) cells.clear();
  return st;
}

Status connectivity_decode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                           const uint8_t* data, size_t size, const Limits& limits, uint32_t& cell_size,
                           uint32_t* cells, size_t capacity) {
  BufferCells into{cells, capacity};
  return decode_cells(grid, grid_coords, vertex_count, data, size, limits, cell_size, into);
}

}  // namespace gencode
