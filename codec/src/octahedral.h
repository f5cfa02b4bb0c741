// Octahedral unit-vector quantisation for the Normal and Tangent attributes.
//
// Reference: Q. Meyer, J. Suessmuth, G. Sussner, M. Stamminger, G. Greiner, "On Floating-Point
// Normal Vectors", Computer Graphics Forum 29(4), 2010 (the octahedral map); the grid with an odd
// number of values per axis, so that the axes and the equator are representable, follows Draco's
// OctahedronToolBox (draco/compression/attributes/normal_compression_utils.h).
// Specified in extension_spec/README.md, "Octahedral coordinates".
//
// With b bits per coordinate, M = 2^b - 2 and C = M / 2: a unit vector is a pair (s, t) of
// integers in [0, M]; (C, C) is +z. Every rule here is a fixed sequence of IEEE-754 binary64
// operations (the library is compiled with -ffp-contract=off) or exact integer arithmetic.
#pragma once

#include <cmath>
#include <cstdint>

namespace gencode {

struct OctGrid {
  int64_t max = 0;     // M = 2^bits - 2
  int64_t centre = 0;  // C = M / 2
  explicit OctGrid(uint32_t bits) : max((int64_t(1) << bits) - 2), centre(((int64_t(1) << bits) - 2) / 2) {}
};

// (s, t) -> unit vector, in binary64 (the float32 output is the conversion of each component).
inline void oct_decode(const OctGrid& g, int64_t s, int64_t t, double out[3]) {
  const double c = double(g.centre);
  double u = double(s - g.centre) / c;
  double v = double(t - g.centre) / c;
  const double w = (1.0 - std::fabs(u)) - std::fabs(v);
  if (w < 0) {
    const double fu = (1.0 - std::fabs(v)) * (u >= 0 ? 1.0 : -1.0);
    const double fv = (1.0 - std::fabs(u)) * (v >= 0 ? 1.0 : -1.0);
    u = fu;
    v = fv;
  }
  const double len = std::sqrt((u * u + v * v) + w * w);
  out[0] = u / len;
  out[1] = v / len;
  out[2] = w / len;
}

inline int64_t clamp_oct(const OctGrid& g, int64_t x) { return x < 0 ? 0 : (x > g.max ? g.max : x); }

// A binary64 direction -> (s, t): floor(C * u + 0.5) + C after the L1 projection and fold.
// Returns false for a zero or non-finite vector (s, t untouched).
inline bool oct_from_double(const OctGrid& g, const double x[3], int64_t& s, int64_t& t) {
  const double l1 = (std::fabs(x[0]) + std::fabs(x[1])) + std::fabs(x[2]);
  if (!(l1 > 0) || !std::isfinite(l1)) return false;
  double u = x[0] / l1, v = x[1] / l1;
  if (x[2] < 0) {
    const double fu = (1.0 - std::fabs(v)) * (u >= 0 ? 1.0 : -1.0);
    const double fv = (1.0 - std::fabs(u)) * (v >= 0 ? 1.0 : -1.0);
    u = fu;
    v = fv;
  }
  const double c = double(g.centre);
  s = clamp_oct(g, int64_t(std::floor(c * u + 0.5)) + g.centre);
  t = clamp_oct(g, int64_t(std::floor(c * v + 0.5)) + g.centre);
  return true;
}

// floor(n / d) for d > 0, exact.
inline int64_t floor_div64(int64_t n, int64_t d) {
  const int64_t q = n / d;
  return (q * d != n && n < 0) ? q - 1 : q;
}
inline __int128 floor_div(__int128 n, __int128 d) {
  const __int128 q = n / d;
  return (q * d != n && n < 0) ? q - 1 : q;
}

// An exact integer direction (|X|, |Y|, |Z| < 2^120) -> (s, t), rounding C * u to the nearest
// integer, ties up: s = C + floor((2 C X' + L1) / (2 L1)). While L1 >= 2^96 (never under the
// default limits) the three are first halved, rounding down, so that 2 C X' fits. Returns false
// for the zero vector.
inline bool oct_from_int(const OctGrid& g, __int128 X, __int128 Y, __int128 Z, int64_t& s, int64_t& t) {
  const __int128 limit = __int128(1) << 96;
  auto abs128 = [](__int128 x) { return x < 0 ? -x : x; };
  while (abs128(X) + abs128(Y) + abs128(Z) >= limit) {
    X = floor_div(X, 2);
    Y = floor_div(Y, 2);
    Z = floor_div(Z, 2);
  }
  const __int128 ax = abs128(X), ay = abs128(Y), az = abs128(Z);
  const __int128 l1 = ax + ay + az;
  if (l1 == 0) return false;
  if (Z < 0) {
    const __int128 fx = (X >= 0 ? 1 : -1) * (l1 - ay);
    const __int128 fy = (Y >= 0 ? 1 : -1) * (l1 - ax);
    X = fx;
    Y = fy;
  }
  // The same quotients in 64 bits when 2 C |X'| + L1 <= (2 C + 1) L1 fits (16-bit positions and
  // normals: always): WebAssembly has no 128-bit division, and its software one (__divti3) was
  // a visible part of the web decoder's time on meshes with normals.
  if (l1 <= __int128(INT64_MAX / (2 * g.centre + 1))) {
    const int64_t l = int64_t(l1), c = g.centre;
    s = g.centre + floor_div64(2 * c * int64_t(X) + l, 2 * l);
    t = g.centre + floor_div64(2 * c * int64_t(Y) + l, 2 * l);
    return true;
  }
  const __int128 c = g.centre;
  s = g.centre + int64_t(floor_div(2 * c * X + l1, 2 * l1));
  t = g.centre + int64_t(floor_div(2 * c * Y + l1, 2 * l1));
  return true;
}

}  // namespace gencode
