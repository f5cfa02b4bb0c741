// PositionCoder: the position of each vertex the mixed method's front creates. Candidate
// predictions from what is decoded around the gate (the parallelogram across it, after Touma and
// Gotsman 1998, blended toward the regular triangle's apex; the parallelograms on the front edges
// at both ends, exact for a front angle of 120 degrees; their means), the one with the smallest
// recent error in the front angles' context, and the residual in the gate triangle's frame
// (local_frame.h) with contexts on the gate's length and the normal residual's size.
// Specified in extension_spec/bitstream.md, "Mixed section".
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "gencode.h"
#include "hot_inline.h"
#include "mixed/local_frame.h"
#include "mixed/residual_coder.h"

namespace gencode::mixed {

constexpr uint32_t kLengthBins = 16;  // bit length of the gate edge's largest coordinate difference
constexpr uint32_t kNormalBins = 3;   // the normal residual's bit length, 0, 1, 2+
// A frame residual never exceeds a few grid sides (2^30 each): larger ones are corrupt.
constexpr int64_t kMaxFrameResidual = int64_t(1) << 33;

constexpr uint32_t kGapBins = 6;     // see front_gap: bin
constexpr uint32_t kGapClasses = 8;  // see front_gap: cls

inline uint32_t bit_length(uint64_t v) { return v == 0 ? 0 : 64u - uint32_t(__builtin_clzll(v)); }

inline uint64_t magnitude(int64_t w) { return uint64_t(w < 0 ? -w : w); }

// A bumpy region (a large normal residual) has large tangential residuals too.
inline uint32_t normal_bin(int64_t w) { return std::min(bit_length(magnitude(w)), kNormalBins - 1); }

// Magnitude contexts (prediction mode bit 4, format 0.8): the third residual's context is the
// bit length of |first| + |second| (0 .. 5+) instead of the first's class. A vertex the
// prediction missed misses it on every axis: on scanned surfaces the two tangential errors grow
// together, which the normal's 3 classes alone do not see (codec/notes/mixed-method.md,
// "Magnitude contexts"). |w| <= 2^33 each, so the sum cannot overflow.
constexpr uint32_t kMagnitudeClasses = 6;
inline uint32_t magnitude_class(uint64_t m) { return std::min(bit_length(m), kMagnitudeClasses - 1); }

inline uint32_t length_bin(const int64_t* a, const int64_t* b) {
  uint64_t m = 0;
  for (int i = 0; i < 3; ++i) {
    const int64_t d = b[i] - a[i];
    m = std::max(m, magnitude(d));
  }
  return std::min(bit_length(m), kLengthBins - 1);
}

// The front angle at a vertex v between the gate edge v -> w and its front neighbour u, on the
// side away from the gate triangle's third vertex c, classified twice: `cls` for the new-vertex
// decision, 1 .. 6 an angle below 45, 60, 75, 90, 120, 180 degrees, 7 reflex; `bin` for the
// choice among the predictions, 1 .. 4 below 75, 105, 135, 180 degrees, 5 reflex (0, no
// neighbour, is the caller's). Reflex when u lies on c's side of the edge (the sign of
// (e x f) . (e x g)); else the class of the cosine dot / norm, norm = sqrt(|e|^2 |f|^2): the
// first threshold t (in decreasing order) with dot > t * norm. IEEE multiplication by the same
// norm >= 0 is monotonic and no value is NaN (coordinates below 2^31), so the tests that fail
// are a prefix of the list and the class is one plus their count.
struct FrontGap {
  uint32_t cls, bin;
};

// (Scalars, not arrays, and inlined: both calls of a gate then overlap, and the differences
// stay in registers; as a loop over arrays it was a tenth of the decode.)
GENCODE_HOT FrontGap front_gap(const int64_t* v, const int64_t* w, const int64_t* u, const int64_t* c) {
  const double e0 = double(w[0] - v[0]), e1 = double(w[1] - v[1]), e2 = double(w[2] - v[2]);
  const double f0 = double(u[0] - v[0]), f1 = double(u[1] - v[1]), f2 = double(u[2] - v[2]);
  const double g0 = double(c[0] - v[0]), g1 = double(c[1] - v[1]), g2 = double(c[2] - v[2]);
  const double ef0 = e1 * f2 - e2 * f1, ef1 = e2 * f0 - e0 * f2, ef2 = e0 * f1 - e1 * f0;
  const double eg0 = e1 * g2 - e2 * g1, eg1 = e2 * g0 - e0 * g2, eg2 = e0 * g1 - e1 * g0;
  const double side = ef0 * eg0 + ef1 * eg1 + ef2 * eg2;
  if (side > 0.0) return {7, 5};
  const double dot = e0 * f0 + e1 * f1 + e2 * f2;
  const double ee = e0 * e0 + e1 * e1 + e2 * e2, ff = f0 * f0 + f1 * f1 + f2 * f2;
  const double norm = std::sqrt(ee * ff);
  const double c75 = 0.25881904510252074 * norm;
  const uint32_t cls = 1 + uint32_t(!(dot > 0.7071067811865476 * norm)) + uint32_t(!(dot > 0.5 * norm)) +
                       uint32_t(!(dot > c75)) + uint32_t(!(dot > 0.0 * norm)) + uint32_t(!(dot > -0.5 * norm));
  const uint32_t bin = 1 + uint32_t(!(dot > c75)) + uint32_t(!(dot > -0.25881904510252074 * norm)) +
                       uint32_t(!(dot > -0.7071067811865476 * norm));
  return {cls, bin};
}

constexpr uint32_t kPredictors = 7;

// The spec's floor(double(s) / 3.0 + 0.5) (binary64), in integers: s / 3 is k or k + 1/3 or
// k + 2/3, so s / 3 + 1/2 lies at least 1/6 from an integer, while the two roundings of the
// binary64 form err by at most 2^-52 |s / 3| each (below 2^-17 for |s| < 2^35: candidates are
// sums of positions checked to lie in the grid, 2^30 at most, and offsets of a few edge
// lengths); both floors are then floor((2 s + 3) / 6). A division by a constant is a multiply;
// the binary64 division was one of the longest latencies in the candidates.
inline int64_t third_rounded(int64_t s) {
  const int64_t t = 2 * s + 3;
  const int64_t q = t / 6;
  return q - (t % 6 != 0 && t < 0);
}

// A candidate's error on one axis: the bit length of the difference, capped at 41 (the index of
// the top bit of 2 m + 1: no test for 0).
inline uint32_t bit_cost(int64_t d) {
  const uint64_t m = std::min(magnitude(d), uint64_t(1) << 40);
  return 63u ^ uint32_t(__builtin_clzll(2 * m + 1));
}

// Which prediction of a new vertex has had the smallest squared error in this gap context.
struct PredictorChoice {
  uint32_t error[kGapBins * kGapBins][kPredictors] = {};
  uint32_t count[kGapBins * kGapBins] = {};
};

// What the prediction of a new vertex needs from the front, whatever the prediction mode: the
// three base predictions (the gate's parallelogram, the parallelograms on the front edges at a
// and at b, 0 where there is no neighbour), which candidates exist, the regular apex's direction,
// the gate triangle's frame and the contexts.
struct PositionSetup {
  int64_t base[3][3];
  bool have[kPredictors];
  double direction[3];
  bool direction_valid;
  LocalFrame frame;
  uint32_t normal_axis;  // the grid axis along which the gate triangle's normal is largest
  uint32_t lbin, gctx;
};

// The grid axis of the largest component of the gate triangle's normal (b - a) x (c - a), in
// exact integers (ties: the lowest axis; a degenerate triangle: axis 0). Axis residuals code it
// first: it carries the surface's bending, the other two the sampling's irregularity. The
// points lie in the grid (coordinates below 2^30), so each product is below 2^60 and each
// component below 2^61: int64 is exact.
inline uint32_t normal_axis(const int64_t* a, const int64_t* b, const int64_t* c) {
  int64_t u[3], v[3];
  for (int k = 0; k < 3; ++k) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
  const int64_t n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  uint32_t best = 0;
  int64_t m = n[0] < 0 ? -n[0] : n[0];
  for (uint32_t k = 1; k < 3; ++k) {
    const int64_t x = n[k] < 0 ? -n[k] : n[k];
    if (x > m) m = x, best = k;
  }
  return best;
}

// ppn, pnn: the front neighbours at a and at b (null: none); bin_a, bin_b their front_gap bins
// (0 when there is none). frame, axis, direction: whether the frame, the normal's axis and the
// regular apex's direction are needed (the decoder knows its mode and skips what it does not
// read; the encoder's sample serves every mode's trial: all).
inline void setup_position(const int64_t* pa, const int64_t* pb, const int64_t* pc, const int64_t* ppn,
                           const int64_t* pnn, uint32_t bin_a, uint32_t bin_b, bool frame, bool axis, PositionSetup& s,
                           bool direction = true) {
  for (int i = 0; i < 3; ++i) {
    s.base[0][i] = pa[i] + pb[i] - pc[i];
    s.base[1][i] = ppn != nullptr ? pb[i] + ppn[i] - pa[i] : 0;
    s.base[2][i] = pnn != nullptr ? pa[i] + pnn[i] - pb[i] : 0;
  }
  const bool h1 = ppn != nullptr, h2 = pnn != nullptr;
  const bool have[kPredictors] = {true, h1, h2, h1, h2, h1 && h2, h1 && h2};
  std::copy(have, have + kPredictors, s.have);
  s.direction_valid = direction && regular_apex_direction(pa, pb, pc, s.direction);
  if (frame) s.frame = local_frame(pa, pb, pc);
  s.normal_axis = axis ? normal_axis(pa, pb, pc) : 0;
  s.lbin = length_bin(pa, pb);
  s.gctx = bin_a * kGapBins + bin_b;
}

// The position of a new vertex: the candidate predictions (the parallelogram across the gate,
// blended toward the regular apex; the parallelograms on the front edges at a and at b; their
// means), the one with the smallest recent error in this gap context when adaptive, the
// residual in the gate triangle's frame with its contexts, and the update of the errors.
template <class Side>
class PositionCoder {
 public:
  PositionCoder(uint32_t blend, bool adaptive, bool axes, bool magnitudes)
      : blend_(blend), adaptive_(adaptive), axes_(axes), magnitudes_(magnitudes) {}
  bool axes() const { return axes_; }
  uint32_t blend() const { return blend_; }

