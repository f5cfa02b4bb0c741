// Attribute sections: see attribute_coder.h; specified in extension_spec/README.md, "Attribute
// sections". The encoder and the decoder run the same loop (AttributeLoop::run): the encoder
// fills the working values with the quantised input first, and since a prediction only reads
// vertices visited before the current one, it sees exactly what the decoder will have decoded.
#include "attribute_coder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>

#include "binary32.h"
#include "byte_io.h"
#include "message.h"
#include "octahedral.h"
#include "parallel_for.h"
#include "range_coder.h"

namespace gencode {

namespace {

// ---- Component types -------------------------------------------------------------------------

struct TypeRange {
  int64_t lo, hi;
  uint32_t bits;  // bits of the integer type (0 for Float32)
};

TypeRange type_range(ComponentType t) {
  switch (t) {
    case ComponentType::Int8: return {-128, 127, 8};
    case ComponentType::UInt8: return {0, 255, 8};
    case ComponentType::Int16: return {-32768, 32767, 16};
    case ComponentType::UInt16: return {0, 65535, 16};
    case ComponentType::UInt32: return {0, 4294967295ll, 32};
    case ComponentType::Float32: break;
  }
  return {-(int64_t(1) << 24), int64_t(1) << 24, 0};  // integers exact in binary32
}

void store_le(uint8_t* p, uint64_t bits, size_t bytes) {
  for (size_t i = 0; i < bytes; ++i) p[i] = uint8_t(bits >> (8 * i));
}

void store_float(uint8_t* p, double x) {
  const float f = float(x);
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  store_le(p, bits, 4);
}

void store_integer(uint8_t* out, size_t index, ComponentType t, int64_t v) {
  const size_t size = component_type_size(t);
  if (t == ComponentType::Float32) store_float(out + index * size, double(v));
  else store_le(out + index * size, uint64_t(v), size);
}

// A lossy value x (binary64) written as type t: Float32 rounds to nearest; a normalised
// integer type writes floor(x * max + 0.5) clamped to [-max, max] (signed) or [0, max]; any
// other integer type floor(x + 0.5) clamped to its range.
void store_lossy(uint8_t* out, size_t index, ComponentType t, bool normalized, double x) {
  if (t == ComponentType::Float32) return store_float(out + index * 4, x);
  const TypeRange r = type_range(t);
  const double lo = normalized ? (r.lo < 0 ? -double(r.hi) : 0.0) : double(r.lo);
  double y = std::floor((normalized ? x * double(r.hi) : x) + 0.5);
  if (!(y >= lo)) y = lo;  // NaN too
  if (y > double(r.hi)) y = double(r.hi);
  store_integer(out, index, t, int64_t(y));
}

// ---- Binarisation ------------------------------------------------------------------------------

constexpr uint32_t kResidualContexts = 20;  // 4 component groups x 5 magnitude classes

uint32_t magnitude_class(uint64_t m) { return m == 0 ? 0 : (m <= 1 ? 1 : (m <= 4 ? 2 : (m <= 16 ? 3 : 4))); }
uint32_t residual_context(uint32_t group, uint64_t previous_magnitude) {
  return 5 * group + magnitude_class(previous_magnitude);
}

struct SignedModels {
  BitModel nonzero[kResidualContexts];
  BitModel negative[kResidualContexts];
  BitModel magnitude[kResidualContexts][kExpGolombContexts];
};

int64_t clamp64(int64_t x, int64_t lo, int64_t hi) { return x < lo ? lo : (x > hi ? hi : x); }

// One side of the coder: encoding (Coder = RangeEncoder) writes the given values, decoding
// (RangeDecoder) reads them. A template, not a run-time switch, so that the decoder carries no
// encoder code (the WebAssembly decoder's size, web/README.md) and its loops no encoder branches.
template <class Coder>
class Io {
 public:
  static constexpr bool kEncode = std::is_same_v<Coder, RangeEncoder>;
  explicit Io(Coder* coder) : coder_(coder) {}

  // Decoding only: the coded data has run out (a valid section never does), so the loops stop
  // early on a truncated or hostile section instead of decoding every vertex from zeros.
  bool overrun() const {
    if constexpr (kEncode) return false;
    else return coder_->overrun();
  }

  uint32_t bit(BitModel& m, uint32_t b) {
    if constexpr (kEncode) {
      coder_->encode(m, b);
      return b;
    } else {
      return coder_->decode(m);
    }
  }

  // A signed value with |r| <= max_abs (< 2^62): a non-zero bit, a sign bit, then |r| - 1 as a
  // 64-bit Exp-Golomb value. Returns false when a decoded value exceeds max_abs.
  bool residual(SignedModels& s, uint32_t ctx, int64_t& r, uint64_t max_abs) {
    const uint32_t nonzero = bit(s.nonzero[ctx], r != 0);
    if (!nonzero) {
      r = 0;
      return true;
    }
    if (max_abs == 0) return false;
    const uint32_t negative = bit(s.negative[ctx], r < 0);
    uint64_t m = kEncode ? uint64_t(r < 0 ? -r : r) - 1 : 0;
    if (!exp_golomb(s.magnitude[ctx], m, max_abs - 1)) return false;
    r = negative ? -int64_t(m + 1) : int64_t(m + 1);
    return true;
  }

