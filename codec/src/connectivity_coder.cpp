// ConnectivityCoder: Lewiner et al., GEncode (2006), Algorithms 1 (gencode) and 2 (gdecode).
//
// Stream order (the spec's "Connectivity section" gives every field): the cells with a repeated
// vertex (not simplices: no face structure) raw; then, component by component, a seed cell's
// vertices raw, and the advancing front: the front face tau of largest key pops; for each
// uncoded cell tau * w incident to tau: a 1 ("another cell"), w's place in tau's near list (or,
// past it, the range index of w and its rank in that range), and an orientation flag; then a 0
// (with the manifold prior, only for a face left without its second cell: a boundary flag).
// Once every cell is coded nothing more is written.
//
// Every geometric decision is exact integer arithmetic on grid coordinates: G(tau, w) =
// |k w - sum(tau)|^2 (k^2 times the squared distance to the barycentre) in 128 bits, the
// range index a fixed-point log2 of G over k^2 times tau's largest squared edge length.
#include "connectivity_coder.h"

#include <algorithm>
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
constexpr uint8_t kMethodAdvancingFront = 0;
constexpr int64_t kMaxRangeDelta = int64_t(1) << 20;  // |range index| beyond this is corrupt
// Ranks in a range are below this (normative): it bounds the decoder's work per cell. The
// encoder names an apex of a larger rank by its raw index instead.
constexpr uint32_t kMaxRank = 4096;
// The near list: the kNearCount valid candidates nearest to the face's barycentre, ordered by
// the prior. Most apexes are in it (first, for a good prior), and then cost neither range nor
// rank: only their place in the list.
constexpr uint32_t kNearCount = 8;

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

