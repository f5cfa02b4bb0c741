// SurfaceFront: see surface_front.h.
#include "mixed/surface_front.h"

#include <algorithm>

#include "hot_inline.h"

namespace gencode {

namespace {
inline uint64_t mix(uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdull;
  k ^= k >> 33;
  return k;
}
uint32_t bits_for(size_t n) {
  uint32_t b = 4;
  while ((size_t(1) << b) < n && b < 40) ++b;
  return b;
}
}  // namespace

void SurfaceFront::reserve(size_t vertices, size_t triangles, uint32_t search_shift, uint32_t* triangle_buffer) {
  // A closed surface has 1.5 edges a triangle, a surface with a boundary a few more; separate
  // triangles have 3. The table grows (a reallocation copies it: about a
  // tenth of the decode time of a 10^6-triangle grid when the reserve was exactly 1.5).
  const size_t edges = triangles + triangles / 2 + triangles / 8 + 64;
  const size_t local_slots = vertices * 4 + kLocalWindow;
  bucket_bits_ = bits_for(vertices + 1);
  external_triangles_ = triangle_buffer != nullptr;
  // The block for every table below, each slice rounded to 64 bytes; the gates last, since
  // only the stack's deepest point is ever touched.
  arena_.reserve(vertices * 3 * sizeof(int64_t) + (external_triangles_ ? 0 : triangles * 3 * sizeof(uint32_t)) +
                 triangles * sizeof(uint32_t) + 2 * vertices * sizeof(uint32_t) + edges * sizeof(EdgeState) +
                 local_slots * sizeof(LocalSlot) + (size_t(1) << bucket_bits_) * sizeof(uint32_t) +
                 (triangles + 64) * sizeof(Gate) + 10 * 64);
  positions_.reserve(vertices * 3);
  // Its own table is filled by push_back within the reserve, so data() stays where it is.
  if (!external_triangles_) triangles_.reserve(triangles * 3);
  triangle_data_ = external_triangles_ ? triangle_buffer : triangles_.data();
  parents_.reserve(triangles);
  heads_.reserve(vertices);
  bucket_next_.reserve(vertices);
  edges_.reserve(edges);
  // (Sized exactly, not to a power of 2: at 5M vertices 160 MB instead of 268 MB, all of it
  // written here.)
  local_.assign(local_slots, LocalSlot{0, 0});
  slot_bits_ = 4;
  slots_.assign(size_t(1) << slot_bits_, Slot{0, 0});
  search_shift_ = search_shift;
  bucket_heads_.assign(size_t(1) << bucket_bits_, kNoIndex);
  gates_.reserve(triangles + 64);
}

size_t SurfaceFront::bucket(int64_t cx, int64_t cy, int64_t cz) const {
  const uint64_t key = uint64_t(cx) * 0x9E3779B97F4A7C15ull ^ uint64_t(cy) * 0xC2B2AE3D27D4EB4Full ^
                       uint64_t(cz) * 0x165667B19E3779F9ull;
  return size_t(mix(key) >> (64 - bucket_bits_));
}

uint32_t SurfaceFront::add_vertex(const int64_t* p) {
  const uint32_t v = vertex_count();
  for (int i = 0; i < 3; ++i) positions_.push_back(p[i]);  // (an insert of 3 calls memmove)
  heads_.push_back(kNoIndex);
  return v;
}

void SurfaceFront::index_pending() {
  const uint32_t n = vertex_count();
  bucket_next_.resize(n);
  constexpr uint32_t kAhead = 8;
  size_t ahead[kAhead];
  const auto bucket_of = [&](uint32_t v) {
    const int64_t* q = position(v);
    return bucket(q[0] >> search_shift_, q[1] >> search_shift_, q[2] >> search_shift_);
  };
  for (uint32_t v = indexed_; v < n && v < indexed_ + kAhead; ++v) {
    ahead[v % kAhead] = bucket_of(v);
    __builtin_prefetch(&bucket_heads_[ahead[v % kAhead]], 1);
  }
  for (uint32_t v = indexed_; v < n; ++v) {
    const size_t b = ahead[v % kAhead];
    if (v + kAhead < n) {
      ahead[v % kAhead] = bucket_of(v + kAhead);
      __builtin_prefetch(&bucket_heads_[ahead[v % kAhead]], 1);
    }
    bucket_next_[v] = bucket_heads_[b];
    bucket_heads_[b] = v;
  }
  indexed_ = n;
}

uint32_t SurfaceFront::find_edge(uint32_t a, uint32_t b) const {
  const uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
  const size_t start = size_t(lo) * 4 + (hi & 3);
  for (uint32_t k = 0; k < kLocalWindow; ++k) {
    const LocalSlot& slot = local_[start + k];
    if (slot.id == 0) return kNoIndex;
    if (slot.hi == hi && edges_[slot.id - 1].lo == lo) return slot.id - 1;
  }
  const uint64_t key = uint64_t(lo) << 32 | hi;
  const size_t mask = (size_t(1) << slot_bits_) - 1;
  for (size_t s = size_t(mix(key) >> (64 - slot_bits_));; s = (s + 1) & mask) {
    if (slots_[s].id == 0) return kNoIndex;
    if (slots_[s].key == key) return slots_[s].id - 1;
  }
}

void SurfaceFront::grow_edges() {
  LargeTable<Slot> old(size_t(1) << (slot_bits_ + 1), Slot{0, 0});
  old.swap(slots_);
  ++slot_bits_;
  const size_t mask = (size_t(1) << slot_bits_) - 1;
  for (const Slot& o : old) {
    if (o.id == 0) continue;
    size_t s = size_t(mix(o.key) >> (64 - slot_bits_));
    while (slots_[s].id != 0) s = (s + 1) & mask;
    slots_[s] = o;
  }
}

GENCODE_HOT uint32_t SurfaceFront::insert_edge(uint32_t a, uint32_t b) {
  const uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
  const uint32_t id = uint32_t(edges_.size());
  const size_t start = size_t(lo) * 4 + (hi & 3);
  bool placed = false;
  for (uint32_t k = 0; k < kLocalWindow && !placed; ++k) {
    LocalSlot& slot = local_[start + k];
    if (slot.id == 0) {
      slot = {hi, id + 1};
      placed = true;
    } else if (slot.hi == hi && edges_[slot.id - 1].lo == lo) {
      return slot.id - 1;
    }
  }
  if (!placed) {
    // The window is full: the edge is in the second table, or goes there.
    const uint64_t key = uint64_t(lo) << 32 | hi;
    if ((overflow_ + 1) * 4 > (size_t(3) << slot_bits_)) grow_edges();  // load at most 3/4
    const size_t mask = (size_t(1) << slot_bits_) - 1;
    size_t s = size_t(mix(key) >> (64 - slot_bits_));
    for (; slots_[s].id != 0; s = (s + 1) & mask)
      if (slots_[s].key == key) return slots_[s].id - 1;
    slots_[s] = {key, id + 1};
    ++overflow_;
  }
  edges_.push_back({lo, hi, kNoIndex, 0, 0});
  return id;
}

GENCODE_HOT void SurfaceFront::link(uint32_t id) {
  uint32_t pair = free_links_;
  if (pair != kNoIndex) {
    free_links_ = links_[pair].next[0];
  } else {
    pair = uint32_t(links_.size());
    links_.emplace_back();
  }
  EdgeState& e = edges_[id];
  e.links = pair;
  FrontLinks& l = links_[pair];
  l.lo = e.lo, l.hi = e.hi;
  for (uint32_t side = 0; side < 2; ++side) {
    const uint32_t v = side ? e.hi : e.lo, entry = 2 * pair + side;
    l.prev[side] = kNoIndex;
    l.next[side] = heads_[v];
    if (heads_[v] != kNoIndex) links_[heads_[v] >> 1].prev[heads_[v] & 1] = entry;
    heads_[v] = entry;
  }
}

GENCODE_HOT void SurfaceFront::unlink(uint32_t id) {
  EdgeState& e = edges_[id];
  const uint32_t pair = e.links;
  if (pair == kNoIndex) return;
  e.links = kNoIndex;
  for (uint32_t side = 0; side < 2; ++side) {
    const uint32_t v = side ? e.hi : e.lo;
    const uint32_t p = links_[pair].prev[side], n = links_[pair].next[side];
    if (p != kNoIndex) links_[p >> 1].next[p & 1] = n;
    else heads_[v] = n;
    if (n != kNoIndex) links_[n >> 1].prev[n & 1] = p;
  }
  links_[pair].next[0] = free_links_;
  free_links_ = pair;
}

void SurfaceFront::close_edge(uint32_t id) {
  edges_[id].closed = 1;
  unlink(id);
}

bool SurfaceFront::add_triangle(const uint32_t* t, uint32_t parent, uint32_t gate_edge) {
  // (Written out slot by slot: as loops over the slots, with the tests for a seed and for the
  // external buffer inside them, this function took a fifth more instructions.)
  const bool seed = gate_edge == kNoIndex;
  const uint32_t ids[3] = {seed ? insert_edge(t[0], t[1]) : gate_edge, insert_edge(t[1], t[2]),
                           insert_edge(t[2], t[0])};
  // (An edge inserted before a closed one is found stays in the table: the decode stops there.)
  if (edges_[ids[0]].closed || edges_[ids[1]].closed || edges_[ids[2]].closed) return false;
  const uint32_t index = triangle_count();
  // (At most the reserved count: the passes stop there.)
  if (external_triangles_) {
    uint32_t* out = triangle_data_ + size_t(index) * 3;
    out[0] = t[0], out[1] = t[1], out[2] = t[2];
  } else {
    for (uint32_t s = 0; s < 3; ++s) triangles_.push_back(t[s]);
  }
  parents_.push_back(parent);
  for (uint32_t s = 0; s < 3; ++s) {
    EdgeState& e = edges_[ids[s]];
    if (e.count < 3) ++e.count;  // (saturating: see EdgeState)
    if (e.count == 1) link(ids[s]);
    else if (e.count == 2) unlink(ids[s]);
  }
  // Gates are pushed slot 0 (seeds only), 2, 1: the edge (t[1], t[2]), next to the gate's
  // second vertex, is popped first (measured: 0.5% smaller than the other order).
  if (seed) gates_.push_back({index, ids[0]});
  gates_.push_back({index, ids[2]});
  gates_.push_back({index, ids[1]});
  return true;
}

void SurfaceFront::near_front_vertices(const int64_t* p, uint32_t a, uint32_t b, const uint32_t* exclude,
                                       uint32_t exclude_count, std::vector<uint32_t>& out) {
  index_pending();
  out.clear();
  int64_t centre[3];
  for (int i = 0; i < 3; ++i) {
    const int64_t c = p[i] < 0 ? 0 : p[i] > (int64_t(1) << 31) ? (int64_t(1) << 31) : p[i];
    centre[i] = c >> search_shift_;
  }
  uint32_t visits = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int64_t cx = centre[0] + dx, cy = centre[1] + dy, cz = centre[2] + dz;
        if (cx < 0 || cy < 0 || cz < 0) continue;
        for (uint32_t v = bucket_heads_[bucket(cx, cy, cz)]; v != kNoIndex; v = bucket_next_[v]) {
          if (visits++ >= kMaxNearVisits) return;
          const int64_t* q = position(v);
          if ((q[0] >> search_shift_) != cx || (q[1] >> search_shift_) != cy || (q[2] >> search_shift_) != cz) continue;
          if (v == a || v == b || heads_[v] == kNoIndex) continue;
          if (std::find(exclude, exclude + exclude_count, v) != exclude + exclude_count) continue;
          out.push_back(v);
        }
      }
}

}  // namespace gencode
