// MixedCoder: see mixed_coder.h. The front pass is written once, as a template over the side
// (encoder or decoder), so that both compute every context and candidate list with the same
// code; the encoder's side answers each decision from the input mesh (EncoderOracle), the
// decoder's reads it from the stream.
#include "mixed/mixed_coder.h"

#include <algorithm>
#include <numeric>
#ifdef GENCODE_MIXED_STATS
#include <cmath>
#endif

#include "byte_io.h"
#include "hot_inline.h"
#include "kdtree_coder.h"
#include "message.h"
#include "mixed/coding_sides.h"
#include "mixed/position_coder.h"
#include "mixed/surface_front.h"
#include "mixed/surface_points.h"
#include "mixed/vertex_copies.h"
#include "range_coder.h"

namespace gencode {

namespace {

using namespace mixed;

constexpr uint32_t kMixedMethodSurface = 0;
// The prediction mode byte: bits 0-1 the blend toward the regular apex in quarters, bit 2 the
// adaptive choice among the candidate predictions, bit 3 axis residuals, bit 4 magnitude
// contexts.
constexpr uint32_t kBlendMask = 3;
constexpr uint32_t kAdaptivePrediction = 4;
constexpr uint32_t kAxisResiduals = 8;       // format 0.7: residuals on the grid axes, not in the frame
constexpr uint32_t kMagnitudeContexts = 16;  // format 0.8: the residuals' contexts on the previous ones' sizes
constexpr uint32_t kMaxPredictionMode = 31;
constexpr uint32_t kScoreBins = 8;     // 0..7, and kScoreBins: no front neighbour
constexpr uint32_t kSeedContexts = 3;  // seed vertex 0, 1, 2

// All adaptive models of the front pass, in the order of the spec's context table.
struct FrontModels {
  BitModel more[3];                                 // [decoded triangles on the edge: 1, 2, 3+]
  BitModel flipped;                                 // the triangle's orientation against the gate's
  BitModel is_new[(kScoreBins + 1) * kGapClasses];  // [score bin of the first neighbour][sharper gap]  // [score bin of
                                                    // the first neighbour][gap bins]
  BitModel not_first[kScoreBins * kGapClasses];     // [score bin of the first neighbour][sharper gap]
  BitModel stop[4];                                 // rank r >= 1 among the neighbours: unary
  BitModel near_rank[kExpGolombContexts];
  BitModel seed_existing;
  ResidualModels seed_residuals{kSeedContexts};  // [seed vertex]
};

[[gnu::noinline]] u128 wide_squared_sum(uint64_t m0, uint64_t m1, uint64_t m2) {
  u128 s = 0;
  for (const uint64_t m : {m0, m1, m2}) s += m >> 32 ? u128(m) * m : u128(m * m);
  return s;
}

GENCODE_HOT u128 squared_distance(const int64_t* p, const int64_t* q) {
  const int64_t d0 = p[0] - q[0], d1 = p[1] - q[1], d2 = p[2] - q[2];
  const uint64_t m0 = magnitude(d0), m1 = magnitude(d1), m2 = magnitude(d2);
  // The whole sum in 64 bits when every difference is below 2^31 (3 squares below 2^62 each:
  // every grid up to 30 bits): 128-bit arithmetic is two words an operation, and a
  // 64 x 64 -> 128-bit product a library call in WebAssembly (__multi3).
  if (((m0 | m1 | m2) >> 31) == 0) return u128(m0 * m0 + m1 * m1 + m2 * m2);
  return wide_squared_sum(m0, m1, m2);
}

// 16 |u - P|^2 against t |b - a|^2 for t = 1, 2, 4, ..., 64: how far a neighbour lies from the
// prediction, in units of the gate's length (bin 0 within a quarter of it).
// The comparisons hold for every t up to the first that fails: the count stops there, and
// t |b - a|^2 is a shift (a 128-bit multiply each was a tenth of the front's decode time).
template <class Word>
uint32_t count_score_bins(Word d16, Word len2) {
  uint32_t bin = 0;
  for (Word l = len2; bin < kScoreBins - 1 && d16 >= l; l <<= 1) ++bin;
  return bin;
}

inline uint32_t score_bin(u128 d2, u128 len2) {
#ifndef GENCODE_SMALL_DECODER
  // The same in 64 bits when no shift can overflow them.
  if ((d2 >> 59) == 0 && (len2 >> 56) == 0) return count_score_bins(uint64_t(d2) << 4, uint64_t(len2));
#endif
  return count_score_bins(d2 << 4, len2);
}

struct Candidate {
  u128 d2;
  uint32_t v;
  bool operator<(const Candidate& o) const { return d2 != o.d2 ? d2 < o.d2 : v < o.v; }
};

// Candidates in increasing order. The order is total (no two candidates share a vertex), so any
// correct sort gives the same list. Longer lists by a heap sort written out: std::sort's
// introsort (its partitioning, insertion and heap phases, inlined for 128-bit keys) was the largest single piece of the
// WebAssembly decoder's mixed code, and the lists are short (front neighbours, or the near vertices of one search) so
// its speed does not show.
[[gnu::noinline]] void heap_sort_candidates(std::vector<Candidate>& c) {
  const size_t n = c.size();
  auto sift_down = [&c](size_t root, size_t end) {
    for (size_t child; (child = 2 * root + 1) < end; root = child) {
      if (child + 1 < end && c[child] < c[child + 1]) ++child;
      if (!(c[root] < c[child])) return;
      std::swap(c[root], c[child]);
    }
  };
  for (size_t i = n / 2; i-- > 0;) sift_down(i, n);
  for (size_t end = n; end > 1; --end) {
    std::swap(c[0], c[end - 1]);
    sift_down(0, end - 1);
  }
}

GENCODE_HOT void sort_candidates(std::vector<Candidate>& c) {
#ifndef GENCODE_SMALL_DECODER
  // Most lists (a gate's front neighbours: two or three) by an insertion sort, inline (a call
  // at every existing apex; the call and the sort were 3% of a decode).
  const size_t n = c.size();
  if (n <= 8) {
    for (size_t i = 1; i < n; ++i) {
      const Candidate x = c[i];
      size_t j = i;
      for (; j > 0 && x < c[j - 1]; --j) c[j] = c[j - 1];
      c[j] = x;
    }
    return;
  }
#endif
  heap_sort_candidates(c);
}

// What the encoder knows: the welded regular triangles (the input's cells through `welded_of`),
// each edge's triangles, and which triangles and positions the front has reached.
struct EncoderOracle {
  // The welded vertices, a record each (its tables interleaved: a new apex's front index and
  // position are read together, and the next gate's lower end is often that apex; as separate
  // tables by welded id they were three cache misses a triangle at 10^7 triangles), 20 bytes.
  struct Vertex {
    uint32_t pairs;  // its pairs as the lower end: vertices[v].pairs .. vertices[v + 1].pairs
    uint32_t front;  // its front vertex, kNoIndex: not reached
    uint32_t grid[3];
  };
  LargeTable<Vertex> vertices;          // by welded id, then one more for the end of the pairs
  const uint32_t* cells = nullptr;      // the input's cells
  const uint32_t* welded_of = nullptr;  // input vertex -> welded id
  size_t triangle_count = 0;            // regular triangles
  // Regular triangle -> input cell, empty when every cell is regular (triangle t is then cell t:
  // 4 bytes a triangle not written).
  LargeTable<uint32_t> input_triangle;
  // Each welded edge's triangles, as pairs bucketed by the lower end and sorted in each bucket
  // by (higher end, triangle). A pair holds what the front pass asks of its triangle (the apex
  // across the edge, the orientation), so that a triangle costs one pair and no row of a
  // triangle table (a cache line a triangle at addresses that follow the input's order while
  // the front spirals). The edge's cursor (the pairs before it are decoded triangles) lives in
  // its first pair once that pair's triangle is decoded: `side` kNoIndex, `apex` the cursor.
  struct EdgePair {
    uint32_t hi;
    uint32_t side;  // triangle << 1, | 1 when the triangle holds the directed edge lo -> hi
    uint32_t apex;  // the triangle's vertex off the edge
    EdgePair() {}   // (left unwritten by a resize: build writes every pair)
    EdgePair(uint32_t h, uint32_t s, uint32_t a) : hi(h), side(s), apex(a) {}
  };
  LargeTable<EdgePair> pairs;  // the big tables: LargeTables (large_table.h)
  // A bit a triangle: read by triangle index, in the input's order, so kept small enough for
  // the cache (1.25 MB at 10^7 triangles; a byte a triangle was 10 MB).
  LargeTable<uint64_t> decoded;
  LargeTable<uint32_t> welded_of_front;  // front vertex -> welded id
  // Front triangle -> regular triangle, for the corners' input vertices; kept only when a
  // welded id has several (copies): otherwise its one input vertex is the corner's.
  LargeTable<uint32_t> decoded_triangle;
  bool keep_decoded_triangles = true;
  // Every new vertex the front created, to replay the position coding with other modes: what
  // its setup is computed from, 16 bytes: the front triangle it is the apex of (which holds the
  // gate a, b and the vertex, its parent the gate's c), the front neighbours at a and b with
  // their gap bins. The setup itself (PositionSetup, 240 bytes: 1.2 GB at 10^7 triangles, first
  // touched while recording) is computed again when the vertex is coded.
  struct NewVertex {
    uint32_t triangle;
    uint32_t pn, nn;  // front vertices, kNoIndex: none
    uint8_t bin_a, bin_b;
    uint8_t flipped;  // the triangle is (a, b, apex), else (b, a, apex)
    uint32_t apex(const SurfaceFront& front) const { return front.triangle(triangle)[2]; }
  };
  LargeTable<NewVertex> new_vertices;
  size_t seed_cursor = 0;
  // The last triangle next_triangle found: its apex (welded) and whether it holds the gate's
  // directed edge a -> b.
  uint32_t next_apex = kNoIndex, next_flipped = 0;
  uint64_t gate_length_sum = 0;  // for search_shift_for
  size_t reached = 0;            // welded ids in regular triangles

