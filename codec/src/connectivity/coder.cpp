// The connectivity coder: Lewiner et al., GEncode (2006), Algorithms 1 (gencode) and 2
// (gdecode), side by side.
//
// Stream order (the spec's "Connectivity section" gives every field): the cells with a repeated
// vertex (not simplices: no face structure); then, component by component, a seed cell and the
// advancing front: the front face tau of largest key pops; for each uncoded cell tau * w
// incident to tau: a 1 ("another cell"), w's place in tau's near list (or, past it, the range
// index of w and its rank in that range), and an orientation flag; then a 0 (with the manifold
// prior, only for a face left without its second cell: a boundary flag). Once every cell is
// coded nothing more is written. Method 1 (format 0.4, what the encoder writes) range-codes all
// of it after a flags byte, seeds as an increment and ranks by distance; method 0 (formats 0.2
// and 0.3) wrote indices as raw bits after the coded part, and is still decoded
// (legacy/method0.h: Algorithm 2 takes its indices from there).
//
// The Delaunay prior (the default) heads the near list with the face's Delaunay apex, the exact
// empty-sphere vertex beyond it, searched for past the 8 nearest; whether it exists is the end
// marker's context, and how close the runner-up's circumcentre lies is the first place's.
//
// Every geometric decision is exact integer arithmetic on grid coordinates: G(tau, w) =
// |k w - sum(tau)|^2 (k^2 times the squared distance to the barycentre) in 128 bits, the
// range index a fixed-point log2 of G (or of the cell's circumradius) over k^2 times tau's
// largest squared edge length; the binary64 values the spec defines (the tie rows) are
// computed in its order with contraction off.
//
// Where things are: the front (front.h), its near lists and priors (near_list.h), the apex
// ranges (apex_ranges.h, range_arithmetic.h), the coded symbols (symbols.h), the header
// (header.h), the encoder's incidence (incidence.h). Those are headers, included here: the
// decoder's per-cell calls must inline into Algorithm 2's loop.
#include "connectivity/coder.h"

#include <algorithm>
#include <string>

#include "byte_io.h"
#include "connectivity/apex_ranges.h"
#include "connectivity/constants.h"
#include "connectivity/front.h"
#include "connectivity/header.h"
#include "connectivity/incidence.h"
#include "connectivity/legacy/method0.h"
#include "connectivity/near_list.h"
#include "connectivity/symbols.h"
#include "connectivity/tuples.h"
#include "range_coder.h"