// The values x with log_index(x, m) == j: [lo, hi), empty when lo == hi.
void log_interval(int64_t j, uint32_t m, u128& lo, u128& hi) {
  lo = hi = 0;
  if (j < 0) {
    if (j == -(int64_t(1) << m)) hi = 1;  // x = 0
    return;
  }
  const int64_t e = j >> m, f = j & ((int64_t(1) << m) - 1);
  if (e > 120) return;  // beyond any distance of the grid
  const u128 v = (u128(1) << m) + u128(f);
  if (e >= int64_t(m)) {
    lo = v << (e - m);
    hi = (v + 1) << (e - m);
  } else {
    const uint32_t s = m - uint32_t(e);
    if (v & ((u128(1) << s) - 1)) return;
    lo = v >> s;
    hi = lo + 1;
  }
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
  BitModel another[3];  // [cells already coded on this face: 0, 1, 2+]
  BitModel near[kNearCount];  // unary place in the near list, kNearCount = not in it
  BitModel range_tree[kRangeSymbols];
  BitModel range_escape[kExpGolombContexts];
  BitModel rank[kExpGolombContexts];
  BitModel orientation;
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
      : coords_(coords), d_(grid.dimension), k_(cell_size - 1), m_(options.range_precision), manifold_(manifold) {
    // A closed manifold has (k + 1) / 2 faces a cell; boundaries add some (a 10^6-triangle
    // height field about 0.1%): 1/16 more, so that the face arrays are not copied when full.
    const size_t expected_faces = expected_cells * (k_ + 1) / 2 + expected_cells / 16 + 16;
    faces_.reset(k_, expected_faces);
    oriented_.reserve(expected_faces * k_);
    sign_.reserve(expected_faces);
    first_apex_.reserve(expected_faces);
    if (manifold_) cells_on_face_.reserve(expected_faces);
    query_.build(coords, n, d_, grid.bits);
    prior_ = options.prior;
    circumcentre_prior_ = options.prior == 1 && 2 * grid.bits + bit_length(d_ - 1) <= 62;
    if (manifold_) {
      used_.assign(n, 0);
      open_faces_.assign(n, 0);
    }
  }

  // Adds a decoded cell: its faces not met before join the front, in tuple order. For the
  // manifold prior it also counts each face's cells and each vertex's one-sided faces.
  void attach(const uint32_t* cell) {
    uint32_t faces[kMaxCellSize][kMaxCellSize], sorted_faces[kMaxCellSize][kMaxCellSize];
    uint64_t hashes[kMaxCellSize];
    for (uint32_t i = 0; i <= k_; ++i) {
      if (k_ == 2) {  // triangles: the edge opposite cell[i], unrolled
        faces[i][0] = cell[i == 0 ? 1 : 0];
        faces[i][1] = cell[i == 2 ? 1 : 2];
      } else {
        for (uint32_t j = 0, o = 0; j <= k_; ++j)
          if (j != i) faces[i][o++] = cell[j];
      }
      hashes[i] = faces_.prepare(faces[i], sorted_faces[i]);
    }
    for (uint32_t i = 0; i <= k_; ++i) {
      const uint32_t* face = faces[i];
      const uint32_t* sorted = sorted_faces[i];
      bool created = false;
      const uint32_t id = faces_.find_or_insert_sorted(sorted, hashes[i], created);
      if (!created) {
        if (manifold_ && cells_on_face_[id] == 1)
          for (uint32_t j = 0; j < k_; ++j) --open_faces_[sorted[j]];
        if (manifold_ && cells_on_face_[id] < 3) ++cells_on_face_[id];  // 3: more than a manifold allows
        continue;
      }
      append(oriented_, face, k_);
      sign_.push_back(uint8_t(i & 1));
      first_apex_.push_back(cell[i]);
      if (manifold_) {
        cells_on_face_.push_back(1);
        for (uint32_t j = 0; j < k_; ++j) ++open_faces_[sorted[j]];
      }
      queue_.push(face_key(sorted), id);
    }
    if (manifold_)
      for (uint32_t j = 0; j <= k_; ++j) used_[cell[j]] = 1;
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
    return manifold_ && (w == first_apex || (used_[w] && open_faces_[w] == 0));
  }

  // Manifold prior: a face with two cells is complete and is skipped without a symbol.
  bool complete(uint32_t face) const { return manifold_ && cells_on_face_[face] >= 2; }

  bool empty() const { return queue_.empty(); }
  uint32_t pop() { return queue_.pop(); }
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
    const int64_t r = log_index(g, m_) - log_index(norm(face), m_) - (int64_t(1) << m_);
    return r > 0 ? r : 0;
  }

  // The near list of face: the first kNearCount valid candidates of range 0 (the ball) by
  // (G, index), reordered by the prior (the signed circumradius for triangles, else G itself).
  const std::vector<uint32_t>& near_list(uint32_t face) {
    gather_near(face);
    if (k_ >= 2 && prior_ == 1 && near_.size() > 1 && !(k_ == 2 && circumcentre_prior_)) {
      // Cells above triangles (and triangles on grids too fine for the 128-bit path): the
      // general exact circumsphere key.
      const uint32_t* tau = faces_.sorted_vertices(face);
      const uint32_t* points[kMaxCellSize];
      for (uint32_t i = 0; i < k_; ++i) points[i] = coords_ + size_t(tau[i]) * d_;
      sphere_face_.set(points, k_, coords_ + size_t(first_apex_[face]) * d_, d_);
      sphere_keys_.clear();
      for (uint32_t v : near_) sphere_keys_.push_back(sphere_face_.key(coords_ + size_t(v) * d_, v));
      std::sort(sphere_keys_.begin(), sphere_keys_.end(), circumsphere_less);
      for (size_t i = 0; i < near_.size(); ++i) near_[i] = sphere_keys_[i].vertex;
    }
    if (prior_ >= 2 && near_.size() > 1) reorder_by_shape(face);
    if (k_ == 2 && circumcentre_prior_ && near_.size() > 1)
      circumcentre_sort<kNearCount>(circle(face), coords_, d_, near_.data(), uint32_t(near_.size()));
    return near_;
  }

  // near_list(face)[place], or UINT32_MAX beyond the list: what the decoder needs. For triangles
  // with the circumcentre prior (where near_list is gather_near then circumcentre_sort), that
  // element alone is selected (circumcentre_select).
  uint32_t near_apex(uint32_t face, uint32_t place) {
    if (!(k_ == 2 && prior_ == 1 && circumcentre_prior_)) {
      const auto& near = near_list(face);
      return place < near.size() ? near[place] : UINT32_MAX;
    }
    gather_near(face);
    if (place >= near_.size()) return UINT32_MAX;
    if (near_.size() == 1) return near_[0];
    return circumcentre_select<kNearCount>(circle(face), coords_, d_, near_.data(), uint32_t(near_.size()), place);
  }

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
      if (prior_ == 2) shape_keys_[i] = aspect_ratio(points, k_, d_);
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
    uint32_t found = UINT32_MAX, seen = 0;
    visit_range(face, r, [&](uint32_t v) {
      if (seen++ == rank) found = v;
      return found == UINT32_MAX;
    });
    return found;
  }

  // The rank of apex in its range r, or kMaxRank when it is kMaxRank or more.
  uint32_t rank_of(uint32_t face, int64_t r, uint32_t apex) {
    uint32_t rank = 0;
    bool found = false;
    visit_range(face, r, [&](uint32_t v) {
      if (v == apex) return !(found = true);
      return ++rank < kMaxRank;
    });
    return found ? rank : kMaxRank;
  }
  // The cell tau * w whose orientation continues the creating cell's consistently: it induces on
  // tau the opposite of the orientation the creating cell induced. (tau, w) induces (-1)^k.
  void base_tuple(uint32_t face, uint32_t w, uint32_t* out) const {
    std::copy(oriented_.data() + size_t(face) * k_, oriented_.data() + size_t(face + 1) * k_, out);
    out[k_] = w;
    const int induced = (k_ & 1) ? -1 : 1;
    const int creator = sign_[face] ? -1 : 1;
    if (induced != -creator) std::swap(out[0], out[1]);
  }

 private:
  template <class Visit>
  void visit_range(uint32_t face, int64_t r, Visit&& visit) {
    u128 lo, hi;
    if (r < 0) return;
    log_interval(r + log_index(norm(face), m_) + (int64_t(1) << m_), m_, lo, hi);
    if (r == 0) lo = 0;
    if (lo >= hi) return;
    int64_t centre[kMaxDimension];
    face_centre(face, centre);
    query_.nearest_first(centre, int64_t(k_), lo, hi, [&](u128, uint32_t v) {
      return excluded(face, v) ? true : visit(v);
    });
  }

  // near_list's candidates in (G, index) order, into near_.
  void gather_near(uint32_t face) {
    near_.clear();
    u128 lo, hi;
    log_interval(log_index(norm(face), m_) + (int64_t(1) << m_), m_, lo, hi);
    int64_t centre[kMaxDimension];
    face_centre(face, centre);
    std::pair<u128, uint32_t> best[kNearCount];
    const uint32_t* tau = faces_.sorted_vertices(face);
    const uint32_t first_apex = first_apex_[face];
    const uint32_t kept = query_.nearest(centre, int64_t(k_), hi, kNearCount,
                                         [&](uint32_t v) { return excluded(tau, first_apex, v); }, best);
    for (uint32_t i = 0; i < kept; ++i) near_.push_back(best[i].second);
  }
  // A triangle face's circumcentre prior: its edge and the apex of its existing triangle.
  CircumcentreFace circle(uint32_t face) const {
    const uint32_t* tau = faces_.sorted_vertices(face);
    CircumcentreFace c;
    c.set(coords_ + size_t(tau[0]) * d_, coords_ + size_t(tau[1]) * d_, coords_ + size_t(first_apex_[face]) * d_, d_);
    return c;
  }

  void face_centre(uint32_t face, int64_t* centre) const {
    const uint32_t* tau = faces_.sorted_vertices(face);
    for (uint32_t a = 0; a < d_; ++a) {
      int64_t s = 0;
      for (uint32_t i = 0; i < k_; ++i) s += coords_[size_t(tau[i]) * d_ + a];
      centre[a] = s;
    }
  }
  u128 scaled_distance(uint32_t v, const int64_t* centre) const {
    u128 s = 0;
    for (uint32_t a = 0; a < d_; ++a) {
      const int64_t t = int64_t(k_) * int64_t(coords_[size_t(v) * d_ + a]) - centre[a];
      const uint64_t u = uint64_t(t < 0 ? -t : t);
      s += u128(u) * u;
    }
    return s;
  }
  u128 squared_length(uint32_t u, uint32_t v) const {
    u128 s = 0;
    for (uint32_t a = 0; a < d_; ++a) {
      const int64_t t = int64_t(coords_[size_t(u) * d_ + a]) - int64_t(coords_[size_t(v) * d_ + a]);
      const uint64_t x = uint64_t(t < 0 ? -t : t);
      s += u128(x) * x;
    }
    return s;
  }
  u128 longest_edge(const uint32_t* tau) const {
    u128 best = 0;
    for (uint32_t i = 0; i < k_; ++i)
      for (uint32_t j = i + 1; j < k_; ++j) best = std::max(best, squared_length(tau[i], tau[j]));
    return best;
  }
  // The range's normalisation: k^2 times tau's largest squared edge (1 for a vertex face).
  u128 norm(uint32_t face) const {
    if (k_ == 1) return 1;
    return u128(k_) * k_ * std::max<u128>(longest_edge(faces_.sorted_vertices(face)), 1);
  }
  uint64_t face_key(const uint32_t* sorted) const { return k_ == 1 ? 0 : monotone_key(longest_edge(sorted)); }

  const uint32_t* coords_;
  uint32_t d_, k_, m_;
  bool manifold_;
  FaceTable faces_;
  std::vector<uint8_t> cells_on_face_;  // manifold prior only: 1 or 2
  std::vector<uint32_t> first_apex_;    // the apex of the cell that created the face
  std::vector<uint8_t> used_;           // manifold prior only, per vertex
  std::vector<uint32_t> open_faces_;    // manifold prior only, per vertex: faces with one cell
  std::vector<uint32_t> oriented_;
  std::vector<uint8_t> sign_;
  FrontQueue queue_;
  CandidateQuery query_;
  std::vector<uint32_t> near_;
  bool circumcentre_prior_ = false;  // the triangle fast path applies
  uint32_t prior_ = 1;
  ExactRational shape_keys_[kNearCount];  // reorder_by_shape's keys
  CircumsphereFace sphere_face_;
  std::vector<CircumsphereKey> sphere_keys_;
};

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
                 bool manifold, std::vector<uint8_t>& coded_bytes, std::vector<uint8_t>& raw_bytes,
                 std::vector<uint32_t>* decoded_cells) {
  const uint32_t k = cell_size - 1;
  const uint32_t index_bits = bit_length(vertex_count > 0 ? vertex_count - 1 : 0);
  RangeEncoder enc(coded_bytes);
  RawBitWriter raw;
  Models models;
  // decoded_cells gets what the decoder will output, in its order: the irregular cells, then
  // each seed and each attached tuple.
  if (decoded_cells) decoded_cells->clear();
  auto emit = [&](const uint32_t* cell) {
    if (decoded_cells) decoded_cells->insert(decoded_cells->end(), cell, cell + cell_size);
  };
  for (uint32_t c : in.irregular) {
    for (uint32_t j = 0; j < cell_size; ++j) raw.put_bits(cells[size_t(c) * cell_size + j], index_bits);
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
  while (remaining > 0) {
    while (coded[in.seed_order[next_seed].second]) ++next_seed;
    const uint32_t seed = in.seed_order[next_seed].second;
    const uint32_t* seed_cell = cells + size_t(in.regular[seed]) * cell_size;
    for (uint32_t j = 0; j < cell_size; ++j) raw.put_bits(seed_cell[j], index_bits);
    coded[seed] = 1;
    --remaining;
    emit(seed_cell);
    front.attach(seed_cell);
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
          const int64_t range = front.range_index(f, front.prior(f, apex));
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
        enc.encode(models.another[std::min(count, 2u)], 1);
        for (uint32_t i = 0; i < kNearCount; ++i) {
          enc.encode(models.near[i], i < p.near);
          if (i >= p.near) break;
        }
        if (p.near == kNearCount) {
          encode_range(enc, models, p.range);
          if (p.range == kRawApex)
            raw.put_bits(p.apex, index_bits);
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
      if (remaining > 0 && !(manifold && count == 1)) enc.encode(models.another[std::min(count, 2u)], 0);
    }
  }
  enc.finish();
  raw_bytes = raw.finish();
  return true;
}

}  // namespace