  // p: the encoder's position in; the decoded position out.
  // Code the position (p: the encoder's position in, the decoded position out) from its setup.
  Status code(Side& side, const PositionSetup& s, int64_t* p) {
    int64_t cand[kPredictors][3], blend[3];
    regular_apex_offset(s.direction, s.direction_valid, blend_, blend);
    const bool* have = s.have;
    for (int i = 0; i < 3; ++i) {
      cand[0][i] = s.base[0][i] + blend[i];
      cand[1][i] = s.base[1][i];
      cand[2][i] = s.base[2][i];
      cand[3][i] = (cand[0][i] + cand[1][i]) >> 1;
      cand[4][i] = (cand[0][i] + cand[2][i]) >> 1;
      cand[5][i] = (cand[1][i] + cand[2][i]) >> 1;
      cand[6][i] = third_rounded(cand[0][i] + cand[1][i] + cand[2][i]);
    }
    const uint32_t gctx = s.gctx;
    uint32_t chosen = 0;
    if (adaptive_)
      for (uint32_t k = 1; k < kPredictors; ++k)
        if (have[k] && choice_.error[gctx][k] < choice_.error[gctx][chosen]) chosen = k;
    const int64_t* prediction = cand[chosen];
    const LocalFrame& frame = s.frame;
    const uint32_t lbin = s.lbin;
    int64_t w[3] = {0, 0, 0};
    // Axis residuals: the grid axes, the normal's axis first (exact where a mesh's lattice is
    // axis-aligned: height fields, CAD and modelled grids, which a rotation would blur).
    const uint32_t n0 = s.normal_axis, order[3] = {n0, n0 == 0 ? 1u : 0u, n0 == 2 ? 1u : 2u};
    if constexpr (Side::encoding) {
      if (axes_) {
        for (int i = 0; i < 3; ++i) w[i] = p[order[i]] - prediction[order[i]];
      } else {
        for (int i = 0; i < 3; ++i) w[i] = p[i] - prediction[i];
        to_frame(frame, w);
      }
    }
    for (uint32_t r = 0; r < 3; ++r) {
      uint32_t ctx = lbin;
      if (r == 1 || (r == 2 && !magnitudes_))
        ctx = kLengthBins + ((r - 1) * kNormalBins + normal_bin(w[0])) * kLengthBins + lbin;
      else if (r == 2)
        ctx = kLengthBins * (1 + kNormalBins) + magnitude_class(magnitude(w[0]) + magnitude(w[1])) * kLengthBins + lbin;
      if (!side.residual(residuals_[ctx], w[r])) return Status::failure("mixed section: corrupt residual");
      if (w[r] > kMaxFrameResidual || w[r] < -kMaxFrameResidual)
        return Status::failure("mixed section: residual out of range");
    }
    // The frame is a bijection: the encoder's p is already prediction + from_frame(w).
    if constexpr (!Side::encoding) {
      if (axes_) {
        for (int i = 0; i < 3; ++i) p[order[i]] = prediction[order[i]] + w[i];
      } else {
        from_frame(frame, w);
        for (int i = 0; i < 3; ++i) p[i] = prediction[i] + w[i];
      }
    }
    // Each candidate's error, as the bit lengths of its coordinate differences (a cost, not a
    // squared error: a few outliers must not decide), halved every 64 vertices of the context.
    // Only the adaptive choice reads them.
    if (!adaptive_) return Status::success();
    // (The axes written out, the position in registers: as a loop over them this update took
    // half as many instructions again, 2% of a decode.)
    const int64_t p0 = p[0], p1 = p[1], p2 = p[2];
    uint32_t* const errors = choice_.error[gctx];
    for (uint32_t k = 0; k < kPredictors; ++k)
      if (have[k]) errors[k] += bit_cost(p0 - cand[k][0]) + bit_cost(p1 - cand[k][1]) + bit_cost(p2 - cand[k][2]);
    if (++choice_.count[gctx] == 64) {
      choice_.count[gctx] = 32;
      for (uint32_t& e : choice_.error[gctx]) e >>= 1;
    }
    return Status::success();
  }

 private:
  const uint32_t blend_;
  const bool adaptive_;
  const bool axes_;
  const bool magnitudes_;
  PredictorChoice choice_;
  // [normal: length bin] [along, across: normal residual's bin, length bin]; with magnitudes
  // the third residual's [the first two's magnitude class, length bin] after them instead.
  ResidualModels residuals_{kLengthBins * (1 + kNormalBins + kMagnitudeClasses)};
};

}  // namespace gencode::mixed