namespace gencode {
namespace connectivity {
namespace {

// The state both passes build and update identically: the front, the apex ranges over it and
// the near lists over both. attach() here, never front.attach(): a list gathered before an
// attach no longer holds.
struct State {
  Front front;
  ApexRanges ranges;
  NearList near;
  State(const Quantization& grid, const uint32_t* coords, size_t n, uint32_t cell_size,
        const ConnectivityOptions& options, bool manifold, size_t expected_cells)
      : front(grid, coords, n, cell_size, manifold, expected_cells),
        ranges(front, options),
        near(front, ranges, options.prior) {}
  void attach(const uint32_t* cell) {
    front.attach(cell);
    near.forget();
  }
};

// Algorithm 1, one encoding pass (method 1). With the manifold prior it returns false as soon as
// the input turns out not to satisfy it (a face with a third cell, or an apex that the prior
// filters out).
bool encode_pass(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count, uint32_t cell_size,
                 const uint32_t* cells, const Incidence& in, const ConnectivityOptions& options, bool manifold,
                 std::vector<uint8_t>& coded_bytes, std::vector<uint32_t>* decoded_cells) {
  const uint32_t k = cell_size - 1;
  const uint32_t index_bits = bit_length(vertex_count > 0 ? vertex_count - 1 : 0);
  RangeEncoder enc(coded_bytes);
  Models models;
  auto put_index = [&](uint32_t v) {
    if (index_bits > 0) enc.encode_bypass(v, index_bits);
  };
  encode_exp_golomb(enc, models.counts, uint32_t(in.irregular.size()));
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

  State state(grid, grid_coords, vertex_count, cell_size, options, manifold, in.regular.size());
  Front& front = state.front;
  std::vector<uint8_t> coded(in.regular.size(), 0);
  size_t remaining = in.regular.size(), next_seed = 0;
  struct Pending {
    uint32_t near;  // place in the near list, kNearCount when not in it
    int64_t range;  // when not in it: the range (or kRawApex) and rank
    uint32_t rank, cell, apex;
  };
  std::vector<Pending> pending;
  uint32_t tuple[kMaxCellSize];
  // The end marker's context row: the Delaunay prior asks whether the face has a Delaunay apex.
  const bool delaunay = options.prior == Prior::Delaunay && k >= 2;
  auto another_row = [&](uint32_t f) -> uint32_t {
    if (!delaunay) return 0;
    state.near.list(f);
    return state.near.delaunay_found() ? 1 : 0;
  };
  uint32_t previous_first = 0;
  while (remaining > 0) {
    while (coded[in.seed_order[next_seed].second]) ++next_seed;
    const uint32_t seed = in.seed_order[next_seed].second;
    const uint32_t* seed_cell = cells + size_t(in.regular[seed]) * cell_size;
    std::copy(seed_cell, seed_cell + cell_size, tuple);
    // The smallest vertex first (seeds come in increasing order of it: an increment), then each
    // next vertex the one of least rank by distance from the ones before.
    std::iter_swap(tuple, std::min_element(tuple, tuple + cell_size));
    encode_exp_golomb(enc, models.seed_first, tuple[0] - previous_first);
    previous_first = tuple[0];
    for (uint32_t i = 1; i < cell_size; ++i) {
      uint32_t best = i, best_rank = kMaxRank;
      for (uint32_t j = i; j < cell_size; ++j) {
        const uint32_t rank = state.ranges.seed_rank(tuple, i, tuple[j]);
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
    coded[seed] = 1;
    --remaining;
    emit(tuple);
    state.attach(tuple);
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
          const auto& near = state.near.list(f);
          const auto in_near = std::find(near.begin(), near.end(), apex);
          if (in_near != near.end()) {
            const uint32_t place = uint32_t(in_near - near.begin());
            pending.push_back({place, 0, 0, r, apex});
            continue;
          }
          const int64_t range = state.ranges.range_of(f, apex);
          const uint32_t rank = state.ranges.rank_of(f, range, apex);
          if (rank >= kMaxRank)  // a crowded range: the raw index instead
            pending.push_back({kNearCount, kRawApex, 0, r, apex});
          else pending.push_back({kNearCount, range, rank, r, apex});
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
        const uint32_t tie = delaunay ? state.near.tie_row() : 0;  // another_row(f) built f's near list
        for (uint32_t i = 0; i < kNearCount; ++i) {
          enc.encode(i == 0 && delaunay ? models.near_first[tie] : models.near[i], i < p.near);
          if (i >= p.near) break;
        }
        if (p.near == kNearCount) {
          encode_range(enc, models, p.range);
          if (p.range == kRawApex) put_index(p.apex);
          else encode_exp_golomb(enc, models.rank, p.rank);
        }
        front.base_tuple(f, p.apex, tuple);
        const uint32_t flip = permutation_parity(cells + size_t(in.regular[p.cell]) * cell_size, tuple, cell_size);
        enc.encode(models.orientation, flip);
        if (flip) std::swap(tuple[0], tuple[1]);
        emit(tuple);
        state.attach(tuple);
        coded[p.cell] = 1;
        --remaining;
        ++count;
        if (remaining == 0) break;
      }
      // The end marker; with the manifold prior a face takes one cell at most, and the marker
      // only follows an empty face: it is the paper's boundary flag.
      if (remaining > 0 && !(manifold && count == 1))
        enc.encode(models.another[another_row(f)][std::min(count, 2u)], 0);
    }
  }
  enc.finish_short();
  return true;
}

// Algorithm 2: decodes the cells after the header. Indices is where the raw vertex indices and
// the seeds come from: PackedIndices (method 1, below) or legacy::Method0Indices. Cells is the
// sink (VectorCells or BufferCells, below).
template <class Indices, class Cells>
Status decode_cells(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                    const ConnectivityHeader& header, RangeDecoder& dec, Models& models, Indices& indices,
                    Cells& cells) {
  const uint32_t cell_size = header.cell_size;
  const uint64_t cell_count = header.cell_count;
  const bool manifold = header.manifold;
  uint64_t irregular = 0;
  Status st = indices.irregular_count(header, dec, irregular);
  if (!st) return st;
  if (irregular > cell_count) return Status::failure("connectivity section: more irregular cells than cells");
  if (!cells.make_room(size_t(cell_count) * cell_size))
    return Status::failure("connectivity section: " + std::to_string(cell_count) + " cells exceed the output");
  for (uint64_t c = 0; c < irregular; ++c)
    for (uint32_t j = 0; j < cell_size; ++j) {
      uint32_t v;
      if (!indices.read_index(v)) return Status::failure("connectivity section: bad or truncated irregular cell");
      cells.append(&v, 1);
    }

  State state(grid, grid_coords, vertex_count, cell_size, header.options, manifold, size_t(cell_count - irregular));
  Front& front = state.front;
  NearList& near = state.near;
  const bool delaunay = header.options.prior == Prior::Delaunay && cell_size >= 3;
  uint64_t remaining = cell_count - irregular;
  uint32_t tuple[kMaxCellSize];
  while (remaining > 0) {
    if (const char* error = indices.read_seed(tuple, cell_size, state.ranges)) return Status::failure(error);
    if (has_repeated_vertex(tuple, cell_size))
      return Status::failure("connectivity section: seed cell repeats a vertex");
    cells.append(tuple, cell_size);
    --remaining;
    state.attach(tuple);
    while (remaining > 0 && !front.empty()) {
      const uint32_t f = front.pop();
      if (front.complete(f)) continue;
      for (uint32_t count = 0; remaining > 0 && !(manifold && count == 1); ++count) {
        // The Delaunay prior needs the near list first: whether it found a Delaunay apex is the
        // end marker's context. The others build it only for an apex in it.
        if (delaunay) near.delaunay_context(f);
        const uint32_t row = delaunay && near.delaunay_found() ? 1 : 0;
        if (!dec.decode(models.another[row][std::min(count, 2u)])) break;
        uint32_t place = 0, apex = 0;
        if (delaunay && dec.decode(models.near_first[near.tie_row()])) {
          ++place;
          while (place < kNearCount && dec.decode(models.near[place])) ++place;
        } else if (!delaunay) {
          while (place < kNearCount && dec.decode(models.near[place])) ++place;
        }
        if (place < kNearCount) {
          apex = near.apex(f, place);
          if (apex == UINT32_MAX) return Status::failure("connectivity section: a place beyond the near list");
        } else {
          int64_t range = 0;
          uint32_t rank = 0;
          if (!decode_range(dec, models, range))
            return Status::failure("connectivity section: range index out of bounds");
          if (range == kRawApex) {
            if (!indices.read_index(apex) || front.excluded(f, apex))
              return Status::failure("connectivity section: a bad raw apex");
          } else {
            if (!decode_exp_golomb(dec, models.rank, kMaxRank - 1, rank) ||
                (apex = state.ranges.ranked_candidate(f, range, rank)) == UINT32_MAX)
              return Status::failure("connectivity section: an apex rank beyond its candidates");
          }
        }
        front.base_tuple(f, apex, tuple);
        if (dec.decode(models.orientation)) std::swap(tuple[0], tuple[1]);
        if (dec.overrun()) return Status::failure("connectivity section is truncated");
        cells.append(tuple, cell_size);
        state.attach(tuple);
        --remaining;
      }
    }
  }
  return indices.finish(dec);
}

// Method 1's indices: bypass bits of the range coder; seeds as an increment of their first
// vertex and ranks by distance for the others (Algorithm 1's seed coding, reversed).
class PackedIndices {
 public:
  PackedIndices(RangeDecoder& dec, Models& models, size_t vertex_count)
      : dec_(dec),
        models_(models),
        vertex_count_(vertex_count),
        index_bits_(bit_length(vertex_count > 0 ? vertex_count - 1 : 0)) {}

