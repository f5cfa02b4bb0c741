// KdTreeCoder, after Lewiner et al., "GEncode: Geometry-driven compression for general meshes",
// section 3, "Synthesis proposal".
//
// The grid [0, 2^N)^d is halved level by level, the axes cycling 0, 1, ..., d-1, 0, ... and the
// most significant bit first, so level l splits axis l mod d at bit N-1-floor(l/d). A node that
// holds several points ("many") is coded by the paper's six symbols, the states of its two
// halves: ++, +1, 1+, 11, +0, 0+ (empty 0, lone 1, many +). A node that holds one point ("lone")
// spends one bit per remaining level, as Gandoin & Devillers do; a many node that reaches the
// last level is a grid point holding several coincident vertices, and codes their number.
// Departures from the paper, kept because they measured better (bench numbers in the README):
//  * halves that lie beyond the per-axis extent stored in the header are known to be empty, and
//    nothing is coded for them (flat or elongated models do not pay for the empty part of the
//    cube grid);
//  * the six-symbol code is binarised, and each binary decision has a context made of the level
//    and of the state of the node's sibling; the one decision that measured incompressible
//    (which half of a one-sided split is empty) is stored raw;
//  * bits that no context predicts go to a raw bit stream beside the range-coded one: a lone
//    point's bits, axis by axis, are then read a word at a time. Optionally the first levels
//    below a lone node are range coded with the previous point as context (context_levels).
//    Raw bits keep decoding faster than Draco's kd-tree decoder; the context levels trade that
//    speed for a fraction of a percent of size.
// The traversal is depth first, low half before high half, so the decoded order is the order of
// the points' bit-interleaved keys.
#include "kdtree_coder.h"

#include <algorithm>
#include <numeric>

#include "byte_io.h"
#include "message.h"
#include "range_coder.h"

namespace gencode {

namespace {

enum Kind : uint8_t { kEmpty = 0, kLone = 1, kMany = 2 };

// All adaptive models of the geometry section, laid out exactly as the spec's context table.
struct KdModels {
  explicit KdModels(uint32_t levels) : one_empty(levels * 3), low_lone(levels * 3), high_lone(levels * 6) {}
  std::vector<BitModel> one_empty;  // [level][sibling kind]: is one half empty?
  std::vector<BitModel> low_lone;   // [level][sibling kind]: low half lone (1) or many (0)
  std::vector<BitModel> high_lone;  // [level][sibling kind][low half lone]
  BitModel multiplicity[kExpGolombContexts];
  // [levels since the node became lone, in passes over the axes (0, 1, 2, 3+)]
  // [where the previously decoded point lies on this axis, relative to the cell: 7 classes]
  BitModel lone_bit[4][7];
};

// The previous point in decoding order is the nearest point in key order: usually a spatial
// neighbour. Its coordinate, relative to the halves of the lone point's cell on the split
// axis, predicts the next bit: 0 far below, 1 just below, 2 in the low half, 3 in the high
// half, 4 just above, 5 far above (distances in half-cell widths), 6 no previous point.
inline uint32_t neighbour_class(const uint32_t* prev, uint32_t axis, uint32_t lo, uint32_t b) {
  if (prev == nullptr) return 6;
  const int64_t t = (int64_t(prev[axis]) - int64_t(lo)) >> b;  // floor division by 2^b
  return uint32_t((t < -2 ? -2 : t > 3 ? 3 : t) + 2);
}

struct Schedule {
  uint32_t dimension, bits, levels;
  uint32_t axis(uint32_t level) const { return level % dimension; }
  uint32_t bit(uint32_t level) const { return bits - 1 - level / dimension; }
};

// The number of bits of axis a not yet split at level l (levels l.. split them): bits
// raw_top_bit - 1 down to 0.
inline uint32_t raw_top_bit(const Schedule& s, uint32_t level, uint32_t axis) {
  // Axis a's next split at or after `level` is at bit s.bit(level) if a >= level mod d, else one lower.
  const uint32_t b = s.bit(level);
  return axis >= s.axis(level) ? b + 1 : b;
}

// Walks the levels below a lone node without a division per level (they dominate otherwise).
// pass counts whole passes over the d axes since the node became lone, capped at 3: the model
// index of the context-coded levels.
struct LevelCursor {
  uint32_t axis, bit, pass = 0, in_pass = 0;
  uint32_t dimension;
  LevelCursor(const Schedule& s, uint32_t level) : axis(s.axis(level)), bit(s.bit(level)), dimension(s.dimension) {}
  void next() {
    if (++axis == dimension) axis = 0, --bit;
    if (++in_pass == dimension) in_pass = 0, pass += pass < 3;
  }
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

void kdtree_encode(const Quantization& grid, const uint32_t* grid_coords, size_t vertex_count, uint32_t context_levels,
                   std::vector<uint32_t>& order, std::vector<uint8_t>& out) {
  const uint32_t d = grid.dimension;
  const Schedule sched{d, grid.bits, d * grid.bits};
  order.resize(vertex_count);
  if (size_t(d) * grid.bits <= 64) {
    // The interleaved key fits a word: sorting (key, index) pairs is several times faster than
    // comparing coordinates, and the index keeps coincident points in input order.
    std::vector<std::pair<uint64_t, uint32_t>> keys(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) {
      const uint32_t* p = grid_coords + i * d;
      uint64_t key = 0;
      for (uint32_t b = grid.bits; b-- > 0;)
        for (uint32_t a = 0; a < d; ++a) key = (key << 1) | ((p[a] >> b) & 1);
      keys[i] = {key, uint32_t(i)};
    }
    std::sort(keys.begin(), keys.end());
    for (size_t i = 0; i < vertex_count; ++i) order[i] = keys[i].second;
  } else {
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), KdLess{grid_coords, d});
  }