  size_t cell(uint32_t t) const { return input_triangle.empty() ? t : input_triangle[t]; }
  void welded_triangle(uint32_t t, uint32_t* w) const {
    const uint32_t* c = cells + cell(t) * 3;
    for (int k = 0; k < 3; ++k) w[k] = welded_of[c[k]];
  }
  // Taken: decoded by the front (not named so: the coverage check counts functions named
  // "decode" as the decoder's).
  bool is_taken(size_t t) const { return (decoded[t >> 6] >> (t & 63) & 1) != 0; }
  void take(uint32_t t) {
    decoded[t >> 6] |= uint64_t(1) << (t & 63);
    if (keep_decoded_triangles) decoded_triangle.push_back(t);
  }

  // From the cells, in two passes over them (no table of welded triangles): the regular
  // triangles' edges counted by lower end, then placed (a counting sort, linear), then each
  // vertex's few pairs sorted. Irregular cells (two corners welded together) go to `irregular`.
  // `vertices` holds the welded vertices with `front` kNoIndex.
  void build(size_t cell_count, std::vector<uint32_t>& irregular) {
    const size_t welded_count = vertices.size();
    vertices.push_back({0, kNoIndex, {0, 0, 0}});
    for (uint32_t c = 0; c < cell_count; ++c) {
      const uint32_t w[3] = {welded_of[cells[c * 3]], welded_of[cells[c * 3 + 1]], welded_of[cells[c * 3 + 2]]};
      if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
        if (input_triangle.empty() && irregular.empty()) {  // the first: triangle t is no longer cell t
          input_triangle.reserve(cell_count);
          for (uint32_t t = 0; t < c; ++t) input_triangle.push_back(t);
        }
        irregular.push_back(c);
        continue;
      }
      if (!irregular.empty()) input_triangle.push_back(c);
      for (uint32_t s = 0; s < 3; ++s) {
        const uint32_t u = w[s], v = w[(s + 1) % 3];
        ++vertices[std::min(u, v)].pairs;
        if (vertices[u].front == kNoIndex) vertices[u].front = 0, ++reached;  // (marked, then reset)
        const uint32_t *p = vertices[u].grid, *q = vertices[v].grid;
        uint32_t m = 0;
        for (int i = 0; i < 3; ++i) m = std::max(m, p[i] > q[i] ? p[i] - q[i] : q[i] - p[i]);
        gate_length_sum += m;
      }
    }
    for (Vertex& v : vertices) v.front = kNoIndex;
    triangle_count = cell_count - irregular.size();
    // vertices[v].pairs: the end of v's pairs, then (each pair placed before it) their start.
    for (size_t v = 0; v < welded_count; ++v) vertices[v + 1].pairs += vertices[v].pairs;
    pairs.resize(triangle_count * 3);
    for (uint32_t t = uint32_t(triangle_count); t-- > 0;) {  // backwards: each bucket in triangle order
      uint32_t w[3];
      welded_triangle(t, w);
      for (uint32_t s = 0; s < 3; ++s) {
        const uint32_t u = w[s], v = w[(s + 1) % 3];
        pairs[--vertices[std::min(u, v)].pairs] = EdgePair(std::max(u, v), t << 1 | uint32_t(u < v), w[(s + 2) % 3]);
      }
    }
    // By higher end, stably (a bucket holds a few pairs: an insertion sort).
    for (size_t v = 0; v < welded_count; ++v) {
      EdgePair* const begin = pairs.data() + vertices[v].pairs;
      EdgePair* const end = pairs.data() + vertices[v + 1].pairs;
      for (EdgePair* i = begin + 1; i < end; ++i) {
        const EdgePair x = *i;
        EdgePair* j = i;
        for (; j > begin && (j - 1)->hi > x.hi; --j) *j = *(j - 1);
        *j = x;
      }
    }
    decoded.assign((triangle_count + 63) / 64, 0);
  }

  // The next triangle on edge (a, b) of welded ids that the front has not decoded, in the order
  // of the triangles' indices (next_apex and next_flipped: its apex, its orientation).
  uint32_t next_triangle(uint32_t a, uint32_t b) {
    const uint32_t lo = std::min(a, b), hi = std::max(a, b);
    EdgePair* const end = pairs.data() + vertices[lo + 1].pairs;
    EdgePair* const first = std::lower_bound(pairs.data() + vertices[lo].pairs, end, hi,
                                             [](const EdgePair& x, uint32_t h) { return x.hi < h; });
    if (first == end || first->hi != hi) return kNoIndex;
    EdgePair* i = first->side == kNoIndex ? first + first->apex : first;
    while (i < end && i->hi == hi && is_taken(i->side >> 1)) ++i;
    if (i != first) first->side = kNoIndex, first->apex = uint32_t(i - first);
    if (i == end || i->hi != hi) return kNoIndex;
    next_apex = i->apex;
    next_flipped = uint32_t((a < b) == ((i->side & 1) != 0));
    // The pass reads the apex's record after it has ranked the front neighbours: fetched now,
    // the miss overlaps that work. (Fetching the pairs of the triangle's two other edges, the
    // next gates as often as not, cost more than it saved.)
    __builtin_prefetch(&vertices[next_apex]);
    __builtin_prefetch(reinterpret_cast<const char*>(&vertices[next_apex]) + sizeof(Vertex) - 1);
    return i->side >> 1;
  }

