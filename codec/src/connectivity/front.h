// The advancing front (Lewiner et al., GEncode, sections 4 and 5): the state both passes share
// and update identically. The faces met so far (each with the oriented tuple and the apex of
// the cell that created it), the priority queue of open faces (largest first), the manifold
// prior's counts, and the spatial index over the decoded vertices (CandidateQuery) that the near
// list and the apex ranges query. Also the exact face geometry both of those use: tau's centre
// (k times its barycentre), G(tau, w) = |k w - sum(tau)|^2 and the range's normalisation N(tau).
//
// Header-only: every method is on the decoder's per-cell path and must inline into it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "connectivity/candidate_query.h"
#include "connectivity/constants.h"
#include "connectivity/face_table.h"
#include "connectivity/front_queue.h"
#include "connectivity/range_arithmetic.h"
#include "gencode.h"

namespace gencode {
namespace connectivity {

class Front {
 public:
  Front(const Quantization& grid, const uint32_t* coords, size_t n, uint32_t cell_size, bool manifold,
        size_t expected_cells)
      : coords_(coords), d_(grid.dimension), k_(cell_size - 1), bits_(grid.bits), manifold_(manifold) {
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
    if (k_ == 2) attach_k<2>(cell);  // triangles: constant trip counts
    else attach_k<0>(cell);
  }
  template <uint32_t K>
  void attach_k(const uint32_t* cell) {
    const uint32_t k = K ? K : k_;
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
  bool excluded(uint32_t face, uint32_t w) const {
    return excluded(faces_.sorted_vertices(face), first_apex_[face], w);
  }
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
  u128 g(uint32_t face, uint32_t w) const {
    int64_t centre[kMaxDimension];
    face_centre(face, centre);
    return scaled_distance(w, centre);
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

  // Vertices, faces and their geometry, for the near list and the apex ranges.
  const uint32_t* coords() const { return coords_; }
  const uint32_t* point(uint32_t v) const { return coords_ + size_t(v) * d_; }
  uint32_t dimension() const { return d_; }
  uint32_t k() const { return k_; }  // vertices a face
  uint32_t bits() const { return bits_; }
  bool manifold() const { return manifold_; }
  uint32_t first_apex(uint32_t face) const { return first_apex_[face]; }
  const uint8_t* closed() const { return closed_.data(); }  // manifold prior: the exclusion bits
  CandidateQuery& query() { return query_; }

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

 private:
  // The queue's key: the face's size (its longest edge), largest first.
  uint64_t face_key(const uint32_t* sorted) const { return k_ == 1 ? 0 : monotone_key(longest_edge(sorted)); }

  const uint32_t* coords_;
  uint32_t d_, k_, bits_;
  bool manifold_;
  bool scaled_narrow_ = false;  // scaled_distance's sums fit 64 bits
  FaceTable faces_;
  std::vector<uint8_t> cells_on_face_;  // manifold prior only: 1 or 2
  std::vector<uint32_t> first_apex_;    // the apex of the cell that created the face
  // Manifold prior only, a bit per vertex (bit v % 8 of byte v / 8): in a cell, and no face with
  // one cell (used, and open_faces_ 0). Only a cell's vertices change either, so attach updates
  // it for them.
  std::vector<uint8_t> closed_;
  std::vector<uint32_t> open_faces_;  // manifold prior only, per vertex: faces with one cell
  // Per face: its vertices in the creating cell's order (not for edges), and that cell's sign
  // (bit 0) and, for edges, whether that order is the sorted one reversed (bit 1).
  std::vector<uint32_t> oriented_;
  std::vector<uint8_t> sign_;
  FrontQueue queue_;
  CandidateQuery query_;
  mutable uint32_t norm_face_ = UINT32_MAX;  // norm()'s last face and its value
  mutable u128 norm_ = 0;
};

}  // namespace connectivity
}  // namespace gencode