void connectivity_encode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                         uint32_t cell_size, const uint32_t* cells, size_t cell_count,
                         const ConnectivityOptions& options, std::vector<uint8_t>& out,
                         std::vector<uint32_t>* decoded_cells) {
  Incidence in;
  build_incidence(cells, cell_count, cell_size, in);
  std::vector<uint8_t> coded_bytes, raw_bytes;
  bool manifold = in.at_most_two;
  if (manifold && !encode_pass(grid, grid_coords, vertex_count, cell_size, cells, in, options, true, coded_bytes,
                               raw_bytes, decoded_cells)) {
    manifold = false;
    coded_bytes.clear();
  }
  if (!manifold)
    encode_pass(grid, grid_coords, vertex_count, cell_size, cells, in, options, false, coded_bytes, raw_bytes,
                decoded_cells);
  ByteWriter w(out);
  w.u8(kMethodAdvancingFront);
  w.u8(cell_size);
  w.varint(cell_count);
  w.u8(options.range_precision);
  w.u8(manifold ? 1 : 0);
  w.u8(options.prior);
  w.varint(in.irregular.size());
  w.varint(coded_bytes.size());
  w.bytes(coded_bytes.data(), coded_bytes.size());
  w.bytes(raw_bytes.data(), raw_bytes.size());
}