  uint32_t next_seed() {
    while (seed_cursor < triangle_count && is_taken(seed_cursor)) ++seed_cursor;
    return seed_cursor < triangle_count ? uint32_t(seed_cursor) : kNoIndex;
  }
};

// The front pass. On the encoder's side `oracle` is the input; on the decoder's it is null.
template <class Side>
class FrontPass {
 public:
  FrontPass(Side side, SurfaceFront& front, const Quantization& grid, uint64_t front_vertices, uint64_t front_triangles,
            uint32_t prediction_mode, EncoderOracle* oracle)
      : side_(side),
        front_(front),
        grid_(grid),
        front_vertices_(front_vertices),
        front_triangles_(front_triangles),
        oracle_(oracle),
        positions_(prediction_mode & kBlendMask, (prediction_mode & kAdaptivePrediction) != 0,
                   (prediction_mode & kAxisResiduals) != 0, (prediction_mode & kMagnitudeContexts) != 0) {
    static_assert(sizeof(FrontModels) / sizeof(BitModel) <= kMaxRecordedModels, "recorded model indices are 15-bit");
    if constexpr (Side::recording) side_.record.models = &models_.more[0];  // the first of the models
  }

  Status run() {
    while (front_.triangle_count() < front_triangles_) {
      if (!front_.has_gate()) {
        Status st = seed();
        if (!st) return st;
        continue;
      }
      const Gate g = front_.pop_gate();
      const uint32_t edge = g.edge;
      if (front_.edge(edge).closed) continue;
      const uint32_t* t = front_.triangle(g.triangle);
      const uint32_t slot = SurfaceFront::gate_slot(t, front_.edge(edge));
      // (Not (slot + 1) % 3: a multiply and a shift each.)
      const uint32_t a = t[slot], b = t[slot == 2 ? 0 : slot + 1], c = t[slot == 0 ? 2 : slot - 1];
      // Every remaining triangle on the edge, then the edge closes.
      while (front_.triangle_count() < front_triangles_) {
        const uint32_t count = front_.edge(edge).count;
        uint32_t input = kNoIndex;
        if constexpr (Side::encoding)
          input = oracle_->next_triangle(oracle_->welded_of_front[a], oracle_->welded_of_front[b]);
        if (!side_.bit(models_.more[std::min(count, 3u) - 1], input != kNoIndex)) {
          front_.close_edge(edge);
          break;
        }
        Status st = attach(g.triangle, edge, a, b, c, input);
        if (!st) return st;
      }
    }
    return Status::success();
  }

 private:
  // A triangle across gate (a, b) of triangle `parent` (opposite c).
  Status attach(uint32_t parent, uint32_t edge, uint32_t a, uint32_t b, uint32_t c, uint32_t input) {
    uint32_t flipped = 0, apex_welded = kNoIndex;
    // (Consistent orientation: the input triangle holds the directed edge b -> a.)
    if constexpr (Side::encoding) flipped = oracle_->next_flipped, apex_welded = oracle_->next_apex;
    flipped = side_.bit(models_.flipped, flipped);
    const int64_t* pa = front_.position(a);
    const int64_t* pb = front_.position(b);
    const int64_t* pc = front_.position(c);
    int64_t prediction[3];
    for (int i = 0; i < 3; ++i) prediction[i] = pa[i] + pb[i] - pc[i];
    u128 len2 = squared_distance(pa, pb);
    if (len2 == 0) len2 = 1;

    uint32_t first[2];
    neighbour_count_ = front_.front_neighbours(a, b, neighbours_, first);
    ranked_.resize(neighbour_count_);  // filled by index: a push_back a candidate was not inlined
    for (size_t i = 0; i < neighbour_count_; ++i)
      ranked_[i] = {squared_distance(front_.position(neighbours_[i]), prediction), neighbours_[i]};
      // The bin needs only the nearest distance; the order, only an existing apex (existing_apex
      // sorts the list: about half the triangles take a new vertex).
#ifdef GENCODE_SMALL_DECODER
    // (The WebAssembly core sorts here, as before the fifth round: 90 bytes brotli less, and the
    // same bin, the nearest's, and the same order when existing_apex reads it.)
    sort_candidates(ranked_);
    const uint32_t bin = ranked_.empty() ? kScoreBins : score_bin(ranked_[0].d2, len2);
#else
    uint32_t bin = kScoreBins;
    if (!ranked_.empty()) {
      u128 nearest = ranked_[0].d2;
      for (size_t i = 1; i < ranked_.size(); ++i) nearest = std::min(nearest, ranked_[i].d2);
      bin = score_bin(nearest, len2);
    }
#endif

    uint32_t apex = kNoIndex;
    bool is_new = false;
    if constexpr (Side::encoding) {
      apex = oracle_->vertices[apex_welded].front;
      is_new = apex == kNoIndex;
    }
    // The sharper of the two front angles at the gate's ends: a sharp one is usually closed by
    // the next triangle (its apex the front neighbour), a wide one takes a new vertex.
    const uint32_t pn = first[0], nn = first[1];
    uint32_t gap = kGapClasses, bin_a = 0, bin_b = 0;
    if (pn != kNoIndex) {
      const FrontGap g = front_gap(pa, pb, front_.position(pn), pc);
      gap = g.cls, bin_a = g.bin;
    }
    if (nn != kNoIndex) {
      const FrontGap g = front_gap(pb, pa, front_.position(nn), pc);
      gap = std::min(gap, g.cls), bin_b = g.bin;
    }
    if (gap == kGapClasses) gap = 0;
    is_new = side_.bit(models_.is_new[bin * kGapClasses + gap], is_new);
    if (is_new) {
      if (front_.vertex_count() >= front_vertices_)
        return Status::failure("mixed section: more new vertices than the header announces");
      int64_t p[3];
      if constexpr (Side::encoding)
        for (int i = 0; i < 3; ++i) p[i] = oracle_->vertices[apex_welded].grid[i];
      if constexpr (Side::recording) {
        // Coded when the record is replayed, in the mode chosen then, from a setup computed
        // then (the front's positions do not change).
        side_.position();
        oracle_->new_vertices.push_back(
            {front_.triangle_count(), pn, nn, uint8_t(bin_a), uint8_t(bin_b), uint8_t(flipped)});
      } else {
        const int64_t* ppn = pn == kNoIndex ? nullptr : front_.position(pn);
        const int64_t* pnn = nn == kNoIndex ? nullptr : front_.position(nn);
        PositionSetup setup;
        setup_position(pa, pb, pc, ppn, pnn, bin_a, bin_b, Side::encoding || !positions_.axes(),
                       Side::encoding || positions_.axes(), setup, Side::encoding || positions_.blend() != 0);
        Status st = positions_.code(side_, setup, p);
        if (!st) return st;
      }
      Status st = check_position(p);
      if (!st) return st;
      apex = front_.add_vertex(p);
      if constexpr (Side::encoding) {
        oracle_->vertices[apex_welded].front = apex;
        oracle_->welded_of_front.push_back(apex_welded);
      }
    } else {
      Status st = existing_apex(a, b, prediction, bin, gap, apex);
      if (!st) return st;
    }
    if (apex == a || apex == b) return Status::failure("mixed section: a triangle repeats a vertex");
    const uint32_t tuple[3] = {flipped ? a : b, flipped ? b : a, apex};
    if (!front_.add_triangle(tuple, parent, edge)) return Status::failure("mixed section: a triangle on a closed edge");
    if constexpr (Side::encoding) oracle_->take(input);
    return Status::success();
  }