 private:
  // Exp-Golomb of order 0 on 64 bits: like encode_exp_golomb, the suffix in bypass chunks of at
  // most 32 bits, high chunk first.
  bool exp_golomb(BitModel* models, uint64_t& v, uint64_t max_value) {
    if constexpr (kEncode) {
      const uint64_t x = v + 1;
      const uint32_t k = 63u - uint32_t(__builtin_clzll(x));
      for (uint32_t i = 0; i <= k; ++i) coder_->encode(models[std::min(i, kExpGolombContexts - 1)], i < k);
      const uint64_t suffix = x - (uint64_t(1) << k);
      if (k > 32) coder_->encode_bypass(uint32_t(suffix >> 32), k - 32);
      coder_->encode_bypass(uint32_t(suffix), std::min(k, 32u));
      return true;
    } else {
      return read_exp_golomb(models, v, max_value);
    }
  }

  bool read_exp_golomb(BitModel* models, uint64_t& v, uint64_t max_value) {
    const uint64_t limit = max_value + 1;
    uint32_t k = 0;
    while (coder_->decode(models[std::min(k, kExpGolombContexts - 1)])) {
      ++k;
      if ((uint64_t(1) << k) > limit) return false;
    }
    uint64_t suffix = 0;
    if (k > 32) suffix = uint64_t(coder_->decode_bypass(k - 32)) << 32;
    suffix |= coder_->decode_bypass(std::min(k, 32u));
    const uint64_t x = (uint64_t(1) << k) + suffix;
    if (x > limit) return false;
    v = x - 1;
    return true;
  }

  Coder* coder_;
};

// ---- The coding loop ---------------------------------------------------------------------------

// A generic attribute's grid kind (its `grid` byte).
constexpr uint32_t kGridBinary64 = 0;  // origin and step in binary64
constexpr uint32_t kGridLattice = 1;   // the normalised type's lattice (origin kmin / max, step 1 / max)
constexpr uint32_t kGridBinary32 = 2;  // origin and step in binary32 (format 0.6)

struct Params {
  uint32_t grid_kind = kGridBinary64;  // Generic
  std::vector<int64_t> kmin;           // Generic lattice
  std::vector<double> origin;          // Generic
  double step = 1.0;                   // Generic
  uint32_t flip = 0;                   // Normal, geometric method
};

// Working values per vertex: Generic, Weights, Integer: the components (grid values, quanta,
// integers); Normal: (s, t); Tangent: (s, t, w_negative).
uint32_t stride_of(const AttributeInfo& a) {
  if (a.kind == AttributeKind::Normal) return 2;
  if (a.kind == AttributeKind::Tangent) return 3;
  return a.components;
}

const char* const kOverrun = "coded data overrun (truncated section)";

template <class Side>  // Io<RangeEncoder> or Io<RangeDecoder>
class AttributeLoop {
 public:
  AttributeLoop(const AttributeContext& ctx, const AttributeHeader& h, const Params& p, std::vector<int64_t>& vals)
      : topo_(*ctx.topology),
        grid_(*ctx.grid),
        coords_(ctx.grid_coords),
        h_(h),
        a_(h.info),
        p_(p),
        vals_(vals),
        stride_(stride_of(h.info)) {}

  // Returns null on success, else what is wrong (a literal: no string to build in the loops).
  const char* run(Side& io) {
    switch (a_.kind) {
      case AttributeKind::Generic: return run_generic(io);
      case AttributeKind::Normal:
      case AttributeKind::Tangent: return run_unit(io);
      case AttributeKind::Weights: return run_weights(io);
      case AttributeKind::Integer: return run_integer(io);
    }
    return "unknown kind";
  }

 private:
  int64_t* at(uint32_t v) { return vals_.data() + size_t(v) * stride_; }
  int64_t coord(uint32_t v, uint32_t axis) const { return coords_[size_t(v) * grid_.dimension + axis]; }

  // Every kind: the distinct values of the vertices coincident with v coded before it (among the
  // first kScanCells of its run, in index order; at most 4) are candidates; one bit per
  // candidate, in order, tells whether v's value is that one (context: the candidate's place and
  // whether the previous vertex with candidates copied one).
  bool copy_coincident(Side& io, uint32_t v) {
    const uint32_t run = topo_.run_start(v), n = uint32_t(topo_.vertex_count());
    uint32_t candidates[4], count = 0;
    for (uint32_t u = run; u < n && u - run < kScanCells && topo_.run_start(u) == run && count < 4; ++u) {
      if (!topo_.before(u, v)) continue;
      bool fresh = true;
      for (uint32_t i = 0; i < count && fresh; ++i) fresh = !same_values(at(u), at(candidates[i]), stride_);
      if (fresh) candidates[count++] = u;
    }
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t c = candidates[i];
      if (io.bit(copy_models_[copy_context_][i], same_values(at(v), at(c), stride_))) {
        std::copy(at(c), at(c) + stride_, at(v));
        copy_context_ = 1;
        return true;
      }
    }
    if (count > 0) copy_context_ = 0;
    return false;
  }

  // Triangle (v, a, b) of a cell around v, a and b its cyclic successors; false unless a and b
  // are distinct from v and each other and visited before v (the spec's "usable edge").
  bool visited_edge(uint32_t v, uint32_t cell_index, uint32_t& a, uint32_t& b) const {
    const uint32_t* c = topo_.cell(cell_index);
    const uint32_t p = c[0] == v ? 0 : (c[1] == v ? 1 : 2);
    a = c[(p + 1) % 3];
    b = c[(p + 2) % 3];
    return a != v && b != v && a != b && topo_.before(a, v) && topo_.before(b, v);
  }
  uint32_t opposite(uint32_t v, uint32_t cell, uint32_t a, uint32_t b) const {
    return topo_.opposite(cell, a, b, [&](uint32_t o) { return topo_.before(o, v); });
  }

