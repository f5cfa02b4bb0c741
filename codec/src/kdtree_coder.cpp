// KdTreeCoder, after Lewiner et al., "GEncode: Geometry-driven compression for general meshes",
// section 3, "Synthesis proposal".
//
// The grid [0, 2^N)^d is halved level by level, the axes cycling 0, 1, ..., d-1, 0, ... and the
// most significant bit first, so level l splits axis l mod d at bit N-1-floor(l/d). A node that
// holds several points ("many") is coded by the paper's six symbols, the states of its two
// halves: ++, +1, 1+, 11, +0, 0+ (empty 0, lone 1, many +). A node that holds one point ("lone")
// spends one bit per remaining level, as Gandoin & Devillers do; a many node that reaches the
// last level is a grid point holding several coincident vertices, and codes their number.
// Departures from the paper, kept because they measured smaller (bench numbers in the README):
//  * halves that lie beyond the per-axis extent stored in the header are known to be empty, and
//    nothing is coded for them (flat or elongated models do not pay for the empty part of the
//    cube grid);
//  * the six-symbol code is binarised, and each binary decision has a context made of the level
//    and of the state of the node's sibling.
// The traversal is depth first, low half before high half, so the decoded order is the order of
// the points' bit-interleaved keys.
#include "kdtree_coder.h"

#include <algorithm>
#include <numeric>

#include "range_coder.h"

namespace gencode {

namespace {

enum Kind : uint8_t { kEmpty = 0, kLone = 1, kMany = 2 };

// All adaptive models of the geometry section, laid out exactly as the spec's context table.
struct KdModels {
  explicit KdModels(uint32_t levels)
      : one_empty(levels * 3), which_empty(levels * 3), low_lone(levels * 3),
        high_lone(levels * 6) {}
  std::vector<BitModel> one_empty;    // [level][sibling kind]: is one half empty?
  std::vector<BitModel> which_empty;  // [level][sibling kind]: 0 = high half empty, 1 = low
  std::vector<BitModel> low_lone;     // [level][sibling kind]: low half lone (1) or many (0)
  std::vector<BitModel> high_lone;    // [level][sibling kind][low half lone]
  BitModel multiplicity[kExpGolombContexts];
};

struct Schedule {
  uint32_t dimension, bits, levels;
  uint32_t axis(uint32_t level) const { return level % dimension; }
  uint32_t bit(uint32_t level) const { return bits - 1 - level / dimension; }
};

// True when the two nodes' points differ first at a bit that orders p before q in the
// interleaved key: the most significant differing bit, axis order breaking ties.
struct KdLess {
  const uint32_t* coords;
  uint32_t dimension;
  bool operator()(uint32_t i, uint32_t j) const {
    const uint32_t* p = coords + size_t(i) * dimension;
    const uint32_t* q = coords + size_t(j) * dimension;
    uint32_t best_axis = 0, best_diff = 0;
    for (uint32_t a = 0; a < dimension; ++a) {
      const uint32_t diff = p[a] ^ q[a];
      // diff has a higher top bit than best_diff exactly when diff > best_diff and
      // (diff ^ best_diff) > best_diff; equal top bits keep the earlier axis.
      if (diff > best_diff && (diff ^ best_diff) > best_diff) {
        best_axis = a;
        best_diff = diff;
      }
    }
    if (best_diff == 0) return i < j;  // coincident: input order
    return p[best_axis] < q[best_axis];
  }
};

struct EncNode {
  uint32_t begin, end;
  uint32_t level;
  uint8_t sibling;
};

struct DecNode {
  uint32_t level;
  uint8_t kind, sibling;
};

inline Kind kind_of(uint32_t count) { return count == 0 ? kEmpty : count == 1 ? kLone : kMany; }

}  // namespace

void kdtree_encode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count,
                   std::vector<uint32_t>& order, std::vector<uint8_t>& out) {
  const uint32_t d = grid.dimension;
  const Schedule sched{d, grid.bits, d * grid.bits};
  order.resize(vertex_count);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), KdLess{grid_coords, d});

  RangeEncoder enc(out);
  KdModels models(sched.levels);
  const uint32_t* extent = grid.extent.data();
  auto coord = [&](uint32_t sorted_index, uint32_t axis) {
    return grid_coords[size_t(order[sorted_index]) * d + axis];
  };

  std::vector<EncNode> stack;
  stack.reserve(sched.levels + 2);
  if (vertex_count > 0) stack.push_back({0, uint32_t(vertex_count), 0, kEmpty});
  while (!stack.empty()) {
    const EncNode node = stack.back();
    stack.pop_back();
    const uint32_t count = node.end - node.begin;
    if (count == 1) {
      for (uint32_t l = node.level; l < sched.levels; ++l) {
        const uint32_t a = sched.axis(l), b = sched.bit(l);
        const uint32_t q = coord(node.begin, a);
        const uint32_t lo = (q >> b >> 1 << 1) << b;  // the cell's low corner on axis a
        if (uint64_t(lo) + (uint64_t(1) << b) <= extent[a]) enc.encode_bypass((q >> b) & 1, 1);
      }
      continue;
    }
    if (node.level == sched.levels) {
      encode_exp_golomb(enc, models.multiplicity, count - 2);
      continue;
    }
    const uint32_t a = sched.axis(node.level), b = sched.bit(node.level);
    const uint32_t first = coord(node.begin, a);
    const uint32_t lo = (first >> b >> 1 << 1) << b;
    // Points of a node share every bit above b on every axis, so bit b of axis a is sorted.
    uint32_t lo_n = node.begin, hi_n = node.end;
    while (lo_n < hi_n) {
      const uint32_t mid = lo_n + (hi_n - lo_n) / 2;
      if ((coord(mid, a) >> b) & 1)
        hi_n = mid;
      else
        lo_n = mid + 1;
    }
    const uint32_t split = lo_n;
    const Kind low = kind_of(split - node.begin), high = kind_of(node.end - split);
    if (uint64_t(lo) + (uint64_t(1) << b) <= extent[a]) {
      const uint32_t ctx = node.level * 3 + node.sibling;
      const bool one_empty = low == kEmpty || high == kEmpty;
      enc.encode(models.one_empty[ctx], one_empty);
      if (one_empty) {
        enc.encode(models.which_empty[ctx], low == kEmpty);
      } else {
        enc.encode(models.low_lone[ctx], low == kLone);
        enc.encode(models.high_lone[ctx * 2 + (low == kLone)], high == kLone);
      }
    }
    const uint32_t next = node.level + 1;
    if (high != kEmpty) stack.push_back({split, node.end, next, uint8_t(low)});
    if (low != kEmpty) stack.push_back({node.begin, split, next, uint8_t(high)});
  }
  enc.finish();
}