  // An apex already decoded: its rank among the front neighbours (by distance to the
  // prediction), else among the front vertices near the prediction, else its index.
  Status existing_apex(uint32_t a, uint32_t b, const int64_t* prediction, uint32_t bin, uint32_t gap, uint32_t& apex) {
#ifndef GENCODE_SMALL_DECODER
    sort_candidates(ranked_);
#endif
    const uint32_t f = uint32_t(ranked_.size());
    uint32_t r = f;
    if constexpr (Side::encoding)
      for (uint32_t i = 0; i < f; ++i)
        if (ranked_[i].v == apex) r = i;
    if (f > 0) {
      if (!side_.bit(models_.not_first[bin * kGapClasses + gap], r != 0)) {
        apex = ranked_[0].v;
        return Status::success();
      }
      uint32_t i = 1;
      for (; i < f; ++i)
        if (side_.bit(models_.stop[std::min(i - 1, 3u)], r == i)) break;
      if (i < f) {
        apex = ranked_[i].v;
        return Status::success();
      }
    }
    front_.near_front_vertices(prediction, a, b, neighbours_, neighbour_count_, near_);
    ranked_.resize(near_.size());
    for (size_t i = 0; i < near_.size(); ++i)
      ranked_[i] = {squared_distance(front_.position(near_[i]), prediction), near_[i]};
    sort_candidates(ranked_);
    if (ranked_.size() > kMaxNearCandidates) ranked_.resize(kMaxNearCandidates);
    const uint32_t g = uint32_t(ranked_.size());
    uint32_t s = g;
    if constexpr (Side::encoding)
      for (uint32_t i = 0; i < g; ++i)
        if (ranked_[i].v == apex) s = i;
    if (!side_.exp_golomb(models_.near_rank, g, s)) return Status::failure("mixed section: corrupt near rank");
    if (s < g) {
      apex = ranked_[s].v;
      return Status::success();
    }
    return vertex_index(apex);
  }

  // A decoded vertex by its index: bypass bits, as many as the count of decoded vertices needs.
  Status vertex_index(uint32_t& v) {
    const uint32_t n = front_.vertex_count();
    if (n == 0) return Status::failure("mixed section: a vertex index before any vertex");
    v = side_.bypass(v, bit_length(n - 1));
    if (v >= n) return Status::failure("mixed section: vertex index out of range");
    return Status::success();
  }

  Status check_position(const int64_t* p) const {
    for (int i = 0; i < 3; ++i)
      if (p[i] < 0 || p[i] > int64_t(grid_.extent[i]))
        return Status::failure("mixed section: a position outside the grid");
    return Status::success();
  }

  // A new component: three vertices, each an existing one (by index) or a new position coded
  // from the previous seed's first vertex, the seed's first, the middle of its first two.
  Status seed() {
    uint32_t input = kNoIndex, w[3] = {0, 0, 0};
    if constexpr (Side::encoding) {
      input = oracle_->next_seed();
      oracle_->welded_triangle(input, w);
    }
    uint32_t tuple[3];
    for (uint32_t j = 0; j < 3; ++j) {
      uint32_t v = kNoIndex;
      if constexpr (Side::encoding) v = oracle_->vertices[w[j]].front;
      if (side_.bit(models_.seed_existing, v != kNoIndex)) {
        Status st = vertex_index(v);
        if (!st) return st;
      } else {
        if (front_.vertex_count() >= front_vertices_)
          return Status::failure("mixed section: more new vertices than the header announces");
        int64_t ref[3] = {0, 0, 0};
        for (int i = 0; i < 3; ++i) {
          if (j == 0) ref[i] = last_seed_[i];
          else if (j == 1) ref[i] = front_.position(tuple[0])[i];
          else ref[i] = (front_.position(tuple[0])[i] + front_.position(tuple[1])[i]) >> 1;
        }
        int64_t p[3];
        for (int i = 0; i < 3; ++i) {
          if constexpr (Side::encoding) p[i] = oracle_->vertices[w[j]].grid[i];
          int64_t d = p[i] - ref[i];
          if (!side_.residual(models_.seed_residuals[j], d))
            return Status::failure("mixed section: corrupt seed position");
          p[i] = ref[i] + d;
        }
        Status st = check_position(p);
        if (!st) return st;
        v = front_.add_vertex(p);
        if constexpr (Side::encoding) {
          oracle_->vertices[w[j]].front = v;
          oracle_->welded_of_front.push_back(w[j]);
        }
      }
      tuple[j] = v;
    }
    if (tuple[0] == tuple[1] || tuple[1] == tuple[2] || tuple[0] == tuple[2])
      return Status::failure("mixed section: a seed triangle repeats a vertex");
    if (!front_.add_triangle(tuple, kNoIndex, kNoIndex))
      return Status::failure("mixed section: a seed triangle on a closed edge");
    std::copy(front_.position(tuple[0]), front_.position(tuple[0]) + 3, last_seed_);
    if constexpr (Side::encoding) oracle_->take(input);
    return Status::success();
  }

  Side side_;
  SurfaceFront& front_;
  const Quantization& grid_;
  const uint64_t front_vertices_, front_triangles_;
  EncoderOracle* oracle_;
  FrontModels models_;
  PositionCoder<Side> positions_;
  int64_t last_seed_[3] = {0, 0, 0};
  uint32_t neighbours_[2 * kMaxNeighbours];  // the gate's front neighbours: neighbour_count_
  uint32_t neighbour_count_ = 0;
  std::vector<uint32_t> near_;
  std::vector<Candidate> ranked_;
};

// The search grid's cell: about the mean gate length (the bit length of the mean of the
// triangles' largest coordinate differences), so that the 27 cells around a prediction hold
// the front a few edges around it.
// (The sum is EncoderOracle::gate_length_sum, over the n regular triangles' edges.)
uint32_t search_shift_for(uint64_t sum, size_t n) {
  if (n == 0) return 0;
  return std::min(bit_length(sum / (3 * n)), 30u);
}

}  // namespace