  // Generic: the parallelogram across the first visited triangle that has one (the one the
  // front came through: averaging all of them measured worse); else the mean of the visited
  // neighbours. False when there is neither.
  bool predict_neighbours(uint32_t v, int64_t max_q, int64_t* pred) {
    const uint32_t m = stride_, K = topo_.cell_size();
    int64_t avg[16] = {0};
    int64_t avg_count = 0;
    const uint32_t* inc = topo_.incident_begin(v);
    const uint32_t scan = topo_.scan_count(v);
    for (uint32_t k = 0; k < scan && K == 3; ++k) {
      uint32_t a, b;
      if (!visited_edge(v, inc[k], a, b)) continue;
      const uint32_t o = opposite(v, inc[k], a, b);
      if (o == kNoVertex) continue;
      for (uint32_t j = 0; j < m; ++j) pred[j] = clamp64(at(a)[j] + at(b)[j] - at(o)[j], 0, max_q);
      return true;
    }
    for (uint32_t k = 0; k < scan; ++k) {
      const uint32_t* c = topo_.cell(inc[k]);
      for (uint32_t x = 0; x < K; ++x)
        if (c[x] != v && topo_.before(c[x], v)) {
          for (uint32_t j = 0; j < m; ++j) avg[j] += at(c[x])[j];
          ++avg_count;
        }
    }
    if (avg_count == 0) return false;
    for (uint32_t j = 0; j < m; ++j) pred[j] = floor_div64(2 * avg[j] + avg_count, 2 * avg_count);
    return true;
  }

  // Generic with 2 components: the triangle (a, b, v) mapped into the attribute plane with its
  // shape kept (the foot of v on ab at the same ratio, the height scaled by
  // |uv_b - uv_a| / |p_b - p_a|), on the side opposite to the triangle across ab, or else on the
  // side of the last prediction; from the first visited triangle with a < b apart (the mean over
  // all of them measured worse). False if none applies.
  bool predict_geometry(uint32_t v, int64_t max_q, int64_t* pred, uint32_t& first_a, uint32_t& first_b) {
    const uint32_t d = grid_.dimension;
    const uint32_t* inc = topo_.incident_begin(v);
    for (uint32_t k = 0, scan = topo_.scan_count(v); k < scan; ++k) {
      uint32_t a, b;
      if (!visited_edge(v, inc[k], a, b)) continue;
      double ee = 0, ew = 0;
      for (uint32_t x = 0; x < d; ++x) {
        const double e = double(coord(b, x) - coord(a, x)), f = double(coord(v, x) - coord(a, x));
        ee = ee + e * e;
        ew = ew + e * f;
      }
      if (ee == 0) continue;
      const double s = ew / ee;
      double h2 = 0;
      for (uint32_t x = 0; x < d; ++x) {
        const double e = double(coord(b, x) - coord(a, x)), f = double(coord(v, x) - coord(a, x));
        const double r = f - s * e;
        h2 = h2 + r * r;
      }
      const int64_t tx = at(b)[0] - at(a)[0], ty = at(b)[1] - at(a)[1];
      double side = side_memory_;
      const uint32_t o = opposite(v, inc[k], a, b);
      if (o != kNoVertex) {
        const int64_t z = cross(a, b, o);
        if (z > 0) side = -1.0;
        if (z < 0) side = 1.0;
      }
      const double ratio = std::sqrt(h2 / ee);
      const double nx = -double(ty) * ratio, ny = double(tx) * ratio;
      const double point[2] = {(double(at(a)[0]) + s * double(tx)) + side * nx,
                               (double(at(a)[1]) + s * double(ty)) + side * ny};
      for (int j = 0; j < 2; ++j) {
        double y = std::floor(point[j] + 0.5);
        if (!(y >= 0)) y = 0;
        if (y > double(max_q)) y = double(max_q);
        pred[j] = int64_t(y);
      }
      first_a = a;
      first_b = b;
      return true;
    }
    return false;
  }

  // z of (b - a) x (c - a) in the first two components. Exact in 64 bits: the values are grid
  // values below 2^30 (bits <= 30), each product below 2^60 (no 128-bit product, which
  // WebAssembly computes in software).
  int64_t cross(uint32_t a, uint32_t b, uint32_t c) {
    return (at(b)[0] - at(a)[0]) * (at(c)[1] - at(a)[1]) - (at(b)[1] - at(a)[1]) * (at(c)[0] - at(a)[0]);
  }

  void remember_side(uint32_t v, uint32_t a, uint32_t b) {
    const int64_t z = cross(a, b, v);
    if (z > 0) side_memory_ = 1.0;
    if (z < 0) side_memory_ = -1.0;
  }

  // The prediction chain of each method; the last resort is the reference vertex's value.
  void predict_generic(uint32_t v, int64_t max_q, int64_t* pred, uint32_t& fa, uint32_t& fb) {
    bool done = h_.method == kPredictGeometry && predict_geometry(v, max_q, pred, fa, fb);
    if (!done) done = predict_neighbours(v, max_q, pred);
    if (done) return;
    const uint32_t r = topo_.reference(v);
    for (uint32_t j = 0; j < stride_; ++j) pred[j] = r == kNoVertex ? 0 : at(r)[j];
  }

  const char* run_generic(Side& io) {
    const uint32_t m = stride_;
    const int64_t max_q = (int64_t(1) << a_.bits) - 1;
    SignedModels models;
    uint64_t previous0 = 0;
    int64_t pred[16];
    for (uint32_t v : topo_.order()) {
      if (io.overrun()) return kOverrun;
      if (copy_coincident(io, v)) continue;
      uint32_t fa = kNoVertex, fb = kNoVertex;
      predict_generic(v, max_q, pred, fa, fb);
      uint64_t previous = previous0;
      for (uint32_t j = 0; j < m; ++j) {
        int64_t r = at(v)[j] - pred[j];
        if (!io.residual(models, residual_context(std::min(j, 3u), previous), r, uint64_t(max_q)))
          return "residual out of range";
        const int64_t q = pred[j] + r;
        if (q < 0 || q > max_q) return "value outside the grid";
        at(v)[j] = q;
        previous = uint64_t(r < 0 ? -r : r);
        if (j == 0) previous0 = previous;
      }
      if (fa != kNoVertex) remember_side(v, fa, fb);
    }
    return nullptr;
  }

