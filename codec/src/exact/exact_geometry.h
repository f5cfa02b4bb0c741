// Exact geometric functions on grid points, for the connectivity stage (paper sections 4-5).
//
// The advancing front orders apex candidates by a geometric criterion (distance to the
// barycentre of the front face, circumradius or aspect ratio of the attached cell) and codes
// the range of that criterion. Encoder and decoder must agree on every comparison, on every
// platform, so everything here is integer arithmetic: no floating point at all. Values come
// back as __int128, WideInt, or exact rationals (ExactRational) compared by cross
// multiplication; log2_floor_scaled turns a rational into the integer the range coder codes.
//
// Points are passed as an array of pointers to rows of d coordinates (`const uint32_t* const*`),
// so callers can name a simplex by its vertices in their own coordinate array without copying:
//   const uint32_t* s[3] = {coords + d * a, coords + d * b, coords + d * c};
//   ExactRational r2 = circumradius_squared(s, 2, d);
// A k-simplex has k + 1 points (k = 1 an edge, 2 a triangle, 3 a tetrahedron).
//
// Bounds (why nothing overflows). Coordinates are grid coordinates, below 2^30 (the codec has
// at most 30 bits per axis), and d <= 16. So an edge vector e = p_i - p_0 has components of
// magnitude at most C = 2^30 - 1, and every squared edge length, Gram entry e_i . e_j and
// Cayley-Menger entry is at most A = 16 C^2 < 2^64.
//  * A minor of size m of a Gram matrix G = E E^T is the inner product of two exterior
//    products of m edge vectors, so its magnitude is at most A^m (Cauchy-Schwarz and
//    Hadamard). Bordering G by b = diag(G) (the circumradius matrix, below) and expanding along
//    the border gives minors of size m at most m^2 A^m. Fraction-free elimination (Bareiss)
//    only stores such minors, m <= 17: below 17^2 2^1088 < 2^1097. Its products pair two minors
//    of size m <= 16, below (16^2 2^1024)^2 = 2^2064, and their differences below 2^2065.
//  * gram determinant <= A^k < 2^1024; circumradius numerator <= k^2 A^(k+1) < 2^1096,
//    denominator 4 det G < 2^1026; aspect ratio numerator S^k with S, the sum of at most
//    C(17, 2) = 136 squared edge lengths, below 2^71.09, so S^16 < 2^1137.5.
// Hence WideInt (1216 bits) holds every stored or returned value with 78 bits to spare, and
// WideInt2 (2432 bits) every product of two WideInts: Bareiss steps, and compare().
// log2_floor_scaled works on fourth powers of WideInts times at most 2^4, in 4 * 19 + 1 limbs.
// No heap: the largest elimination (k = 16) keeps its 153 entries, about 25 KB, on the stack.
//
// Out-of-range input is defined, never undefined: coordinates >= 2^30 (or Gram vector
// components of magnitude >= 2^30) make a simplex count as degenerate (volume 0, circumradius
// and aspect ratio infinite); d outside 1..16 likewise; k > d is genuinely degenerate.
#pragma once

#include <cstdint>

#include "exact/wide_int.h"