Status mixed_read_header(const uint8_t* data, size_t size, uint64_t vertex_count, const Limits& limits,
                         MixedHeader& h) {
  ByteReader r(data, size);
  const uint32_t method = r.u8();
  h.cell_size = uint32_t(r.varint());
  h.cell_count = r.varint();
  h.front_vertices = r.varint();
  h.rest_vertices = r.varint();
  h.irregular_cells = r.varint();
  h.flags = r.u8();
  h.search_shift = r.u8();
  h.prediction_mode = r.u8();
  if (h.flags & kMixedSurfacePoints) h.surface_points = r.varint();
  if (!(h.flags & kMixedNoKdTree)) h.kdtree_bytes = r.varint();
  if (r.failed()) return Status::failure("mixed section: truncated header");
  if (method != kMixedMethodSurface) return failure({"mixed section: unknown method ", method});
  if (h.cell_size != 3) return failure({"mixed section: cells of ", h.cell_size, " vertices (3 expected)"});
  if (h.flags > (kMixedHasCopies | kMixedSurfacePoints | kMixedNoKdTree))
    return Status::failure("mixed section: unknown flags");
  if (h.search_shift > 30) return Status::failure("mixed section: search shift above 30");
  if (h.prediction_mode > kMaxPredictionMode) return Status::failure("mixed section: unknown prediction mode");
  if (h.front_vertices > vertex_count || h.rest_vertices > vertex_count - h.front_vertices)
    return Status::failure("mixed section: more positions than vertices");
  if (h.irregular_cells > h.cell_count) return Status::failure("mixed section: more irregular cells than cells");
  if ((h.flags & kMixedSurfacePoints) &&
      (h.surface_points == 0 || h.surface_points > h.rest_vertices || h.cell_count == h.irregular_cells))
    return Status::failure("mixed section: surface points without leftover points or without front triangles");
  if ((h.flags & kMixedNoKdTree) && h.rest_vertices != h.surface_points)
    return Status::failure("mixed section: no kd-tree part for the leftover points it must code");
  if (h.cell_count > limits.max_cells) return Status::failure("mixed section: cell count above the limit");
  if (h.cell_count > (uint64_t(size) + 1) * limits.max_cells_per_byte)
    return Status::failure("mixed section: more cells than its size can hold");
  if ((h.cell_count > h.irregular_cells) != (h.front_vertices >= 3) ||
      (h.cell_count == h.irregular_cells && h.front_vertices != 0))
    return Status::failure("mixed section: front vertices without front triangles, or the reverse");
  if (vertex_count > h.front_vertices + h.rest_vertices && h.cell_count == 0)
    return Status::failure("mixed section: copies without cells");
  if (h.kdtree_bytes > r.remaining()) return Status::failure("mixed section: kd-tree part larger than the section");
  h.kdtree_offset = r.position();
  h.front_offset = h.kdtree_offset + size_t(h.kdtree_bytes);
  return Status::success();
}

namespace {

// The prediction mode is chosen on a sample of the new vertices: runs of kSampleRun consecutive
// ones (along a run the adaptive choice and the models learn as in the stream), one run in
// `stride`, so that the sample spans the whole front and holds about kSampleTarget vertices.
// Coding all of them in each mode was a third of the encoder's instructions; the sample chooses
// the same mode on almost every mesh (codec/notes/mixed-method.md, "Speed"). 4096 since the 16
// modes of format 0.7 (8192 with 8 modes): the same streams on every corpus mesh and asset.
constexpr size_t kSampleRun = 512;
constexpr size_t kSampleTarget = 4096;

// The setup of a recorded new vertex, computed as the front pass computed it (same positions,
// same neighbours and bins).
// frame, axis: as setup_position's (the sample's setups serve every mode's trial: both).
void recorded_setup(const SurfaceFront& front, const EncoderOracle::NewVertex& v, bool frame, bool axis,
                    PositionSetup& s) {
  const uint32_t* t = front.triangle(v.triangle);
  const uint32_t a = v.flipped ? t[0] : t[1], b = v.flipped ? t[1] : t[0];
  const uint32_t* g = front.triangle(front.parent(v.triangle));
  const uint32_t c = g[0] != a && g[0] != b ? g[0] : g[1] != a && g[1] != b ? g[1] : g[2];
  setup_position(front.position(a), front.position(b), front.position(c),
                 v.pn == kNoIndex ? nullptr : front.position(v.pn), v.nn == kNoIndex ? nullptr : front.position(v.nn),
                 v.bin_a, v.bin_b, frame, axis, s);
}

// The sampled new vertices (see kSampleRun) with their setups, computed once for the modes'
// trials and the stream: new vertex i is in the sample when its run i / kSampleRun is a multiple
// of `stride`, at index (i / kSampleRun / stride) kSampleRun + i mod kSampleRun.
struct PositionSample {
  size_t stride = 1;
  std::vector<PositionSetup> setups;
  std::vector<uint32_t> vertices;  // their front indices

  PositionSample(const SurfaceFront& front, const LargeTable<EncoderOracle::NewVertex>& new_vertices)
      : stride(std::max<size_t>(1, new_vertices.size() / kSampleTarget)) {
    for (size_t run = 0; run * kSampleRun < new_vertices.size(); run += stride) {
      const size_t end = std::min(new_vertices.size(), (run + 1) * kSampleRun);
      for (size_t i = run * kSampleRun; i < end; ++i) {
        setups.emplace_back();
        recorded_setup(front, new_vertices[i], true, true, setups.back());
        vertices.push_back(new_vertices[i].apex(front));
      }
    }
  }
  const PositionSetup* find(size_t i) const {
    const size_t run = i / kSampleRun;
    return run % stride == 0 ? &setups[run / stride * kSampleRun + i % kSampleRun] : nullptr;
  }
};

// The bytes the sampled new vertices' positions cost in prediction mode `mode` (the traversal
// does not depend on the mode: only the residuals change).
size_t position_cost(const SurfaceFront& front, const PositionSample& sample, uint32_t mode) {
  std::vector<uint8_t> scratch;
  RangeEncoder enc(scratch);
  EncodeSide side{enc};
  PositionCoder<EncodeSide> coder(mode & kBlendMask, (mode & kAdaptivePrediction) != 0, (mode & kAxisResiduals) != 0,
                                  (mode & kMagnitudeContexts) != 0);
  for (size_t i = 0; i < sample.setups.size(); ++i) {
    // (A new run starts with the models as the previous run left them, as before.)
    const int64_t* q = front.position(sample.vertices[i]);
    int64_t p[3] = {q[0], q[1], q[2]};
    coder.code(side, sample.setups[i], p);
  }
  enc.finish();
  return scratch.size();
}

// The prediction mode that codes the sampled new vertices smallest (ties: the adaptive mode
// without blend, then the lowest), among the frame's 8 modes and, when allowed, the axes' 8;
// then the winner with magnitude contexts, when allowed (they change only the contexts, not
// which prediction wins: one trial more, not 16).
// (Deciding the axes first and trying the blends with the winner only, 9 trials, lost 1% on a
// glTF corpus asset: codec/notes/mixed-method.md, "Axis residuals".)
uint32_t choose_prediction_mode(const SurfaceFront& front, const PositionSample& sample, bool axis_residuals,
                                bool magnitude_contexts) {
  const uint32_t first = kAdaptivePrediction;
  uint32_t best = first;
  size_t best_cost = position_cost(front, sample, first);
  const uint32_t last = axis_residuals ? kAxisResiduals * 2 - 1 : kAxisResiduals - 1;
  for (uint32_t mode = 0; mode <= last; ++mode) {
    if (mode == first) continue;
    const size_t cost = position_cost(front, sample, mode);
    if (cost < best_cost) best = mode, best_cost = cost;
  }
  if (magnitude_contexts && position_cost(front, sample, best | kMagnitudeContexts) < best_cost)
    best |= kMagnitudeContexts;
  return best;
}

// Codes a front pass's record: every decision as recorded, the new vertices' positions in
// prediction mode `mode`. The same symbols as a front pass coding directly in that mode.
void replay_front(const FrontRecord& record, const SurfaceFront& front,
                  const LargeTable<EncoderOracle::NewVertex>& new_vertices, const PositionSample& sample, uint32_t mode,
                  RangeEncoder& enc) {
  EncodeSide side{enc};
  PositionCoder<EncodeSide> positions(mode & kBlendMask, (mode & kAdaptivePrediction) != 0,
                                      (mode & kAxisResiduals) != 0, (mode & kMagnitudeContexts) != 0);
  size_t other = 0, vertex = 0;
  PositionSetup setup;
  for (const uint16_t entry : record.bits) {
    if (entry > FrontRecord::kPosition) {
      enc.encode(record.model(entry), uint32_t(entry & 1));
      continue;
    }
    if (entry == FrontRecord::kPosition) {
      const EncoderOracle::NewVertex& v = new_vertices[vertex];
      const PositionSetup* s = sample.find(vertex++);
      if (s == nullptr) recorded_setup(front, v, !positions.axes(), positions.axes(), setup), s = &setup;
      const int64_t* q = front.position(v.apex(front));
      int64_t p[3] = {q[0], q[1], q[2]};
      positions.code(side, *s, p);
      continue;
    }
    const FrontRecord::Other& o = record.others[other++];
    switch (o.kind) {
      case FrontRecord::Other::kResidual:
        encode_residual(enc, *static_cast<ResidualContext*>(o.models), o.value);
        break;
      case FrontRecord::Other::kExpGolomb:
        encode_exp_golomb(enc, static_cast<BitModel*>(o.models), uint32_t(o.value));
        break;
      case FrontRecord::Other::kBypass: enc.encode_bypass(uint32_t(o.value), o.width); break;
    }
  }
}

}  // namespace

