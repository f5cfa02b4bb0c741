// SurfaceFront: the mixed method's advancing front over a triangle complex of any topology,
// shared by the encoder and the decoder so that both see the same state: the decoded positions
// and triangles, a table of edges with their number of decoded triangles, the front (the edges
// with exactly one decoded triangle, linked per vertex, newest first), the stack of gates, and a
// hash grid of the decoded positions for the apexes that are not front neighbours.
//
// An edge is "closed" once a gate on it has coded that no further triangle uses it; a closed
// edge never takes another triangle, in a valid stream. Cost: O(1) per triangle and per gate;
// the candidate lists are capped (kMaxNeighbours per endpoint, kMaxNearVisits per search), so a
// hostile stream cannot make the decoder scan more than a constant per symbol.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "exact/int128.h"
#include "hot_inline.h"
#include "large_table.h"

namespace gencode {

constexpr uint32_t kNoIndex = 0xFFFFFFFFu;
constexpr uint32_t kMaxNeighbours = 16;   // front edges looked at per endpoint of a gate
constexpr uint32_t kMaxNearVisits = 256;  // positions looked at by one near-vertex search
constexpr uint32_t kMaxNearCandidates = 32;

struct EdgeState {
  uint32_t lo, hi;  // vertex indices, lo < hi
  // Its entries in the front lists (a FrontLinks pair, see SurfaceFront::links_), kNoIndex when
  // it is not on the front (count != 1 or closed).
  uint32_t links;
  // Decoded triangles on the edge, saturating at 3: the pass tells only 1, 2 and more apart.
  uint8_t count;
  uint8_t closed;
};

// A gate: an edge of a decoded triangle. Its slot (the edge is (t[slot], t[slot + 1]), the
// opposite vertex t[slot + 2]) follows from the edge's ends (gate_slot). The stack holds about
// half a gate a triangle on grids (8.4M at 10^7 triangles): 8 bytes a gate, and the edge id
// carried here rather than kept for every slot of every triangle (12 bytes a triangle).
struct Gate {
  uint32_t triangle;
  uint32_t edge;
};

class SurfaceFront {
 public:
  // Sizes every table for the counts a (validated) header announces. triangle_buffer: where the
  // triangles go, room for 3 * triangles values (the decoder's cells output: its front part is
  // the triangles' positions, so they are not kept a second time, 12 bytes a triangle); null:
  // a table of its own.
  void reserve(size_t vertices, size_t triangles, uint32_t search_shift, uint32_t* triangle_buffer = nullptr);

  // Positions: returns the new vertex's index.
  uint32_t add_vertex(const int64_t* p);
  const int64_t* position(uint32_t v) const { return &positions_[size_t(v) * 3]; }
  uint32_t vertex_count() const { return uint32_t(positions_.size() / 3); }

  // Triangles: t is the tuple in decoded orientation; parent the gate's triangle (kNoIndex for
  // seeds); gate_edge the edge of slot 0, already known (kNoIndex for seeds: every gate is
  // pushed). False, and nothing added, when one of the new edges is closed.
  bool add_triangle(const uint32_t* t, uint32_t parent, uint32_t gate_edge);
  const uint32_t* triangle(uint32_t i) const { return &triangle_data_[size_t(i) * 3]; }
  uint32_t parent(uint32_t i) const { return parents_[i]; }
  uint32_t triangle_count() const { return uint32_t(parents_.size()); }

  // Edges.
  uint32_t find_edge(uint32_t a, uint32_t b) const;
  const EdgeState& edge(uint32_t id) const { return edges_[id]; }
  // The slot of edge e in triangle t (its vertices are distinct: the one not on e is opposite).
  static uint32_t gate_slot(const uint32_t* t, const EdgeState& e) {
    if (t[0] != e.lo && t[0] != e.hi) return 1;
    return t[1] != e.lo && t[1] != e.hi ? 2 : 0;
  }
  void close_edge(uint32_t id);
  bool edge_closed(uint32_t a, uint32_t b) const {
    const uint32_t id = find_edge(a, b);
    return id != kNoIndex && edges_[id].closed;
  }

  // Gates.
  bool has_gate() const { return !gates_.empty(); }
  Gate pop_gate() {
    const Gate g = gates_.back();
    gates_.pop_back();
    return g;
  }

