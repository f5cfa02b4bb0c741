// LocalFrame: an exactly invertible map of integer residuals into the frame of a gate triangle
// (normal, along the gate edge, across it), so that each component gets its own statistics:
// the normal component is the surface's bending, the two tangential ones the sampling's
// irregularity. The rotation is the product of three plane (Givens) rotations, each done as
// three integer lifting steps (Daubechies and Sweldens, "Factoring wavelet transforms into
// lifting steps", 1998): rounding inside each step keeps the map a bijection of Z^3, so the
// decoder inverts it exactly. Every coefficient is computed with IEEE-754 binary64 +, -, *, /
// and sqrt in the order written here, without contraction (the build uses -ffp-contract=off).
// Specified in extension_spec/bitstream.md, "Mixed section", "Local frame".
#pragma once

#include <cmath>
#include <cstdint>

namespace gencode {

struct PlaneRotation {
  uint32_t i, j;  // the axes it mixes
  bool flip;      // rotate by pi first (negate both): keeps the lifting steps' cosine >= 0
  double t, s;    // tan(theta / 2) and sin(theta), theta the rotation once flipped
};

struct LocalFrame {
  PlaneRotation steps[3];
};

namespace frame_detail {
inline int64_t round_half_up(double x) { return int64_t(std::floor(x + 0.5)); }

// The rotation in plane (i, j) that takes (vi, vj) onto the +i axis: cos = vi / r, sin = -vj / r.
inline PlaneRotation aligning(uint32_t i, uint32_t j, double vi, double vj) {
  const double r = std::sqrt(vi * vi + vj * vj);
  double c = 1.0, s = 0.0;
  if (r > 0.0) {
    c = vi / r;
    s = -vj / r;
  }
  PlaneRotation p{i, j, c < 0.0, 0.0, 0.0};
  if (p.flip) c = -c, s = -s;
  p.t = s / (1.0 + c);
  p.s = s;
  return p;
}

// The same rotation applied to a real vector (for tracking the frame's axes).
inline void rotate_real(const PlaneRotation& p, double* v) {
  double x = v[p.i], y = v[p.j];
  if (p.flip) x = -x, y = -y;
  const double c = 1.0 - p.t * p.s;
  v[p.i] = c * x - p.s * y;
  v[p.j] = p.s * x + c * y;
}
}  // namespace frame_detail

// The frame of gate triangle (a, b, c): axis 0 its normal (b - a) x (c - a), axis 1 along b - a,
// axis 2 the third. Degenerate triangles give identity steps.
inline LocalFrame local_frame(const int64_t* a, const int64_t* b, const int64_t* c) {
  using namespace frame_detail;
  double u[3], v[3], n[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = double(b[k] - a[k]);
    v[k] = double(c[k] - a[k]);
  }
  n[0] = u[1] * v[2] - u[2] * v[1];
  n[1] = u[2] * v[0] - u[0] * v[2];
  n[2] = u[0] * v[1] - u[1] * v[0];
  LocalFrame f;
  f.steps[0] = aligning(0, 1, n[0], n[1]);
  rotate_real(f.steps[0], n);
  rotate_real(f.steps[0], u);
  f.steps[1] = aligning(0, 2, n[0], n[2]);
  rotate_real(f.steps[1], u);
  f.steps[2] = aligning(1, 2, u[1], u[2]);
  return f;
}

inline void lift_forward(const PlaneRotation& p, int64_t* w) {
  using frame_detail::round_half_up;
  int64_t x = w[p.i], y = w[p.j];
  if (p.flip) x = -x, y = -y;
  x -= round_half_up(p.t * double(y));
  y += round_half_up(p.s * double(x));
  x -= round_half_up(p.t * double(y));
  w[p.i] = x, w[p.j] = y;
}

inline void lift_inverse(const PlaneRotation& p, int64_t* w) {
  using frame_detail::round_half_up;
  int64_t x = w[p.i], y = w[p.j];
  x += round_half_up(p.t * double(y));
  y -= round_half_up(p.s * double(x));
  x += round_half_up(p.t * double(y));
  if (p.flip) x = -x, y = -y;
  w[p.i] = x, w[p.j] = y;
}

// The blend of the prediction toward the regular apex, in the frame: `quarters` / 4 of the
// difference between the regular triangle's apex on the gate edge (in the gate triangle's plane,
// on the side away from c, at height |b - a| sqrt(3) / 2 over the edge's midpoint) and the
// parallelogram point a + b - c, rounded per grid axis. Meshes of
// near-regular triangles (remeshed, scanned) predict better with it; irregular, artist-made ones
// without: the encoder tries each and keeps the smallest stream.
// The direction d = regular apex - parallelogram point, in grid units (false: a degenerate gate
// triangle, no offset); the offset of a blend of `quarters` is round(quarters / 4 * d) per axis.
inline bool regular_apex_direction(const int64_t* a, const int64_t* b, const int64_t* c, double* d) {
  double u[3], v[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = double(b[k] - a[k]);
    v[k] = double(c[k] - a[k]);
  }
  const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  if (!(uu > 0.0)) return false;
  const double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const double t = uv / uu;
  double perp[3];
  for (int k = 0; k < 3; ++k) perp[k] = v[k] - t * u[k];
  const double pp = std::sqrt(perp[0] * perp[0] + perp[1] * perp[1] + perp[2] * perp[2]);
  if (!(pp > 0.0)) return false;
  const double height = std::sqrt(uu) * 0.8660254037844386 / pp;  // sqrt(3) / 2, nearest binary64
  for (int k = 0; k < 3; ++k) d[k] = (v[k] - 0.5 * u[k]) - height * perp[k];
  return true;
}

inline void regular_apex_offset(const double* d, bool valid, uint32_t quarters, int64_t* offset) {
  offset[0] = offset[1] = offset[2] = 0;
  if (quarters == 0 || !valid) return;
  const double alpha = 0.25 * double(quarters);
  for (int k = 0; k < 3; ++k) offset[k] = frame_detail::round_half_up(alpha * d[k]);
}

// Residual (x, y, z) -> (normal, along, across), and back.
inline void to_frame(const LocalFrame& f, int64_t* w) {
  for (const PlaneRotation& p : f.steps) lift_forward(p, w);
}
inline void from_frame(const LocalFrame& f, int64_t* w) {
  for (int k = 2; k >= 0; --k) lift_inverse(f.steps[k], w);
}

}  // namespace gencode