namespace gencode {

constexpr uint32_t kMaxExactDimension = 16;         // ambient dimension d
constexpr uint32_t kMaxExactSimplexDimension = 16;  // k: at most 17 points
constexpr uint32_t kExactCoordinateBits = 30;       // coordinates < 2^30

// num / den with den > 0; den == 0 is +infinity (degenerate simplices), and then num is 1.
// Not reduced: compare values with compare(), not by their fields.
struct ExactRational {
  WideInt num;
  WideInt den;
};

inline bool is_infinite(const ExactRational& q) { return q.den.is_zero(); }
inline ExactRational infinite_rational() { return ExactRational{WideInt(1), WideInt(0)}; }

// |k w - sum(face)|^2 = k^2 |w - barycentre(face)|^2 for a face of k points (k >= 1).
// Fits: each component is a sum of k differences of magnitude < 2^32 (any uint32 input), so at
// most 17 * 2^32 < 2^37 for k <= 17, its square < 2^74, and 16 of those < 2^78 < 2^128.
// (k up to 2^28 still fits.)
unsigned __int128 squared_distance_to_barycentre(const uint32_t* const* face, uint32_t k, const uint32_t* w,
                                                 uint32_t d);

// det(V V^T) for the k x d row-major matrix V (k vectors of d components, each of magnitude
// < 2^30): (k!)^2 vol^2 of the simplex spanned by the rows from the origin. Exact; 0 for
// dependent vectors, and for k > d. k = 0 gives 1 (the empty determinant).
WideInt gram_determinant(const int64_t* vectors, uint32_t k, uint32_t d);

// (k!)^2 vol^2 of the k-simplex (k + 1 points): the Gram determinant of its edge vectors
// p_i - p_0. Non-negative, 0 exactly when degenerate.
WideInt squared_volume_scaled(const uint32_t* const* simplex, uint32_t k, uint32_t d);

// The squared circumradius of the k-simplex (k >= 1), exactly. It equals the Cayley-Menger
// form -det(D) / (2 det(CM)) (D: the (k+1) x (k+1) squared edge lengths; CM: D bordered by
// ones with a 0 corner), computed through the identities det(CM) = (-1)^(k+1) 2^k det(G) and
// det(D) = (-1)^(k+1) 2^(k-1) det(B), with G the Gram matrix of the edge vectors and
// B = [[G, b], [b^T, 0]], b_i = |p_i - p_0|^2 = G_ii: num = -det(B) = b^T adj(G) b,
// den = 4 det(G). Working on G rather than D keeps the matrix entries 65-bit and its leading
// minors positive, so elimination needs no pivoting and no larger intermediates.
// Degenerate simplices: infinite. k = 0: 0.
ExactRational circumradius_squared(const uint32_t* const* simplex, uint32_t k, uint32_t d);

// The paper's triangle aspect ratio (sum of squared edge lengths / area) for k-simplices:
// S^k / ((k!)^2 vol^2), S the sum of the squared lengths of all C(k+1, 2) edges. Scale
// invariant; for triangles it is (paper ratio)^2 / 4 (an equilateral triangle gives 12).
// Degenerate simplices: infinite.
ExactRational aspect_ratio(const uint32_t* const* simplex, uint32_t k, uint32_t d);

// -1, 0 or 1 as a <, == or > b. Infinite values are equal to each other and larger than every
// finite one. A negative den is allowed (the value is then num / den as usual).
int compare(const ExactRational& a, const ExactRational& b);

// floor(2^f log2(q)) for q > 0, f = fraction_bits, exactly: the largest i with
// 2^i <= q^(2^f). f is at most kMaxLog2FractionBits (larger values are taken as that limit:
// exactness needs q^(2^f), fourth powers at f = 2 already reach 4900 bits).
// q <= 0 gives kLog2OfZero, an infinite q kLog2OfInfinity; finite values lie strictly between
// (|result| < 4 * 1216 + 4).
constexpr uint32_t kMaxLog2FractionBits = 2;
constexpr int32_t kLog2OfZero = INT32_MIN;
constexpr int32_t kLog2OfInfinity = INT32_MAX;
int32_t log2_floor_scaled(const ExactRational& q, uint32_t fraction_bits);

// The general algorithms without the closed forms used for small k (k <= 2, and k = d = 3).
// Both give the very same numbers (the closed forms expand the same determinants); exposed so
// that the tests can check it.
WideInt gram_determinant_bareiss(const int64_t* vectors, uint32_t k, uint32_t d);
ExactRational circumradius_squared_bareiss(const uint32_t* const* simplex, uint32_t k, uint32_t d);

}  // namespace gencode