  std::vector<uint8_t> coded;
  RangeEncoder enc(coded);
  RawBitWriter raw;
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
      const uint32_t* p = grid_coords + size_t(order[node.begin]) * d;
      const uint32_t* prev = node.begin > 0 ? grid_coords + size_t(order[node.begin - 1]) * d : nullptr;
      LevelCursor c(sched, node.level);
      uint32_t l = node.level;
      for (; l < sched.levels && l - node.level < context_levels; ++l, c.next()) {
        const uint32_t a = c.axis, b = c.bit;
        const uint32_t lo = (p[a] >> b >> 1 << 1) << b;  // the cell's low corner on axis a
        if (uint64_t(lo) + (uint64_t(1) << b) > extent[a]) continue;
        enc.encode(models.lone_bit[c.pass][neighbour_class(prev, a, lo, b)], (p[a] >> b) & 1);
      }
      // The rest, raw, axis by axis: for each axis its remaining bits, most significant first,
      // each one only when its high half is possible.
      for (uint32_t a = 0; a < d && l < sched.levels; ++a) {
        const uint32_t top = raw_top_bit(sched, l, a);  // bits top-1 .. 0 of axis a remain
        const uint32_t known = p[a] >> top << top;
        if (uint64_t(known) + (uint64_t(1) << top) - 1 <= extent[a]) {
          raw.put_bits(p[a], top);  // the whole cell is inside the extent: every bit is coded
          continue;
        }
        for (uint32_t b = top; b-- > 0;) {
          const uint32_t lo = (p[a] >> b >> 1 << 1) << b;
          if (uint64_t(lo) + (uint64_t(1) << b) <= extent[a]) raw.put((p[a] >> b) & 1);
        }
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
      if ((coord(mid, a) >> b) & 1) hi_n = mid;
      else lo_n = mid + 1;
    }
    const uint32_t split = lo_n;
    const Kind low = kind_of(split - node.begin), high = kind_of(node.end - split);
    if (uint64_t(lo) + (uint64_t(1) << b) <= extent[a]) {
      const uint32_t ctx = node.level * 3 + node.sibling;
      const bool one_empty = low == kEmpty || high == kEmpty;
      enc.encode(models.one_empty[ctx], one_empty);
      if (one_empty) {
        raw.put(low == kEmpty);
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
  const std::vector<uint8_t> raw_bytes = raw.finish();
  ByteWriter w(out);
  w.u8(context_levels);
  w.varint(coded.size());
  w.bytes(coded.data(), coded.size());
  w.bytes(raw_bytes.data(), raw_bytes.size());
}

namespace {

// One point's d coordinates: inline for 3D, where the library call that std::copy of a run-time
// length becomes cost 15% of the geometry decoder's instructions (horse: 29.9 M -> 25.5 M).
inline void copy_point(const uint32_t* from, uint32_t d, uint32_t* to) {
  if (d == 3) {
    to[0] = from[0], to[1] = from[1], to[2] = from[2];
    return;
  }
  std::copy(from, from + d, to);
}

}  // namespace

Status kdtree_decode(const Quantization& grid, size_t vertex_count, const uint8_t* data, size_t size,
                     uint32_t* grid_coords) {
  const uint32_t d = grid.dimension;
  const Schedule sched{d, grid.bits, d * grid.bits};
  const uint32_t* extent = grid.extent.data();
  ByteReader header(data, size);
  const uint32_t context_levels = header.u8();
  const uint64_t coded_size = header.varint();
  if (header.failed()) return failure("geometry section: truncated header");
  if (coded_size > header.remaining()) return failure("geometry section: the coded part is larger than the section");
  const uint8_t* coded = data + header.position();
  RangeDecoder dec(coded, size_t(coded_size));
  RawBitReader raw(coded + coded_size, header.remaining() - size_t(coded_size));
  KdModels models(sched.levels);

  // Each stack slot owns the low corner of its cell; the stack never holds more than one node
  // per level plus the root, so it is allocated once.
  const size_t capacity = size_t(sched.levels) + 2;
  std::vector<DecNode> stack(capacity);
  std::vector<uint32_t> corners(capacity * d);
  size_t top = 0;
  auto push = [&](const DecNode& n, const uint32_t* corner) {
    stack[top] = n;
    copy_point(corner, d, corners.data() + top * d);
    ++top;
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
    for (uint64_t c = 0; c < copies; ++c, ++written) copy_point(p, d, grid_coords + written * d);
  };

  while (top > 0) {
    --top;
    const DecNode node = stack[top];
    copy_point(corners.data() + top * d, d, cell.data());

    if (node.kind == kLone) {
      const uint32_t* prev = written > 0 ? grid_coords + (written - 1) * d : nullptr;
      LevelCursor c(sched, node.level);
      uint32_t l = node.level;
      for (; l < sched.levels && l - node.level < context_levels; ++l, c.next()) {
        const uint32_t a = c.axis, b = c.bit;
        if (uint64_t(cell[a]) + (uint64_t(1) << b) > extent[a]) continue;
        cell[a] += dec.decode(models.lone_bit[c.pass][neighbour_class(prev, a, cell[a], b)]) << b;
      }
      for (uint32_t a = 0; a < d && l < sched.levels; ++a) {
        const uint32_t top = raw_top_bit(sched, l, a);
        if (uint64_t(cell[a]) + (uint64_t(1) << top) - 1 <= extent[a]) {
          cell[a] += raw.get_bits(top);
          continue;
        }
        for (uint32_t b = top; b-- > 0;)
          if (uint64_t(cell[a]) + (uint64_t(1) << b) <= extent[a]) cell[a] += raw.get() << b;
      }
      if (dec.overrun() || raw.overrun()) return failure("geometry section is truncated");
      emit(cell.data(), 1);
      continue;
    }
    if (node.level == sched.levels) {
      uint32_t extra = 0;
      const uint64_t room = vertex_count - committed;  // committed counts this node as 2
      if (!decode_exp_golomb(dec, models.multiplicity, uint32_t(std::min<uint64_t>(room, 0xFFFFFFFFu)), extra))
        return failure("geometry section: a grid point holds more vertices than the header declares");
      if (dec.overrun()) return failure("geometry section is truncated");
      committed += extra;
      emit(cell.data(), uint64_t(extra) + 2);
      continue;
    }
    const uint32_t a = sched.axis(node.level), b = sched.bit(node.level);
    Kind low = kMany, high = kEmpty;
    if (uint64_t(cell[a]) + (uint64_t(1) << b) <= extent[a]) {
      const uint32_t ctx = node.level * 3 + node.sibling;
      if (dec.decode(models.one_empty[ctx])) {
        if (raw.get()) std::swap(low, high);
      } else {
        low = dec.decode(models.low_lone[ctx]) ? kLone : kMany;
        high = dec.decode(models.high_lone[ctx * 2 + (low == kLone)]) ? kLone : kMany;
        committed += uint64_t(low) + uint64_t(high) - 2;
        if (committed > vertex_count)
          return failure("geometry section describes more vertices than the header declares");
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
  if (dec.overrun() || raw.overrun()) return failure("geometry section is truncated");
  if (raw.bytes_used() != raw.size())
    return failure({"geometry section: ", raw.size() - raw.bytes_used(), " unused bytes after the raw bits"});
  if (written != vertex_count)
    return failure({"geometry section holds ", written, " vertices, the header declares ", vertex_count});
  return Status::success();
}

}  // namespace gencode
