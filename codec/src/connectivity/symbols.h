// The connectivity stage's coded symbols and their adaptive models: the end marker ("another
// cell"), the place in the near list, the range index (a binary tree with an escape), the rank,
// the orientation flag, and method 1's counts and seeds.
#pragma once

#include <cstdint>

#include "connectivity/constants.h"
#include "range_coder.h"

namespace gencode {
namespace connectivity {

inline uint64_t zigzag(int64_t v) { return v >= 0 ? uint64_t(v) << 1 : (uint64_t(-(v + 1)) << 1) | 1; }
inline int64_t unzigzag(uint64_t v) { return (v & 1) ? -int64_t(v >> 1) - 1 : int64_t(v >> 1); }

// Range indices are coded as symbols of a binary tree of kRangeTreeBits levels (one model per
// tree node), offset so that the usual values sit mid-tree; the last symbol escapes to an
// Exp-Golomb code of the zigzagged index for the rare far apexes.
constexpr uint32_t kRangeTreeBits = 7;
constexpr uint32_t kRangeSymbols = 1u << kRangeTreeBits;
constexpr int64_t kRangeOffset = kRangeSymbols / 2;

struct Models {
  // [the face has a Delaunay apex (Prior::Delaunay; always 0 for the others)][cells already coded on
  // this face: 0, 1, 2+]. A face without one has no vertex beyond it nearby: a boundary.
  BitModel another[2][3];
  BitModel near[kNearCount];      // unary place in the near list, kNearCount = not in it
  BitModel near_first[kTieRows];  // Prior::Delaunay: the first place's bit, by the tie row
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

inline void encode_range(RangeEncoder& enc, Models& m, int64_t range) {
  const int64_t u = range == kRawApex ? -1 : range + kRangeOffset;
  const uint32_t symbol = u >= 0 && u < int64_t(kRangeSymbols) - 1 ? uint32_t(u) : kRangeSymbols - 1;
  for (uint32_t node = 1, b = kRangeTreeBits; b-- > 0;) {
    const uint32_t bit = (symbol >> b) & 1;
    enc.encode(m.range_tree[node], bit);
    node = node * 2 + bit;
  }
  if (symbol == kRangeSymbols - 1)
    encode_exp_golomb(enc, m.range_escape, range == kRawApex ? 0 : uint32_t(zigzag(range)));
}

inline bool decode_range(RangeDecoder& dec, Models& m, int64_t& range) {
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

}  // namespace connectivity
}  // namespace gencode
