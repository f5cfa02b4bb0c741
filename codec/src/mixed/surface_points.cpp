// SurfacePoints: see surface_points.h. The coding of a point is written once, as a template
// over the side (coding_sides.h), for the encoder and the decoder; then the encoder's choice of
// each point's triangle. (Its own file, out of mixed_coder.cpp: the WebAssembly core unrolls
// that file's loops, which would triple this rarely used code.)
#include "mixed/surface_points.h"

#include <algorithm>
#include <climits>

#include "mixed/coding_sides.h"
#include "mixed/position_coder.h"
#include "mixed/residual_coder.h"
#include "octahedral.h"  // floor_div, floor_div64

namespace gencode::mixed {

namespace {

constexpr uint32_t kPointSizeBins = 16;  // bit length of an interval of the triangle (predict_point)

struct SurfacePointModels {
  BitModel gap[kExpGolombContexts];
  ResidualModels residuals{3 * kPointSizeBins};  // [coordinate: u, v, n][interval's bit length]
};

// What a point's prediction takes from its triangle (a, b, c): the grid axis n of the largest
// normal component, then the two others ascending (u, v), and the exact normal (b - a) x (c - a).
struct PointFrame {
  uint32_t axis[3];
  int64_t normal[3];
};

inline PointFrame point_frame(const int64_t* a, const int64_t* b, const int64_t* c) {
  PointFrame f;
  const uint32_t n = normal_axis(a, b, c);
  f.axis[0] = n, f.axis[1] = n == 0 ? 1u : 0u, f.axis[2] = n == 2 ? 1u : 2u;
  int64_t u[3], v[3];
  for (int k = 0; k < 3; ++k) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
  f.normal[0] = u[1] * v[2] - u[2] * v[1];
  f.normal[1] = u[2] * v[0] - u[0] * v[2];
  f.normal[2] = u[0] * v[1] - u[1] * v[0];
  return f;
}

// The normal coordinate of the triangle's plane above (pu, pv) on the two other axes, rounded
// half up: a_n + floor((2 m + d) / (2 d)) with m / d = -(N_u (pu - a_u) + N_v (pv - a_v)) / N_n,
// d > 0 (both negated when N_n < 0). |N_u|, |N_v| <= |N_n|, so the offset is at most
// |pu - a_u| + |pv - a_v| + 1 (below 2^31 in the grid), and every product is below 2^92: exact in
// 128 bits. A degenerate triangle (N = 0) predicts a_n.
[[gnu::noinline]] int64_t plane_height(const PointFrame& f, const int64_t* a, int64_t pu, int64_t pv) {
  const uint32_t n = f.axis[0], u = f.axis[1], v = f.axis[2];
  __int128 d = f.normal[n];
  if (d == 0) return a[n];
  __int128 m = -(__int128(f.normal[u]) * (pu - a[u]) + __int128(f.normal[v]) * (pv - a[v]));
  if (d < 0) m = -m, d = -d;
  return a[n] + int64_t(floor_div(2 * m + d, 2 * d));
}

// A point's prediction for its coordinate r (0: on u, 1: on v, 2: on n) and the context of its
// residual, from the coordinates coded before it (p[u] for r >= 1, p[u] and p[v] for r = 2). A
// point in the triangle's projection is about uniform in it: u is predicted halfway between the
// centroid and the middle corner (where the density of u peaks), in the context of the bit
// length of the triangle's span on u; v by the middle of the triangle's
// section at p[u] (clamped to the span), in the context of the section's bit length, so that
// both cost about log2 of the projected area; n by the plane, in one context.
inline uint32_t interval_bin(uint64_t w) { return std::min(bit_length(w), kPointSizeBins - 1); }

struct PointPrediction {
  int64_t value;
  uint32_t context;
};

// (Out of line, as plane_height, and every call below: surface points are rare, and the
// WebAssembly core has a size goal.)
[[gnu::noinline]] PointPrediction predict_point(const PointFrame& f, const int64_t* const* t, uint32_t r,
                                                const int64_t* p) {
  const uint32_t u = f.axis[1], v = f.axis[2];
  const int64_t lo_u = std::min({t[0][u], t[1][u], t[2][u]}), hi_u = std::max({t[0][u], t[1][u], t[2][u]});
  const uint32_t span_bin = interval_bin(uint64_t(hi_u - lo_u));
  if (r == 0) {
    const int64_t sum = t[0][u] + t[1][u] + t[2][u], middle = sum - lo_u - hi_u;
    return {(third_rounded(sum) + middle) >> 1, span_bin};
  }
  if (r == 2) return {plane_height(f, t[0], p[u], p[v]), 2 * kPointSizeBins};
  // The section: the v of each edge at x (an end's when the edge lies along v), x in the span.
  const int64_t x = std::min(std::max(p[u], lo_u), hi_u);
  int64_t lo = INT64_MAX, hi = INT64_MIN;
  for (uint32_t s = 0; s < 3; ++s) {
    const int64_t *e = t[s], *g = t[s == 2 ? 0 : s + 1];
    if ((x < e[u] && x < g[u]) || (x > e[u] && x > g[u])) continue;
    // (floor_div64 wants d > 0: both signs flipped when the edge runs toward lower u.)
    const int64_t du = g[u] - e[u], dv = (g[v] - e[v]) * (x - e[u]);
    const int64_t y0 = du == 0 ? e[v] : e[v] + (du > 0 ? floor_div64(dv, du) : floor_div64(-dv, -du));
    const int64_t y1 = du == 0 ? g[v] : y0;
    lo = std::min({lo, y0, y1}), hi = std::max({hi, y0, y1});
  }
  return {lo + ((hi - lo) >> 1), kPointSizeBins + interval_bin(uint64_t(hi - lo))};
}

// One coordinate x from its prediction, the residual times `sign`, checked against the grid.
template <class Side>
[[gnu::noinline]] Status code_coordinate(Side& side, SurfacePointModels& m, const PointPrediction& predicted,
                                         int64_t sign, uint32_t extent, int64_t& x) {
  int64_t w = sign * (x - predicted.value);
  if (!side.residual(m.residuals[predicted.context], w))
    return Status::failure("mixed section: corrupt surface point residual");
  x = predicted.value + sign * w;  // (|value| < 2^32, |w| < 2^34)
  if (x < 0 || x > int64_t(extent)) return Status::failure("mixed section: a surface point outside the grid");
  return Status::success();
}

// One point: the gap from the previous point's triangle (`triangle`: in, the previous one, 0
// for the first point; out, this one; next_triangle: the encoder's), then the residuals on u, v,
// n. p: in (encoder) or out (decoder), the point's grid coordinates, checked against the grid.
template <class Side>
Status code_surface_point(Side& side, SurfacePointModels& m, const SurfaceFront& front, const uint32_t* extent,
                          uint32_t& triangle, uint32_t next_triangle, int64_t* p) {
  const uint32_t count = front.triangle_count();
  uint32_t gap = next_triangle - triangle;
  if (!side.exp_golomb(m.gap, count - 1 - triangle, gap))
    return Status::failure("mixed section: a surface point's triangle out of range");
  triangle += gap;
  const uint32_t* t = front.triangle(triangle);
  const int64_t* corners[3] = {front.position(t[0]), front.position(t[1]), front.position(t[2])};
  const PointFrame f = point_frame(corners[0], corners[1], corners[2]);
  for (uint32_t r = 0; r < 3; ++r) {
    const uint32_t axis = f.axis[r == 2 ? 0 : r + 1];
    // The normal residual along the triangle's orientation: a surface bulges out of its
    // chords (on stanford-bunny's points, +1 twice as often as -1).
    const int64_t sign = r == 2 && f.normal[f.axis[0]] < 0 ? -1 : 1;
    const Status st = code_coordinate(side, m, predict_point(f, corners, r, p), sign, extent[axis], p[axis]);
    if (!st) return st;
  }
  return Status::success();
}

// The encoder's choice of triangles.
// The cost of a residual as the coder's binarisation spends it, roughly: a zero flag, then a
// sign and an Exp-Golomb code of about twice the bit length.
uint32_t residual_bits(int64_t w) { return w == 0 ? 1 : 2 * bit_length(magnitude(w)) + 1; }

// Whether (p_u, p_v) lies in the triangle's projection on u, v (exact: products below 2^62).
bool projects_inside(const PointFrame& f, const int64_t* const* t, const int64_t* p) {
  const uint32_t u = f.axis[1], v = f.axis[2];
  int sign = 0;
  for (uint32_t s = 0; s < 3; ++s) {
    const int64_t *e = t[s], *g = t[s == 2 ? 0 : s + 1];
    const int64_t o = (g[u] - e[u]) * (p[v] - e[v]) - (g[v] - e[v]) * (p[u] - e[u]);
    if (o == 0) continue;
    if (sign != 0 && (o > 0) != (sign > 0)) return false;
    sign = o > 0 ? 1 : -1;
  }
  return true;
}

// A point's estimated bits from a triangle (its corners t, frame f): inside the triangle's
// projection about log2 of the intervals u and v are predicted in, whatever its place in them,
// plus the normal residual; outside, 8 and its residuals at about twice their bit lengths (the
// coder's contexts are those of points inside).
uint32_t residuals_bits(const PointFrame& f, const int64_t* const* t, const int64_t* p, bool inside) {
  uint32_t bits = inside ? 0 : 8;
  for (uint32_t r = 0; r < 3; ++r) {
    const PointPrediction predicted = predict_point(f, t, r, p);
    const int64_t w = p[f.axis[r == 2 ? 0 : r + 1]] - predicted.value;
    bits += r < 2 && inside ? predicted.context % kPointSizeBins : residual_bits(w);
  }
  return bits;
}

// (A collision only adds candidates: their costs are computed exactly.)
uint64_t cell_key(int64_t x, int64_t y, int64_t z) {
  return uint64_t(x) * 0x9E3779B97F4A7C15ull ^ uint64_t(y) * 0xC2B2AE3D27D4EB4Full ^ uint64_t(z);
}

}  // namespace

void encode_surface_points(RangeEncoder& enc, const SurfaceFront& front, const uint32_t* extent,
                           const std::vector<std::pair<uint32_t, uint32_t>>& surface,
                           const std::vector<uint32_t>& rest) {
  SurfacePointModels models;
  EncodeSide side{enc};
  uint32_t triangle = 0;
  for (const auto& [t, i] : surface) {
    int64_t p[3] = {rest[size_t(i) * 3], rest[size_t(i) * 3 + 1], rest[size_t(i) * 3 + 2]};
    code_surface_point(side, models, front, extent, triangle, t, p);
  }
}

Status decode_surface_points(RangeDecoder& dec, const SurfaceFront& front, const uint32_t* extent, size_t count,
                             uint32_t* out) {
  SurfacePointModels models;
  DecodeSide side{dec};
  uint32_t triangle = 0;
  for (size_t j = 0; j < count; ++j) {
    int64_t p[3] = {0, 0, 0};
    const Status st = code_surface_point(side, models, front, extent, triangle, 0, p);
    if (!st) return st;
    for (int i = 0; i < 3; ++i) out[j * 3 + i] = uint32_t(p[i]);
  }
  return Status::success();
}

std::vector<uint32_t> choose_surface_triangles(const SurfaceFront& front, uint32_t search_shift, const uint32_t* points,
                                               size_t count, uint32_t max_bits) {
  std::vector<uint32_t> chosen(count, kNoIndex);
  const uint32_t vertices = front.vertex_count(), triangles = front.triangle_count();
  if (count == 0 || triangles == 0) return chosen;
  // Each vertex's triangles (compressed rows), and the vertices sorted by their search cell.
  std::vector<uint32_t> first(size_t(vertices) + 1, 0), incident(size_t(triangles) * 3);
  for (uint32_t t = 0; t < triangles; ++t)
    for (uint32_t j = 0; j < 3; ++j) ++first[front.triangle(t)[j] + 1];
  for (uint32_t v = 0; v < vertices; ++v) first[v + 1] += first[v];
  {
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (uint32_t t = 0; t < triangles; ++t)
      for (uint32_t j = 0; j < 3; ++j) incident[fill[front.triangle(t)[j]]++] = t;
  }
  const auto key_of = [&](const int64_t* q) {
    return cell_key(q[0] >> search_shift, q[1] >> search_shift, q[2] >> search_shift);
  };
  std::vector<std::pair<uint64_t, uint32_t>> cells(vertices);
  for (uint32_t v = 0; v < vertices; ++v) cells[v] = {key_of(front.position(v)), v};
  std::sort(cells.begin(), cells.end());
  // Bounded work a point: the vertices of 27 cells, at most kMaxVisits of them, and at most
  // kMaxCandidates of their triangles (a vertex may have thousands: a fan, a cone's apex).
  constexpr uint32_t kMaxVisits = 256, kMaxCandidates = 2048;
  std::vector<uint32_t> candidates;
  std::vector<uint8_t> inside;
  for (size_t i = 0; i < count; ++i) {
    const int64_t p[3] = {points[i * 3], points[i * 3 + 1], points[i * 3 + 2]};
    candidates.clear();
    uint32_t visits = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int64_t cx = (p[0] >> search_shift) + dx, cy = (p[1] >> search_shift) + dy,
                        cz = (p[2] >> search_shift) + dz;
          if (cx < 0 || cy < 0 || cz < 0) continue;
          const uint64_t key = cell_key(cx, cy, cz);
          auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(key, uint32_t(0)));
          for (; it != cells.end() && it->first == key && visits < kMaxVisits; ++it, ++visits)
            for (uint32_t k = first[it->second]; k < first[it->second + 1] && candidates.size() < kMaxCandidates; ++k)
              candidates.push_back(incident[k]);
        }
    // Each triangle once (it comes with each of its vertices), the lowest first. Those whose
    // projection holds the point are scored first, the others only when there is none: the
    // projection test is a few products, the score three predictions.
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    inside.assign(candidates.size(), 0);
    bool any_inside = false;
    for (size_t c = 0; c < candidates.size(); ++c) {
      const uint32_t* t = front.triangle(candidates[c]);
      const int64_t* corners[3] = {front.position(t[0]), front.position(t[1]), front.position(t[2])};
      inside[c] = projects_inside(point_frame(corners[0], corners[1], corners[2]), corners, p);
      any_inside = any_inside || inside[c];
    }
    uint32_t best = kNoIndex, best_bits = max_bits + 1;
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (any_inside && !inside[c]) continue;
      const uint32_t* t = front.triangle(candidates[c]);
      const int64_t* corners[3] = {front.position(t[0]), front.position(t[1]), front.position(t[2])};
      const uint32_t bits = residuals_bits(point_frame(corners[0], corners[1], corners[2]), corners, p, inside[c]);
      if (bits < best_bits) best = candidates[c], best_bits = bits;
    }
    chosen[i] = best;
  }
  return chosen;
}

}  // namespace gencode::mixed