  // The front neighbours of a gate (a, b): the other ends of the front edges at a, then at b,
  // at most kMaxNeighbours each, without a, b or repeats, in list order (newest first), into
  // out (room for 2 kMaxNeighbours), returning their count; and in first[0] the other end of
  // a's newest front edge that does not lead to b, first[1] the same at b (kNoIndex: none),
  // whether or not it repeats (a list holds an edge once, so it is among the first two entries).
  // (Inline, into an array: a call filling a vector was 8% of a decode, for two or three
  // neighbours.)
  GENCODE_HOT uint32_t front_neighbours(uint32_t a, uint32_t b, uint32_t* out, uint32_t* first) const {
    uint32_t count = 0;
    for (uint32_t side = 0; side < 2; ++side) {
      first[side] = kNoIndex;
      uint32_t seen = 0;
      for (uint32_t entry = heads_[side ? b : a]; entry != kNoIndex && seen < kMaxNeighbours;
           entry = links_[entry >> 1].next[entry & 1], ++seen) {
        const FrontLinks& l = links_[entry >> 1];
        const uint32_t other = (entry & 1) ? l.lo : l.hi;
        if (other == a || other == b) continue;
        if (first[side] == kNoIndex) first[side] = other;
        uint32_t i = 0;
        while (i < count && out[i] != other) ++i;
        if (i == count) out[count++] = other;
      }
    }
    return count;
  }
  bool on_front(uint32_t v) const { return heads_[v] != kNoIndex; }
  // Front vertices in the 27 search cells around p, visited in a fixed order, at most
  // kMaxNearVisits positions looked at, without a, b and `exclude`.
  // (Not const: it first files the vertices added since the last search, see index_pending.)
  void near_front_vertices(const int64_t* p, uint32_t a, uint32_t b, const uint32_t* exclude, uint32_t exclude_count,
                           std::vector<uint32_t>& out);

 private:
  uint32_t insert_edge(uint32_t a, uint32_t b);
  uint32_t new_edge(uint32_t lo, uint32_t hi, size_t slot);
  void link(uint32_t id);
  void unlink(uint32_t id);
  void grow_edges();
  // Search cells: the prediction clamped to 0 .. 2^31, shifted by search_shift; hashed to buckets.
  size_t bucket(int64_t cx, int64_t cy, int64_t cz) const;
  // Files the vertices added since the last search into their buckets, in order (the chains are
  // then what filing each at its creation made them), prefetching the buckets a few vertices
  // ahead: one bucket is a cache miss, a batch of them overlaps (at 10^7 triangles filing each
  // vertex at once was a sixth of the decode).
  void index_pending();

  // The tables sized by reserve() are slices of one block (huge pages for all of them
  // together: see TableArena in large_table.h); the others, LargeTables.
  TableArena arena_;
  template <class T>
  ArenaTable<T> table() {
    return ArenaTable<T>(arena_allocator<T>(arena_));
  }
  ArenaTable<int64_t> positions_ = table<int64_t>();
  ArenaTable<uint32_t> triangles_ = table<uint32_t>(), parents_ = table<uint32_t>();
  uint32_t* triangle_data_ = nullptr;  // triangles_, or the buffer given to reserve
  bool external_triangles_ = false;
  ArenaTable<Gate> gates_ = table<Gate>();  // (reserved: grown by doubling, its copies showed at 10^7 triangles)
  // Edges are found by (lo, hi) in two tables. The first is laid out by vertex: kLocalWindow
  // slots from 4 lo + (hi mod 4) (4 slots a vertex and a window's overhang, exactly: lo is below
  // the vertex count the header announces), holding hi and edge id + 1 (0 empty), so that the edges of vertices
  // decoded close together sit close together in memory (the front touches recent vertices:
  // a hashed table misses the cache on almost every lookup). An edge whose window is full goes
  // to the second, an open-addressing table on a mixed hash of (lo, hi) with its key, which
  // keeps a vertex of any valence at O(1) per lookup. Neither table changes what is decoded.
  static constexpr uint32_t kLocalWindow = 8;
  struct LocalSlot {
    uint32_t hi, id;  // id + 1, 0 empty; a match on hi is confirmed by the edge's lo
  };
  ArenaTable<LocalSlot> local_ = table<LocalSlot>();
  struct Slot {
    uint64_t key;
    uint32_t id;
  };
  LargeTable<Slot> slots_;
  uint32_t slot_bits_ = 0;
  size_t overflow_ = 0;  // edges in the second table
  ArenaTable<EdgeState> edges_ = table<EdgeState>();
  // Front lists: entry 2 * pair + side of a front edge's FrontLinks pair, side 0 in lo's list,
  // 1 in hi's. Pairs are taken when an edge joins the front and given back (a free list chained
  // through next[0]) when it leaves, so the table holds the front, not every edge (links by
  // edge id were 16 bytes an edge, 240 MB at 10^7 triangles, first touched while decoding); the
  // pair keeps the edge's ends so that walking a list stays in this small, hot table. Which
  // pair an edge gets changes no list's order.
  struct FrontLinks {
    uint32_t prev[2], next[2];
    uint32_t lo, hi;
  };
  ArenaTable<uint32_t> heads_ = table<uint32_t>();
  LargeTable<FrontLinks> links_;
  uint32_t free_links_ = kNoIndex;
  // Search grid: buckets of a hash of the cell, vertices chained newest first.
  uint32_t search_shift_ = 0;
  uint32_t bucket_bits_ = 0;
  ArenaTable<uint32_t> bucket_heads_ = table<uint32_t>(), bucket_next_ = table<uint32_t>();
  uint32_t indexed_ = 0;  // vertices filed in the buckets: 0 .. indexed_ - 1
};

}  // namespace gencode