  // Normal and Tangent xyz, method 0: the sum of the visited neighbours' decoded unit vectors
  // (else the previous vertex's), to octahedral; (C, C) when there is none or it is zero.
  void predict_unit_neighbours(uint32_t v, const OctGrid& g, int64_t& s, int64_t& t) {
    double sum[3] = {0, 0, 0};
    bool any = false;
    const uint32_t K = topo_.cell_size();
    const uint32_t* inc = topo_.incident_begin(v);
    for (uint32_t k = 0, scan = topo_.scan_count(v); k < scan; ++k) {
      const uint32_t* c = topo_.cell(inc[k]);
      for (uint32_t i = 0; i < K; ++i)
        if (c[i] != v && topo_.before(c[i], v)) {
          for (int x = 0; x < 3; ++x) sum[x] = sum[x] + units_[size_t(c[i]) * 3 + x];
          any = true;
        }
    }
    if (!any) {
      const uint32_t r = topo_.reference(v);
      if (r != kNoVertex)
        for (int x = 0; x < 3; ++x) sum[x] = units_[size_t(r) * 3 + x];
    }
    if (!oct_from_double(g, sum, s, t)) s = t = g.centre;
  }

  // Normal, method 1: the sum of the cross products (p1 - p0) x (p2 - p0) of all the cells
  // incident to v (negated when flip is set), exact, to octahedral; method 0's when it is zero.
  // Method 2 sums over the cells of the vertices coincident with v too (the first kScanCells of
  // its run), as if the mesh were welded.
  void predict_unit_geometry(uint32_t v, bool welded, const OctGrid& g, int64_t& s, int64_t& t) {
    __int128 n[3] = {0, 0, 0};
    const uint32_t run = topo_.run_start(v);
    const uint32_t first = welded ? run : v;
    const uint32_t last = welded ? uint32_t(std::min<size_t>(topo_.vertex_count(), size_t(run) + kScanCells)) : v + 1;
    for (uint32_t u = first; u < last && topo_.run_start(u) == run; ++u) {
      const uint32_t* inc = topo_.incident_begin(u);
      for (uint32_t k = 0, count = topo_.incident_count(u); k < count; ++k) {
        const uint32_t* c = topo_.cell(inc[k]);
        int64_t e1[3], e2[3];
        for (uint32_t x = 0; x < 3; ++x) {
          e1[x] = coord(c[1], x) - coord(c[0], x);
          e2[x] = coord(c[2], x) - coord(c[0], x);
        }
        n[0] += e1[1] * e2[2] - e1[2] * e2[1];
        n[1] += e1[2] * e2[0] - e1[0] * e2[2];
        n[2] += e1[0] * e2[1] - e1[1] * e2[0];
      }
    }
    if (p_.flip)
      for (__int128& x : n) x = -x;
    if (!oct_from_int(g, n[0], n[1], n[2], s, t)) predict_unit_neighbours(v, g, s, t);
  }

  const char* run_unit(Side& io) {
    const OctGrid g(a_.bits);
    const int64_t modulus = g.max + 1;
    units_.assign(topo_.vertex_count() * 3, 0.0);
    SignedModels models;
    BitModel w_models[3];
    uint64_t previous0 = 0;
    for (uint32_t v : topo_.order()) {
      if (io.overrun()) return kOverrun;
      int64_t pred[2];
      if (copy_coincident(io, v)) {
        oct_decode(g, at(v)[0], at(v)[1], units_.data() + size_t(v) * 3);
        continue;
      }
      if (h_.method != kPredictNeighbours) predict_unit_geometry(v, h_.method == kPredictWelded, g, pred[0], pred[1]);
      else predict_unit_neighbours(v, g, pred[0], pred[1]);
      uint64_t previous = previous0;
      for (uint32_t j = 0; j < 2; ++j) {
        int64_t r = at(v)[j] - pred[j];  // wrapped into [-C, C]
        if (r > g.centre) r -= modulus;
        if (r < -g.centre) r += modulus;
        if (!io.residual(models, residual_context(j, previous), r, uint64_t(g.centre)))
          return "octahedral residual out of range";
        int64_t q = pred[j] + r;
        if (q < 0) q += modulus;
        if (q > g.max) q -= modulus;
        at(v)[j] = q;
        previous = uint64_t(r < 0 ? -r : r);
        if (j == 0) previous0 = previous;
      }
      oct_decode(g, at(v)[0], at(v)[1], units_.data() + size_t(v) * 3);
      if (a_.kind == AttributeKind::Tangent) {
        const uint32_t r = topo_.reference(v);
        const uint32_t ctx = r == kNoVertex ? 2 : uint32_t(at(r)[2]);
        at(v)[2] = io.bit(w_models[ctx], uint32_t(at(v)[2]));
      }
    }
    return nullptr;
  }