Status connectivity_decode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                           const uint8_t* data, size_t size, const Limits& limits,
                           uint32_t& cell_size, std::vector<uint32_t>& cells) {
  cells.clear();
  ByteReader r(data, size);
  const uint32_t method = r.u8();
  cell_size = r.u8();
  const uint64_t cell_count = r.varint();
  const uint32_t precision = r.u8();
  const uint32_t topology = r.u8();
  const uint32_t prior = r.u8();
  const uint64_t irregular = r.varint();
  const uint64_t coded_size = r.varint();
  if (r.failed()) return Status::failure("connectivity section: truncated header");
  if (method != kMethodAdvancingFront)
    return Status::failure("connectivity section: unknown method " + std::to_string(method));
  if (cell_size < 2 || cell_size > kMaxCellSize || cell_size - 1 > grid.dimension)
    return Status::failure("connectivity section: cells of " + std::to_string(cell_size) +
                           " vertices in dimension " + std::to_string(grid.dimension));
  if (precision > 2) return Status::failure("connectivity section: range precision " + std::to_string(precision));
  if (topology > 1) return Status::failure("connectivity section: unknown topology " + std::to_string(topology));
  const bool manifold = topology == 1;
  if (prior > 3) return Status::failure("connectivity section: unknown prior " + std::to_string(prior));
  if (cell_count > limits.max_cells || cell_count > limits.max_cells_per_byte * (uint64_t(size) + 1))
    return Status::failure("connectivity section: " + std::to_string(cell_count) +
                           " cells exceed the decoder's limits");
  if (irregular > cell_count) return Status::failure("connectivity section: more irregular cells than cells");
  if (cell_count > 0 && vertex_count == 0) return Status::failure("connectivity section: cells without vertices");
  if (coded_size > r.remaining()) return Status::failure("connectivity section: the coded part is larger than the section");
  const uint8_t* coded = data + r.position();
  RangeDecoder dec(coded, size_t(coded_size));
  RawBitReader raw(coded + coded_size, r.remaining() - size_t(coded_size));
  const uint32_t index_bits = bit_length(vertex_count > 0 ? vertex_count - 1 : 0);
  cells.reserve(size_t(cell_count) * cell_size);

  auto read_index = [&](uint32_t& v) {
    v = raw.get_bits(index_bits);
    return v < vertex_count && !raw.overrun();
  };
  for (uint64_t c = 0; c < irregular; ++c)
    for (uint32_t j = 0; j < cell_size; ++j) {
      uint32_t v;
      if (!read_index(v)) return Status::failure("connectivity section: bad or truncated irregular cell");
      cells.push_back(v);
    }

  Front front(grid, grid_coords, vertex_count, cell_size, ConnectivityOptions{precision, prior}, manifold,
              size_t(cell_count - irregular));
  Models models;
  uint64_t remaining = cell_count - irregular;
  uint32_t tuple[kMaxCellSize];
  while (remaining > 0) {
    for (uint32_t j = 0; j < cell_size; ++j)
      if (!read_index(tuple[j])) return Status::failure("connectivity section: bad or truncated seed cell");
    if (has_repeated_vertex(tuple, cell_size)) return Status::failure("connectivity section: seed cell repeats a vertex");
    append(cells, tuple, cell_size);
    --remaining;
    front.attach(tuple);
    while (remaining > 0 && !front.empty()) {
      const uint32_t f = front.pop();
      if (front.complete(f)) continue;
      for (uint32_t count = 0; remaining > 0 && !(manifold && count == 1); ++count) {
        if (!dec.decode(models.another[std::min(count, 2u)])) break;
        uint32_t place = 0, apex = 0;
        while (place < kNearCount && dec.decode(models.near[place])) ++place;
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
        append(cells, tuple, cell_size);
        front.attach(tuple);
        --remaining;
      }
    }
  }
  if (dec.overrun() || raw.overrun()) return Status::failure("connectivity section is truncated");
  if (raw.bytes_used() != raw.size())
    return Status::failure("connectivity section: unused bytes after the raw bits");
  return Status::success();
}

}  // namespace gencode