  static constexpr uint32_t kVirtualZeros = gencode::kVirtualZeros;  // the short flush

  Status irregular_count(const ConnectivityHeader& header, RangeDecoder& dec, uint64_t& irregular) {
    uint32_t count = 0;
    if (!decode_exp_golomb(dec, models_.counts, uint32_t(std::min<uint64_t>(header.cell_count, UINT32_MAX)), count))
      return Status::failure("connectivity section: more irregular cells than cells");
    irregular = count;
    return Status::success();
  }
  bool read_index(uint32_t& v) {
    v = index_bits_ > 0 ? dec_.decode_bypass(index_bits_) : 0;
    return v < vertex_count_ && !dec_.overrun();
  }
  // A seed cell; an error message, or null.
  const char* read_seed(uint32_t* tuple, uint32_t cell_size, ApexRanges& ranges) {
    uint32_t step = 0;
    if (!decode_exp_golomb(dec_, models_.seed_first, uint32_t(vertex_count_ - 1 - previous_first_), step))
      return "connectivity section: a seed vertex beyond the vertices";
    tuple[0] = previous_first_ += step;
    for (uint32_t i = 1; i < cell_size; ++i) {
      uint32_t rank = 0;
      if (!decode_exp_golomb(dec_, models_.seed_rank, kMaxRank - 1, rank))
        return "connectivity section: a seed rank out of bounds";
      if (rank == kMaxRank - 1) {
        if (!read_index(tuple[i])) return "connectivity section: bad or truncated seed cell";
      } else if ((tuple[i] = ranges.seed_vertex(tuple, i, rank)) == UINT32_MAX) {
        return "connectivity section: a seed rank beyond the vertices";
      }
    }
    if (dec_.decode_bypass(1)) std::swap(tuple[0], tuple[1]);
    if (dec_.overrun()) return "connectivity section is truncated";
    return nullptr;
  }
  Status finish(const RangeDecoder& dec) const {
    if (dec.overrun()) return Status::failure("connectivity section is truncated");
    if (!dec.consumed_all()) return Status::failure("connectivity section: unused bytes after the coded part");
    return Status::success();
  }