  // Weights: each component but the last predicted by the reference vertex's (the first: all
  // quanta, when there is none), at most the quanta left; the last by the quanta left.
  const char* run_weights(Side& io) {
    const uint32_t m = stride_;
    const int64_t total = (int64_t(1) << a_.bits) - 1;
    SignedModels models;
    uint64_t previous0 = 0;
    for (uint32_t v : topo_.order()) {
      if (io.overrun()) return kOverrun;
      if (copy_coincident(io, v)) continue;
      const uint32_t ref = topo_.reference(v);
      int64_t left = total;
      uint64_t previous = previous0;
      for (uint32_t j = 0; j < m; ++j) {
        const bool last = j + 1 == m;
        int64_t pred = last ? left : (ref != kNoVertex ? at(ref)[j] : (j == 0 ? total : 0));
        if (pred > left) pred = left;
        int64_t r = at(v)[j] - pred;
        if (!io.residual(models, residual_context(last ? 3 : std::min(j, 2u), previous), r, uint64_t(total)))
          return "weight residual out of range";
        const int64_t q = pred + r;
        if (q < 0 || q > left) return "weights exceed 2^bits - 1 quanta";
        at(v)[j] = q;
        left -= q;
        previous = uint64_t(r < 0 ? -r : r);
        if (j == 0) previous0 = previous;
      }
    }
    return nullptr;
  }

  // Integer: a flag "equal to the reference vertex" (context: the previous flag), else each
  // component as a difference from the reference's (from 0 without one).
  const char* run_integer(Side& io) {
    const uint32_t m = stride_;
    const TypeRange range = type_range(a_.type);
    SignedModels models;
    BitModel same_models[2];
    uint32_t last_same = 0;
    uint64_t previous0 = 0;
    const uint64_t max_abs = uint64_t(range.hi - range.lo);
    for (uint32_t v : topo_.order()) {
      if (io.overrun()) return kOverrun;
      if (copy_coincident(io, v)) continue;
      const uint32_t ref = topo_.reference(v);
      if (ref != kNoVertex) {
        bool same = true;
        for (uint32_t j = 0; j < m; ++j) same = same && at(v)[j] == at(ref)[j];
        last_same = io.bit(same_models[last_same], same);
        if (last_same) {
          std::copy(at(ref), at(ref) + m, at(v));
          continue;
        }
      }
      uint64_t previous = previous0;
      for (uint32_t j = 0; j < m; ++j) {
        const int64_t pred = ref != kNoVertex ? at(ref)[j] : 0;
        int64_t r = at(v)[j] - pred;
        if (!io.residual(models, residual_context(std::min(j, 3u), previous), r, max_abs))
          return "integer residual out of range";
        const int64_t x = pred + r;
        if (x < range.lo || x > range.hi) return "integer outside its component type's range";
        at(v)[j] = x;
        previous = uint64_t(r < 0 ? -r : r);
        if (j == 0) previous0 = previous;
      }
    }
    return nullptr;
  }

  const AttributeTopology& topo_;
  const Quantization& grid_;
  const uint32_t* coords_;
  const AttributeHeader& h_;
  const AttributeInfo& a_;
  const Params& p_;
  std::vector<int64_t>& vals_;
  const uint32_t stride_;
  std::vector<double> units_;