Status kdtree_decode(const Quantization& grid, size_t vertex_count, const uint8_t* data,
                     size_t size, uint32_t* grid_coords) {
  const uint32_t d = grid.dimension;
  const Schedule sched{d, grid.bits, d * grid.bits};
  const uint32_t* extent = grid.extent.data();
  RangeDecoder dec(data, size);
  KdModels models(sched.levels);

  // Each stack slot owns the low corner of its cell; the stack never holds more than one node
  // per level plus the root.
  std::vector<DecNode> stack;
  std::vector<uint32_t> corners;
  stack.reserve(sched.levels + 2);
  corners.reserve(size_t(sched.levels + 2) * d);
  auto push = [&](const DecNode& n, const uint32_t* corner) {
    stack.push_back(n);
    corners.insert(corners.end(), corner, corner + d);
  };
  std::vector<uint32_t> cell(d, 0);

  // committed = points already written + the least the pending nodes must still hold (1 per
  // lone node, 2 per many node); it never exceeds vertex_count in a valid stream.
  uint64_t written = 0, committed = 0;
  if (vertex_count > 0) {
    push({0, uint8_t(vertex_count == 1 ? kLone : kMany), kEmpty}, cell.data());
    committed = vertex_count == 1 ? 1 : 2;
  }
  auto emit = [&](const uint32_t* p, uint64_t copies) {
    for (uint64_t c = 0; c < copies; ++c, ++written)
      std::copy(p, p + d, grid_coords + written * d);
  };

  while (!stack.empty()) {
    const DecNode node = stack.back();
    stack.pop_back();
    std::copy(corners.end() - d, corners.end(), cell.begin());
    corners.resize(corners.size() - d);

    if (node.kind == kLone) {
      for (uint32_t l = node.level; l < sched.levels; ++l) {
        const uint32_t a = sched.axis(l), b = sched.bit(l);
        if (uint64_t(cell[a]) + (uint64_t(1) << b) <= extent[a] && dec.decode_bypass(1))
          cell[a] += uint32_t(1) << b;
      }
      if (dec.overrun()) return Status::failure("geometry section is truncated");
      emit(cell.data(), 1);
      continue;
    }
    if (node.level == sched.levels) {
      uint32_t extra = 0;
      const uint64_t room = vertex_count - committed;  // committed counts this node as 2
      if (!decode_exp_golomb(dec, models.multiplicity, uint32_t(std::min<uint64_t>(room, 0xFFFFFFFFu)), extra))
        return Status::failure("geometry section: a grid point holds more vertices than the header declares");
      if (dec.overrun()) return Status::failure("geometry section is truncated");
      committed += extra;
      emit(cell.data(), uint64_t(extra) + 2);
      continue;
    }
    const uint32_t a = sched.axis(node.level), b = sched.bit(node.level);
    Kind low = kMany, high = kEmpty;
    if (uint64_t(cell[a]) + (uint64_t(1) << b) <= extent[a]) {
      const uint32_t ctx = node.level * 3 + node.sibling;
      if (dec.decode(models.one_empty[ctx])) {
        if (dec.decode(models.which_empty[ctx])) std::swap(low, high);
      } else {
        low = dec.decode(models.low_lone[ctx]) ? kLone : kMany;
        high = dec.decode(models.high_lone[ctx * 2 + (low == kLone)]) ? kLone : kMany;
        committed += uint64_t(low) + uint64_t(high) - 2;
        if (committed > vertex_count)
          return Status::failure("geometry section describes more vertices than the header declares");
      }
    }
    const uint32_t next = node.level + 1;
    if (high != kEmpty) {
      cell[a] += uint32_t(1) << b;
      push({next, uint8_t(high), uint8_t(low)}, cell.data());
      cell[a] -= uint32_t(1) << b;
    }
    if (low != kEmpty) push({next, uint8_t(low), uint8_t(high)}, cell.data());
  }
  if (dec.overrun()) return Status::failure("geometry section is truncated");
  if (written != vertex_count)
    return Status::failure("geometry section holds " + std::to_string(written) +
                           " vertices, the header declares " + std::to_string(vertex_count));
  return Status::success();
}

}  // namespace gencode