void mixed_encode(const Quantization& grid, const uint32_t* q, size_t vertex_count, const uint32_t* cells,
                  size_t cell_count, const MixedFeatures& features, std::vector<uint8_t>& out,
                  std::vector<uint32_t>& order, std::vector<uint32_t>& decoded_cells, uint32_t& version_minor) {
  out.clear();
  // Weld the referenced vertices by grid position. Welded ids are numbered by first use in the
  // cells, not by position: the front walks the cells' neighbourhoods, and input meshes list
  // nearby cells together, so the encoder's tables by welded id (EncoderOracle) are then read
  // with locality (numbered by position, the front's lookups missed the cache on almost every
  // triangle). Nothing coded depends on the numbering; the positions the front leaves go to
  // the kd-tree in position order, as before. Equal positions are found in a hash table of the
  // welded ids (linear probing, its slots prefetched a few corners ahead: linear, where the
  // sort of the vertices by position it replaces was not). The tables by vertex and by
  // cell are LargeTables (huge pages, large_table.h): at 10^7 triangles this function's 4 KiB
  // page faults were a tenth of its time.
  EncoderOracle oracle;                                    // (its welded vertices)
  LargeTable<uint32_t> welded_of(vertex_count, kNoIndex);  // kNoIndex: in no cell
  size_t referenced = 0;
  {
    const size_t bound = std::min(vertex_count, cell_count * 3);
    uint32_t bits = 1;
    while ((size_t(1) << bits) < bound + bound / 2) ++bits;
    const size_t mask = (size_t(1) << bits) - 1;
    LargeTable<uint32_t> table(mask + 1, kNoIndex);
    const auto slot_of = [&](const uint32_t* p) {
      const uint64_t key = (uint64_t(p[0]) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(p[1]) * 0xC2B2AE3D27D4EB4Full) ^
                           (uint64_t(p[2]) * 0x165667B19E3779F9ull);
      return size_t((key ^ key >> 29) * 0xBF58476D1CE4E5B9ull >> (64 - bits));
    };
    constexpr size_t kAhead = 16;
    const size_t corners = cell_count * 3;
    oracle.vertices.reserve(bound + 1);
    for (size_t i = 0; i < corners; ++i) {
      if (i + kAhead < corners && welded_of[cells[i + kAhead]] == kNoIndex)
        __builtin_prefetch(&table[slot_of(q + size_t(cells[i + kAhead]) * 3)]);
      const uint32_t v = cells[i];
      if (welded_of[v] != kNoIndex) continue;
      ++referenced;
      const uint32_t* p = q + size_t(v) * 3;
      uint32_t w = kNoIndex;
      for (size_t slot = slot_of(p);; slot = (slot + 1) & mask) {
        w = table[slot];
        if (w == kNoIndex) {
          w = table[slot] = uint32_t(oracle.vertices.size());
          oracle.vertices.push_back({0, kNoIndex, {p[0], p[1], p[2]}});
          break;
        }
        if (std::equal(p, p + 3, oracle.vertices[w].grid)) break;
      }
      welded_of[v] = w;
    }
  }
  const size_t welded_count = oracle.vertices.size();

  oracle.cells = cells;
  oracle.welded_of = welded_of.data();
  std::vector<uint32_t> irregular;
  oracle.build(cell_count, irregular);
  const size_t front_triangles = oracle.triangle_count;
  const uint32_t shift = search_shift_for(oracle.gate_length_sum, front_triangles);
  // The front pass, with the tables sized as the decoder sizes them (from the front's own
  // vertex count: the search grid's bucket count decides which vertices a search visits).
  const size_t reached = oracle.reached;
  SurfaceFront front;
  front.reserve(reached, front_triangles, shift);
  std::vector<uint8_t> coded;
  RangeEncoder enc(coded);
  // The front runs once, recording its decisions (about two a triangle and one a gate, see
  // FrontRecord); the prediction mode that codes the new vertices smallest is chosen by
  // replaying only their positions in each mode; the record is then coded in that mode.
  FrontRecord record;
  // Measured on the corpus and on grids: 5.5 decisions a triangle, one in ten a position, a few
  // in a hundred another non-binary one. (A reserve touches no page: only what is used counts.)
  record.bits.reserve(front_triangles * 6 + 64);
  record.others.reserve(front_triangles / 8 + 64);
  oracle.new_vertices.reserve(reached);
  oracle.welded_of_front.reserve(reached);
  // (Without copies, position p is decoded vertex p, see the corners below.)
  const bool has_copies = welded_count + (vertex_count - referenced) != vertex_count;
  oracle.keep_decoded_triangles = has_copies;
  if (has_copies) oracle.decoded_triangle.reserve(front_triangles);
  FrontPass<RecordSide> pass(RecordSide{record}, front, grid, reached, front_triangles, 0, &oracle);
  pass.run();
  // The oracle's edge pairs are no longer needed: released before the replay and the rest
  // allocate, which lowers the peak (so are the record and the new vertices after the replay).
  LargeTable<EncoderOracle::EdgePair>().swap(oracle.pairs);
  uint32_t prediction_mode = 0;
  {
    const PositionSample sample(front, oracle.new_vertices);
    const uint32_t mode = choose_prediction_mode(front, sample, features.axis_residuals, features.magnitude_contexts);
    replay_front(record, front, oracle.new_vertices, sample, mode, enc);
    prediction_mode = mode;
    version_minor = (mode & kMagnitudeContexts) != 0 ? kVersionMinorMagnitudeContexts
                    : (mode & kAxisResiduals) != 0   ? kVersionMinorAxisResiduals
                                                     : kVersionMinorMixed;
  }
  LargeTable<uint16_t>().swap(record.bits);
  LargeTable<EncoderOracle::NewVertex>().swap(oracle.new_vertices);
  const uint32_t front_vertices = front.vertex_count();

  // The rest: welded positions the front did not reach (only in irregular cells), and
  // unreferenced vertices, one point each.
  std::vector<uint32_t> rest_source;  // welded id, or vertex_count + input vertex
  std::vector<uint32_t> rest_grid;
  for (uint32_t w = 0; w < welded_count; ++w)
    if (oracle.vertices[w].front == kNoIndex) rest_source.push_back(w);
  std::sort(rest_source.begin(), rest_source.end(), [&](uint32_t x, uint32_t y) {
    return std::lexicographical_compare(oracle.vertices[x].grid, oracle.vertices[x].grid + 3, oracle.vertices[y].grid,
                                        oracle.vertices[y].grid + 3);
  });
  for (const uint32_t w : rest_source)
    rest_grid.insert(rest_grid.end(), oracle.vertices[w].grid, oracle.vertices[w].grid + 3);
  for (uint32_t v = 0; v < vertex_count; ++v)
    if (welded_of[v] == kNoIndex) {
      rest_source.push_back(uint32_t(welded_count) + v);
      rest_grid.insert(rest_grid.end(), q + size_t(v) * 3, q + size_t(v) * 3 + 3);
    }
  // Surface points: the rest points with a front triangle near them, when coding them from it
  // (and the others by the kd-tree) is smaller than the kd-tree of them all.
  std::vector<uint32_t> kd_points(rest_source.size());  // indices into rest_source
  std::iota(kd_points.begin(), kd_points.end(), 0u);
  std::vector<std::pair<uint32_t, uint32_t>> surface;  // (triangle, index into rest_source), coding order
  std::vector<uint8_t> kd;
  std::vector<uint32_t> kd_order;  // the kd-tree's output order, as indices into kd_points
  const auto kd_encode =
      [&](const std::vector<uint32_t>& points, std::vector<uint32_t>& kd_out_order, std::vector<uint8_t>& bytes) {
    std::vector<uint32_t> xyz;
    xyz.reserve(points.size() * 3);
    for (const uint32_t i : points) xyz.insert(xyz.end(), &rest_grid[size_t(i) * 3], &rest_grid[size_t(i) * 3] + 3);
    kdtree_encode(grid, xyz.data(), points.size(), 0, kd_out_order, bytes);
  };
  kd_encode(kd_points, kd_order, kd);
  if (features.surface_points && !rest_source.empty() && front.triangle_count() > 0) {
    const std::vector<uint32_t> chosen =
        choose_surface_triangles(front, shift, rest_grid.data(), rest_source.size(), 3 * grid.bits);
    std::vector<uint32_t> others;
    for (uint32_t i = 0; i < chosen.size(); ++i)
      if (chosen[i] == kNoIndex) others.push_back(i);
      else surface.push_back({chosen[i], i});
    // (Points on one triangle in grid order: the order is free, it only has to be fixed.)
    std::sort(surface.begin(), surface.end(), [&](const auto& x, const auto& y) {
      if (x.first != y.first) return x.first < y.first;
      const uint32_t *p = &rest_grid[size_t(x.second) * 3], *r = &rest_grid[size_t(y.second) * 3];
      return std::lexicographical_compare(p, p + 3, r, r + 3) || (std::equal(p, p + 3, r) && x.second < y.second);
    });
    std::vector<uint8_t> alone, others_kd;
    std::vector<uint32_t> others_order;
    if (!surface.empty()) {
      RangeEncoder trial(alone);
      encode_surface_points(trial, front, grid.extent.data(), surface, rest_grid);
      trial.finish();
      kd_encode(others, others_order, others_kd);
    }
    // (Without other points the kd-tree part is left out: kMixedNoKdTree.)
    if (!surface.empty() && (others.empty() ? 0 : others_kd.size()) + alone.size() + 2 < kd.size()) {
      kd_points = std::move(others);
      kd_order = std::move(others_order);
      kd = std::move(others_kd);
    } else {
      surface.clear();
    }
  }
  // Position index of every welded id, and of the unreferenced vertices: the kd-tree's points
  // in its order, then the surface points in theirs.
  LargeTable<uint32_t> position_of_welded(welded_count, kNoIndex);
  for (uint32_t w = 0; w < welded_count; ++w) position_of_welded[w] = oracle.vertices[w].front;
  std::vector<uint32_t> lone_position;  // (position, input vertex) of unreferenced vertices
  const uint32_t positions = front_vertices + uint32_t(rest_source.size());
  const auto place = [&](uint32_t rest, uint32_t position) {
    const uint32_t src = rest_source[rest];
    if (src < welded_count) position_of_welded[src] = position;
    else lone_position.insert(lone_position.end(), {position, src - uint32_t(welded_count)});
  };
  for (uint32_t i = 0; i < kd_order.size(); ++i) place(kd_points[kd_order[i]], front_vertices + i);
  for (uint32_t j = 0; j < surface.size(); ++j)
    place(surface[j].second, front_vertices + uint32_t(kd_points.size()) + j);
  if (!surface.empty()) encode_surface_points(enc, front, grid.extent.data(), surface, rest_grid);
  const bool kd_part = !features.surface_points || !kd_points.empty();
  if (!surface.empty() || !kd_part) version_minor = kVersionMinorSurfacePoints;

  // Irregular cells by position index, then the corners' copies.
  EncodeSide side{enc};
  const uint32_t index_bits = bit_length(positions > 0 ? positions - 1 : 0);
  for (const uint32_t c : irregular)
    for (uint32_t j = 0; j < 3; ++j) side.bypass(position_of_welded[welded_of[cells[c * 3 + j]]], index_bits);

  // The corners in decoding order, as input vertices and as positions. With copies they make
  // the corner list the copies are coded from; without, position p is decoded vertex p and the
  // corners go straight to `order` and `decoded_cells` (the corner list and its copies were 3 + 3 +
  // 1 + 3 words a triangle, first touched here).
  CornerList corners;
  order.clear();
  resize_with_huge_pages(order, vertex_count);
  std::fill(order.begin(), order.end(), kNoIndex);
  decoded_cells.clear();
  resize_with_huge_pages(decoded_cells, cell_count * 3);
  if (has_copies) {
    corners.positions = positions;
    corners.vertex.reserve(cell_count * 3);
    corners.position.reserve(cell_count * 3);
    corners.parent.reserve(cell_count);
  }
  size_t corner_index = 0;
  const auto corner = [&](uint32_t v, uint32_t p) {
    if (has_copies) corners.vertex.push_back(v), corners.position.push_back(p);
    else order[p] = v, decoded_cells[corner_index] = p;
    ++corner_index;
  };
  if (has_copies) {
    for (uint32_t t = 0; t < front.triangle_count(); ++t) {
      const uint32_t* tuple = front.triangle(t);
      const size_t c = oracle.cell(oracle.decoded_triangle[t]);
      for (uint32_t j = 0; j < 3; ++j) {
        const uint32_t w = oracle.welded_of_front[tuple[j]];
        uint32_t v = kNoIndex;
        for (uint32_t k = 0; k < 3; ++k)
          if (welded_of[cells[c * 3 + k]] == w) v = cells[c * 3 + k];
        corner(v, tuple[j]);
      }
      corners.parent.push_back(front.parent(t));
    }
  } else {
    // Each welded id is one input vertex: kept in its record's `pairs` (no longer used), so
    // that the front's vertices and triangles are copied as they are.
    for (uint32_t v = 0; v < vertex_count; ++v)
      if (welded_of[v] != kNoIndex) oracle.vertices[welded_of[v]].pairs = v;
    for (uint32_t p = 0; p < front_vertices; ++p) order[p] = oracle.vertices[oracle.welded_of_front[p]].pairs;
    corner_index = size_t(front.triangle_count()) * 3;
    if (corner_index > 0) std::copy(front.triangle(0), front.triangle(0) + corner_index, decoded_cells.begin());
  }
  for (const uint32_t c : irregular) {
    for (uint32_t j = 0; j < 3; ++j) corner(cells[c * 3 + j], position_of_welded[welded_of[cells[c * 3 + j]]]);
    if (has_copies) corners.parent.push_back(kNoIndex);
  }
  std::vector<uint32_t> corner_copy;
  if (has_copies) encode_vertex_copies(enc, corners, corner_copy);
  enc.finish();

  // The decoded vertex numbering: positions in order, each position's copies in order.
  std::vector<uint32_t> base;
  if (has_copies) {
    std::vector<uint32_t> copies(positions, 0);
    for (size_t i = 0; i < corners.vertex.size(); ++i)
      copies[corners.position[i]] = std::max(copies[corners.position[i]], corner_copy[i] + 1);
    for (size_t i = 0; i + 1 < lone_position.size(); i += 2) copies[lone_position[i]] = 1;
    base.assign(positions + 1, 0);
    for (uint32_t p = 0; p < positions; ++p) base[p + 1] = base[p] + copies[p];
    for (size_t i = 0; i < corners.vertex.size(); ++i) {
      const uint32_t vid = base[corners.position[i]] + corner_copy[i];
      order[vid] = corners.vertex[i];
      decoded_cells[i] = vid;
    }
  }
  for (size_t i = 0; i + 1 < lone_position.size(); i += 2)
    order[has_copies ? base[lone_position[i]] : lone_position[i]] = lone_position[i + 1];

  ByteWriter w(out);
  w.u8(kMixedMethodSurface);
  w.varint(3);
  w.varint(cell_count);
  w.varint(front_vertices);
  w.varint(rest_source.size());
  w.varint(irregular.size());
  w.u8((has_copies ? kMixedHasCopies : 0) | (surface.empty() ? 0 : kMixedSurfacePoints) |
       (kd_part ? 0 : kMixedNoKdTree));
  w.u8(shift);
  w.u8(prediction_mode);
  if (!surface.empty()) w.varint(surface.size());
  if (kd_part) {
    w.varint(kd.size());
    w.bytes(kd.data(), kd.size());
  }
  w.bytes(coded.data(), coded.size());
}