  BitModel copy_models_[2][4];
  uint32_t copy_context_ = 0;
  double side_memory_ = 1.0;
};

// ---- Section layout ----------------------------------------------------------------------------

void write_header(const AttributeHeader& h, const Params& p, std::vector<uint8_t>& out) {
  ByteWriter w(out);
  const AttributeInfo& a = h.info;
  w.u8(h.method);
  w.varint(a.id);
  w.u8(uint32_t(a.kind));
  w.u8(a.components);
  w.u8(uint32_t(a.type));
  w.u8(a.normalized);
  w.u8(a.bits);
  if (a.kind == AttributeKind::Generic) {
    w.u8(p.grid_kind);
    if (p.grid_kind == kGridLattice) {
      for (int64_t k : p.kmin) w.varint(k < 0 ? (uint64_t(-k) << 1) - 1 : uint64_t(k) << 1);  // zigzag
    } else if (p.grid_kind == kGridBinary32) {
      for (double o : p.origin) w.f32(float(o));
      w.f32(float(p.step));
    } else {
      for (double o : p.origin) w.f64(o);
      w.f64(p.step);
    }
  } else if (a.kind == AttributeKind::Normal && h.method != kPredictNeighbours) {
    w.u8(p.flip);
  }
}

bool geometry_method_applies(const AttributeInfo& a, uint32_t cell_size, uint32_t dimension) {
  if (a.kind == AttributeKind::Generic) return a.components == 2 && cell_size == 3;
  if (a.kind == AttributeKind::Normal) return cell_size == 3 && dimension == 3;
  return false;
}

bool method_applies(uint32_t method, const AttributeInfo& a, uint32_t cell_size, uint32_t dimension) {
  if (method == kPredictNeighbours) return true;
  if (method == kPredictGeometry) return geometry_method_applies(a, cell_size, dimension);
  return method == kPredictWelded && a.kind == AttributeKind::Normal &&
         geometry_method_applies(a, cell_size, dimension);
}

std::string vertex_message(const char* what, size_t vertex) {
  return std::string(what) + " (decoded vertex " + std::to_string(vertex) + ")";
}

// Quantises the input into the working values; returns an error message or "".
std::string quantize_input(const AttributeInfo& a, const double* values, size_t n, bool binary32_grids, Params& p,
                           std::vector<int64_t>& vals) {
  const uint32_t m = a.components, stride = stride_of(a);
  vals.assign(n * stride, 0);
  for (size_t i = 0; i < n * m; ++i)
    if (!std::isfinite(values[i])) return vertex_message("non-finite attribute value", i / m);
  switch (a.kind) {
    case AttributeKind::Generic: {
      const int64_t max_q = (int64_t(1) << a.bits) - 1;
      const TypeRange r = type_range(a.type);
      p.origin.assign(m, 0.0);
      if (a.normalized && a.bits >= r.bits) {
        // Exact grid: every value of the integer type is a grid point, so 8-bit colours (16-bit
        // data) at 8 (16) bits decode losslessly.
        const int64_t lo = r.lo < 0 ? -r.hi : 0;
        std::vector<int64_t> kmin(m, r.hi);
        for (size_t i = 0; i < n * m; ++i)
          kmin[i % m] = std::min(kmin[i % m], clamp64(int64_t(std::floor(values[i] * double(r.hi) + 0.5)), lo, r.hi));
        p.grid_kind = kGridLattice;
        p.kmin = kmin;
        p.step = 1.0 / double(r.hi);
        for (uint32_t j = 0; j < m; ++j) p.origin[j] = double(kmin[j]) / double(r.hi);
        for (size_t i = 0; i < n * m; ++i)
          vals[i] = clamp64(int64_t(std::floor(values[i] * double(r.hi) + 0.5)), lo, r.hi) - kmin[i % m];
        return {};
      }
      std::vector<double> hi(m, -INFINITY);
      for (uint32_t j = 0; j < m; ++j) p.origin[j] = n > 0 ? INFINITY : 0.0;
      for (size_t i = 0; i < n * m; ++i) {
        p.origin[i % m] = std::min(p.origin[i % m], values[i]);
        hi[i % m] = std::max(hi[i % m], values[i]);
      }
      double range = 0;
      for (uint32_t j = 0; j < m && n > 0; ++j) range = std::max(range, hi[j] - p.origin[j]);
      if (!std::isfinite(range)) return "the values span more than the float64 range";
      if (n == 0) hi = p.origin;
      const Quantization grid = grid_of_box(p.origin.data(), hi.data(), m, a.bits, binary32_grids);
      p.origin = grid.origin;
      p.step = grid.step;
      bool binary32 = binary32_grids && fits_binary32(p.step);
      for (double o : p.origin) binary32 = binary32 && fits_binary32(o);
      p.grid_kind = binary32 ? kGridBinary32 : kGridBinary64;
      for (size_t i = 0; i < n * m; ++i) {
        const double q = std::floor((values[i] - p.origin[i % m]) / p.step + 0.5);
        vals[i] = q < 0 ? 0 : (q > double(max_q) ? max_q : int64_t(q));
      }
      return {};
    }
    case AttributeKind::Normal:
    case AttributeKind::Tangent: {
      const OctGrid g(a.bits);
      for (size_t i = 0; i < n; ++i) {
        int64_t* o = vals.data() + i * stride;
        if (!oct_from_double(g, values + i * m, o[0], o[1])) {
          o[0] = o[1] = g.centre;  // zero: +z
        } else {
          // The nearest grid point in angle among the 3 x 3 around the rounded one (Meyer et
          // al.'s "precise" variant): rounding in the octahedral plane is not rounding on the sphere.
          const double* x = values + i * m;
          int64_t best[2] = {o[0], o[1]};
          double best_dot = -2;
          for (int64_t ds = -1; ds <= 1; ++ds)
            for (int64_t dt = -1; dt <= 1; ++dt) {
              const int64_t cs = clamp_oct(g, o[0] + ds), ct = clamp_oct(g, o[1] + dt);
              double y[3];
              oct_decode(g, cs, ct, y);
              const double dot = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
              if (dot > best_dot) best_dot = dot, best[0] = cs, best[1] = ct;
            }
          o[0] = best[0];
          o[1] = best[1];
        }
        if (a.kind == AttributeKind::Tangent) o[2] = values[i * m + 3] < 0;
      }
      return {};
    }
    case AttributeKind::Weights: {
      // Largest remainder: floor shares of 2^bits - 1 quanta, the rest to the largest fractions
      // (ties to the lower component); zero weights stay zero.
      const int64_t total = (int64_t(1) << a.bits) - 1;
      for (size_t i = 0; i < n; ++i) {
        const double* w = values + i * m;
        double sum = 0;
        for (uint32_t j = 0; j < m; ++j) {
          if (w[j] < 0) return vertex_message("negative weight", i);
          sum += w[j];
        }
        if (!(sum > 0)) continue;  // all zero: stays all zero
        int64_t* q = vals.data() + i * m;
        double frac[16];
        int64_t left = total;
        for (uint32_t j = 0; j < m; ++j) {
          const double x = w[j] / sum * double(total);
          q[j] = std::min(total, int64_t(std::floor(x)));
          frac[j] = x - double(q[j]);
          left -= q[j];
        }
        while (left > 0) {
          uint32_t best = m;
          for (uint32_t j = 0; j < m; ++j)
            if (w[j] > 0 && (best == m || frac[j] > frac[best])) best = j;
          if (best == m) break;
          ++q[best];
          frac[best] = -1.0;
          --left;
        }
        for (uint32_t j = 0; left > 0 && j < m; ++j)
          if (w[j] > 0) q[j] += left, left = 0;
      }
      return {};
    }
    case AttributeKind::Integer: {
      const TypeRange r = type_range(a.type);
      for (size_t i = 0; i < n * m; ++i) {
        const double x = values[i];
        if (x != std::floor(x)) return vertex_message("non-integer value in an Integer attribute", i / m);
        if (x < double(r.lo) || x > double(r.hi))
          return vertex_message("integer value outside its component type's range", i / m) + ": " +
                 std::to_string(int64_t(x));
        vals[i] = int64_t(x);
      }
      return {};
    }
  }
  return "unknown attribute kind";
}

Status validate_input_description(const AttributeInfo& a) {
  AttributeHeader h;
  h.info = a;
  std::vector<uint8_t> bytes;
  Params p;
  p.origin.resize(a.kind == AttributeKind::Generic && a.components <= 16 ? a.components : 0);
  write_header(h, p, bytes);
  AttributeHeader back;
  return parse_attribute_header(bytes.data(), bytes.size(), 0, 3, back);
}

}  // namespace