 private:
  RangeDecoder& dec_;
  Models& models_;
  size_t vertex_count_;
  uint32_t index_bits_;
  uint32_t previous_first_ = 0;
};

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

// The header, then Algorithm 2 with the method's indices.
template <class Cells>
Status decode_section(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count, const uint8_t* data,
                      size_t size, const Limits& limits, uint32_t& cell_size, Cells& cells) {
  ConnectivityHeader header;
  const Status st = connectivity_read_header(data, size, grid.dimension, vertex_count, limits, header);
  cell_size = header.cell_size;
  if (!st) return st;
  const uint8_t* coded = data + header.coded_offset;
  Models models;
  if (header.method == kMethodPacked) {
    RangeDecoder dec(coded, header.coded_size, PackedIndices::kVirtualZeros);
    PackedIndices indices(dec, models, vertex_count);
    return decode_cells(grid, grid_coords, vertex_count, header, dec, models, indices, cells);
  }
  RangeDecoder dec(coded, header.coded_size, legacy::Method0Indices::kVirtualZeros);
  legacy::Method0Indices indices(coded + header.coded_size, size - header.coded_offset - header.coded_size,
                                 vertex_count, bit_length(vertex_count > 0 ? vertex_count - 1 : 0));
  return decode_cells(grid, grid_coords, vertex_count, header, dec, models, indices, cells);
}

}  // namespace
}  // namespace connectivity

using namespace connectivity;

void connectivity_encode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count, uint32_t cell_size,
                         const uint32_t* cells, size_t cell_count, const ConnectivityOptions& options,
                         std::vector<uint8_t>& out, std::vector<uint32_t>* decoded_cells) {
  Incidence in;
  build_incidence(cells, cell_count, cell_size, in);
  std::vector<uint8_t> coded_bytes;
  bool manifold = in.at_most_two;
  if (manifold &&
      !encode_pass(grid, grid_coords, vertex_count, cell_size, cells, in, options, true, coded_bytes, decoded_cells)) {
    manifold = false;
    coded_bytes.clear();
  }
  if (!manifold)
    encode_pass(grid, grid_coords, vertex_count, cell_size, cells, in, options, false, coded_bytes, decoded_cells);
  connectivity_write_header(cell_size, cell_count, options, manifold, out);
  out.insert(out.end(), coded_bytes.begin(), coded_bytes.end());
}

Status connectivity_decode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                           const uint8_t* data, size_t size, const Limits& limits, uint32_t& cell_size,
                           std::vector<uint32_t>& cells) {
  cells.clear();
  VectorCells into{cells};
  const Status st = decode_section(grid, grid_coords, vertex_count, data, size, limits, cell_size, into);
  if (!st) cells.clear();
  return st;
}

Status connectivity_decode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                           const uint8_t* data, size_t size, const Limits& limits, uint32_t& cell_size, uint32_t* cells,
                           size_t capacity) {
  BufferCells into{cells, capacity};
  return decode_section(grid, grid_coords, vertex_count, data, size, limits, cell_size, into);
}

void connectivity_range_probe(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                              uint32_t cell_size, const ConnectivityOptions& options, const uint32_t* cell,
                              uint32_t omitted, int64_t range, std::vector<uint32_t>& candidates,
                              std::vector<int64_t>& ranges) {
  State state(grid, grid_coords, vertex_count, cell_size, options, false, 1);
  state.attach(cell);  // faces 0 .. k in order: face `omitted` lacks cell[omitted]
  candidates.clear();
  state.ranges.visit_range(omitted, range, [&](uint32_t v) {
    candidates.push_back(v);
    return true;
  });
  ranges.assign(vertex_count, kRawApex);
  for (uint32_t v = 0; v < vertex_count; ++v)
    if (!state.front.excluded(omitted, v)) ranges[v] = state.ranges.range_of(omitted, v);
}

}  // namespace gencode