Status mixed_decode(const Quantization& grid, uint64_t vertex_count, const uint8_t* data, size_t size,
                    const Limits& limits, uint32_t* grid_coords, uint32_t* cells) {
  if (grid.dimension != 3) return Status::failure("mixed section: the grid must have 3 dimensions");
  MixedHeader h;
  Status st = mixed_read_header(data, size, vertex_count, limits, h);
  if (!st) return st;
  const uint64_t front_triangles = h.cell_count - h.irregular_cells;
  std::vector<uint32_t> rest(size_t(h.rest_vertices) * 3);
  const uint64_t kd_points = h.rest_vertices - h.surface_points;
  if (!(h.flags & kMixedNoKdTree)) {
    st = kdtree_decode(grid, size_t(kd_points), data + h.kdtree_offset, size_t(h.kdtree_bytes), rest.data());
    if (!st) return st;
  }

  SurfaceFront front;
  // The front's triangles go straight to the cells output, when wanted (see the end).
  front.reserve(size_t(h.front_vertices), size_t(front_triangles), h.search_shift, cells);
  RangeDecoder dec(data + h.front_offset, size - h.front_offset);
  {
    FrontPass<DecodeSide> pass(DecodeSide{dec}, front, grid, h.front_vertices, front_triangles, h.prediction_mode,
                               nullptr);
    st = pass.run();
    if (!st) return st;
  }
  if (front.vertex_count() != h.front_vertices)
    return Status::failure("mixed section: fewer new vertices than the header announces");
  if (h.surface_points > 0) {
    st = decode_surface_points(dec, front, grid.extent.data(), size_t(h.surface_points), &rest[size_t(kd_points) * 3]);
    if (!st) return st;
  }
  const uint64_t positions = h.front_vertices + h.rest_vertices;
  DecodeSide side{dec};
  const uint32_t index_bits = bit_length(positions > 0 ? positions - 1 : 0);
  std::vector<uint32_t> irregular;  // the irregular cells' positions
  irregular.reserve(size_t(h.irregular_cells) * 3);
  for (uint64_t c = 0; c < h.irregular_cells * 3; ++c) {
    const uint32_t p = side.bypass(0, index_bits);
    if (p >= positions) return Status::failure("mixed section: irregular cell position out of range");
    irregular.push_back(p);
  }
  // Without copies every position is one vertex, of the same index, and the cells are the
  // corners' positions: the corner list and its copies (3 + 1 + 3 words a triangle, first
  // touched here) are built only for a stream with copies.
  const bool has_copies = (h.flags & kMixedHasCopies) != 0;
  std::vector<uint32_t> corner_copy;
  CornerList corners;
  if (has_copies) {
    corners.positions = uint32_t(positions);
    corners.position.reserve(size_t(h.cell_count) * 3);
    corners.parent.reserve(size_t(h.cell_count));  // (grown by doubling, its copies were 5% of a 10^7 decode)
    for (uint32_t t = 0; t < front.triangle_count(); ++t) {
      for (uint32_t j = 0; j < 3; ++j) corners.position.push_back(front.triangle(t)[j]);
      corners.parent.push_back(front.parent(t));
    }
    corners.position.insert(corners.position.end(), irregular.begin(), irregular.end());
    corners.parent.resize(corners.parent.size() + size_t(h.irregular_cells), kNoIndex);
    st = decode_vertex_copies(dec, corners, corner_copy);
    if (!st) return st;
  }
  if (dec.overrun()) return Status::failure("mixed section: truncated");
  if (!dec.consumed_all()) return Status::failure("mixed section: unused bytes at the end");

  // base[p]: the first vertex of position p (p itself without copies).
  std::vector<uint64_t> base;
  uint64_t vertices = positions;
  if (has_copies) {
    std::vector<uint32_t> copies(size_t(positions), 0);
    for (size_t i = 0; i < corners.position.size(); ++i)
      copies[corners.position[i]] = std::max(copies[corners.position[i]], corner_copy[i] + 1);
    base.assign(size_t(positions) + 1, 0);
    for (size_t p = 0; p < positions; ++p) base[p + 1] = base[p] + (copies[p] ? copies[p] : 1);
    vertices = base[size_t(positions)];
  }
  if (vertices != vertex_count)
    return failure({"mixed section: the copies make ", vertices, " vertices, the header ", vertex_count});
  if (grid_coords != nullptr)
    for (size_t p = 0; p < positions; ++p) {
      uint32_t xyz[3];
      if (p < h.front_vertices)
        for (int i = 0; i < 3; ++i) xyz[i] = uint32_t(front.position(uint32_t(p))[i]);
      else std::copy(&rest[(p - h.front_vertices) * 3], &rest[(p - h.front_vertices) * 3] + 3, xyz);
      const uint64_t first = has_copies ? base[p] : p, end = has_copies ? base[p + 1] : p + 1;
      for (uint64_t v = first; v < end; ++v) std::copy(xyz, xyz + 3, grid_coords + v * 3);
    }
  if (cells != nullptr) {
    if (has_copies) {
      for (size_t i = 0; i < corners.position.size(); ++i)
        cells[i] = uint32_t(base[corners.position[i]] + corner_copy[i]);
    } else {
      // (The front part is already there: the front wrote its triangles into `cells`.)
      std::copy(irregular.begin(), irregular.end(), cells + size_t(front.triangle_count()) * 3);
    }
  }
  return Status::success();
}

}  // namespace gencode