size_t component_type_size(ComponentType type) {
  switch (type) {
    case ComponentType::Int8:
    case ComponentType::UInt8: return 1;
    case ComponentType::Int16:
    case ComponentType::UInt16: return 2;
    case ComponentType::Float32:
    case ComponentType::UInt32: return 4;
  }
  return 0;
}

Status parse_attribute_header(const uint8_t* data, size_t size, uint32_t cell_size, uint32_t dimension,
                              AttributeHeader& header) {
  header = AttributeHeader{};
  ByteReader r(data, size);
  header.method = r.u8();
  const uint64_t id = r.varint();
  const uint32_t kind = r.u8(), components = r.u8(), type = r.u8(), normalized = r.u8(), bits = r.u8();
  if (r.failed()) return failure("truncated attribute section header");
  AttributeInfo& a = header.info;
  if (id > 0xFFFFFFFFull) return failure({"attribute id ", id, " exceeds 2^32 - 1"});
  a.id = uint32_t(id);
  if (kind > uint32_t(AttributeKind::Integer)) return failure({"attribute ", id, ": ", "unknown kind ", kind});
  a.kind = AttributeKind(kind);
  if (type > uint32_t(ComponentType::UInt32)) return failure({"attribute ", id, ": ", "unknown component type ", type});
  a.type = ComponentType(type);
  if (normalized > 1) return failure({"attribute ", id, ": ", "normalized must be 0 or 1"});
  a.normalized = normalized == 1;
  a.components = components;
  a.bits = bits;
  if (components < 1 || components > 16) return failure({"attribute ", id, ": ", "components must be 1..16"});
  if (a.kind == AttributeKind::Normal && components != 3)
    return failure({"attribute ", id, ": ", "a Normal has 3 components"});
  if (a.kind == AttributeKind::Tangent && components != 4)
    return failure({"attribute ", id, ": ", "a Tangent has 4 components"});
  if (a.normalized && (a.type == ComponentType::Float32 || a.type == ComponentType::UInt32))
    return failure({"attribute ", id, ": ", "only 8- and 16-bit integer types can be normalized"});
  if (a.kind == AttributeKind::Integer) {
    if (a.normalized) return failure({"attribute ", id, ": ", "an Integer attribute cannot be normalized"});
    if (bits != 0) return failure({"attribute ", id, ": ", "an Integer attribute has bits 0"});
  } else {
    const uint32_t min_bits = (a.kind == AttributeKind::Normal || a.kind == AttributeKind::Tangent) ? 2 : 1;
    if (bits < min_bits || bits > 30)
      return failure({"attribute ", id, ": ", "bits ", bits, " is outside ", min_bits, "..30"});
    if (a.kind != AttributeKind::Generic && a.type != ComponentType::Float32 && !a.normalized)
      return failure({"attribute ", id, ": ", "Normal, Tangent and Weights are Float32 or normalized integers"});
  }
  if (header.method > kPredictWelded) return failure({"attribute ", id, ": ", "unknown method ", header.method});
  if (!method_applies(header.method, a, cell_size, dimension))
    return failure({"attribute ", id, ": ", "geometric prediction does not apply to this attribute and mesh"});
  header.header_bytes = r.position();
  return Status::success();
}

Status encode_attribute(const AttributeContext& ctx, const AttributeInput& input, const double* values,
                        bool binary32_grids, std::vector<uint8_t>& section, bool& used_binary32,
                        const ParallelFor& parallel_for) {
  const size_t n = ctx.topology->vertex_count();
  AttributeInfo a;
  a.id = input.id;
  a.kind = input.kind;
  a.components = input.components;
  a.type = input.type;
  a.normalized = input.normalized;
  a.bits = input.kind == AttributeKind::Integer ? 0 : input.bits;
  if (uint32_t(input.kind) > uint32_t(AttributeKind::Integer) ||
      uint32_t(input.type) > uint32_t(ComponentType::UInt32) || input.components > 255 || input.bits > 255)
    return failure({"attribute ", input.id, ": ", "invalid description"});
  Status st = validate_input_description(a);
  if (!st) return st;
  if (values == nullptr && n > 0) return failure({"attribute ", input.id, ": ", "null values"});
  Params params;
  std::vector<int64_t> vals;
  const std::string bad = quantize_input(a, values, n, binary32_grids, params, vals);
  if (!bad.empty()) return failure({"attribute ", input.id, ": ", bad});
  used_binary32 = a.kind == AttributeKind::Generic && params.grid_kind == kGridBinary32;

  // Every method that applies (and, for normals, both flips) is a trial coding the whole
  // attribute; the smallest section wins, the first of equals. The trials only read the
  // context and their own copy of the values, so they may run at once.
  struct Trial {
    uint32_t method = 0, flip = 0;
    std::vector<uint8_t> out;
    std::string error;
  };
  std::vector<Trial> trials;
  for (uint32_t method = kPredictNeighbours; method <= kPredictWelded; ++method) {
    if (!method_applies(method, a, ctx.topology->cell_size(), ctx.grid->dimension)) continue;
    for (uint32_t flip = 0; flip < (method != kPredictNeighbours && a.kind == AttributeKind::Normal ? 2u : 1u); ++flip)
      trials.push_back({method, flip, {}, {}});
  }
  run_parts(parallel_for, trials.size(), [&](size_t t) {
    Trial& trial = trials[t];
    AttributeHeader h;
    h.info = a;
    h.method = trial.method;
    Params trial_params = params;
    trial_params.flip = trial.flip;
    write_header(h, trial_params, trial.out);
    std::vector<uint8_t> coded;
    RangeEncoder enc(coded);
    Io<RangeEncoder> io(&enc);
    std::vector<int64_t> work = vals;
    AttributeLoop<Io<RangeEncoder>> loop(ctx, h, trial_params, work);
    const char* err = loop.run(io);
    if (err != nullptr) {
      trial.error = err;
      return;
    }
    enc.finish();
    trial.out.insert(trial.out.end(), coded.begin(), coded.end());
  });
  section.clear();
  for (Trial& trial : trials) {
    if (!trial.error.empty()) return failure({"attribute ", input.id, ": ", trial.error});
    if (section.empty() || trial.out.size() < section.size()) section.swap(trial.out);
  }
  return Status::success();
}

Status decode_attribute(const AttributeContext& ctx, const uint8_t* data, size_t size, void* output) {
  AttributeHeader h;
  Status st = parse_attribute_header(data, size, ctx.topology->cell_size(), ctx.grid->dimension, h);
  if (!st) return st;
  const AttributeInfo& a = h.info;
  ByteReader r(data + h.header_bytes, size - h.header_bytes);
  Params params;
  if (a.kind == AttributeKind::Generic) {
    params.grid_kind = r.u8();
    params.origin.resize(a.components);
    if (params.grid_kind == kGridLattice) {
      const TypeRange range = type_range(a.type);
      if (!a.normalized) return failure({"attribute ", a.id, ": ", "the lattice grid needs a normalized type"});
      for (double& o : params.origin) {
        const uint64_t z = r.varint();
        if (r.failed()) return failure({"attribute ", a.id, ": ", "truncated grid parameters"});
        const int64_t k = (z & 1) ? -int64_t(z >> 1) - 1 : int64_t(z >> 1);
        if (z > 0xFFFFFFFFull || k < (range.lo < 0 ? -range.hi : 0) || k > range.hi)
          return failure({"attribute ", a.id, ": ", "lattice origin outside the type's range"});
        o = double(k) / double(range.hi);
      }
      params.step = 1.0 / double(range.hi);
    } else if (params.grid_kind == kGridBinary64 || params.grid_kind == kGridBinary32) {
      const bool binary32 = params.grid_kind == kGridBinary32;
      if (r.remaining() < (binary32 ? 4 : 8) * (size_t(a.components) + 1))
        return failure({"attribute ", a.id, ": ", "truncated grid parameters"});
      for (double& o : params.origin) {
        o = binary32 ? double(r.f32()) : r.f64();
        if (!std::isfinite(o)) return failure({"attribute ", a.id, ": ", "grid origin must be finite"});
      }
      params.step = binary32 ? double(r.f32()) : r.f64();
      if (!(params.step > 0) || !std::isfinite(params.step))
        return failure({"attribute ", a.id, ": ", "grid step must be positive and finite"});
    } else {
      return failure({"attribute ", a.id, ": ", "unknown grid kind ", params.grid_kind});
    }
  } else if (a.kind == AttributeKind::Normal && h.method != kPredictNeighbours) {
    params.flip = r.u8();
    if (r.failed()) return failure({"attribute ", a.id, ": ", "truncated normal parameters"});
    if (params.flip > 1) return failure({"attribute ", a.id, ": ", "flip must be 0 or 1"});
  }
  const size_t n = ctx.topology->vertex_count();
  const size_t payload = h.header_bytes + r.position();
  RangeDecoder dec(data + payload, size - payload);
  Io<RangeDecoder> io(&dec);
  std::vector<int64_t> vals(n * stride_of(a), 0);
  AttributeLoop<Io<RangeDecoder>> loop(ctx, h, params, vals);
  const char* err = loop.run(io);
  if (err != nullptr) return failure({"attribute ", a.id, ": ", "corrupt section: ", err});
  if (dec.overrun()) return failure({"attribute ", a.id, ": ", "truncated or corrupt section (coded data overrun)"});

  uint8_t* out = static_cast<uint8_t*>(output);
  const uint32_t m = a.components;
  switch (a.kind) {
    case AttributeKind::Generic:
      for (size_t i = 0; i < n * m; ++i) {
        const double scaled = double(vals[i]) * params.step;
        store_lossy(out, i, a.type, a.normalized, params.origin[i % m] + scaled);
      }
      break;
    case AttributeKind::Normal:
    case AttributeKind::Tangent: {
      const OctGrid g(a.bits);
      const uint32_t stride = stride_of(a);
      for (size_t i = 0; i < n; ++i) {
        double xyz[3];
        oct_decode(g, vals[i * stride], vals[i * stride + 1], xyz);
        for (uint32_t x = 0; x < 3; ++x) store_lossy(out, i * m + x, a.type, a.normalized, xyz[x]);
        if (a.kind == AttributeKind::Tangent)
          store_lossy(out, i * m + 3, a.type, a.normalized, vals[i * stride + 2] ? -1.0 : 1.0);
      }
      break;
    }
    case AttributeKind::Weights: {
      const double total = double((int64_t(1) << a.bits) - 1);
      for (size_t i = 0; i < n * m; ++i) store_lossy(out, i, a.type, a.normalized, double(vals[i]) / total);
      break;
    }
    case AttributeKind::Integer:
      for (size_t i = 0; i < n * m; ++i) store_integer(out, i, a.type, vals[i]);
      break;
  }
  return Status::success();
}

}  // namespace gencode
