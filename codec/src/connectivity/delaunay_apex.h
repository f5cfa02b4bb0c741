// The Delaunay prior's apex (the default prior; Lewiner et al., GEncode, section 5, "Delaunay
// constraint", made exact): for a front face, the valid vertex beyond it whose cell has the
// smallest circumsphere key (exact/circumcentre_key.h for triangles, exact/circumsphere_key.h
// above), searched for past the near list; and the tie row, the model row of the near list's
// first place. The near list (near_list.h) calls both.
//
// Header-only: on the decoder's per-face path.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "connectivity/candidate_query.h"
#include "connectivity/constants.h"
#include "connectivity/front.h"
#include "exact/circumcentre_key.h"
#include "exact/circumsphere_key.h"
#include "exact/int128.h"

namespace gencode {
namespace connectivity {

inline bool less_key(const CircumcentreKey& x, const CircumcentreKey& y) { return circumcentre_less(x, y); }
inline bool less_key(const CircumsphereKey& x, const CircumsphereKey& y) { return circumsphere_less(x, y); }

// Quantisation (and, on meshes that are not Delaunay, the mesher) moves near-cocircular apexes
// past each other, so the near list's first entry is wrong mostly when the second's
// circumcentre height is close to it: rows 0 to 4 for a gap h1 - h0, relative to the face's
// longest edge (norm = N(tau) = k^2 times its square), below 2^-8, 2^-6, 2^-4, 2^-2 or more.
// Binary64, exactly as the spec defines it.
inline uint32_t tie_row_of(uint32_t k, double h0, double h1, u128 norm) {
  const double gap = double(k) * (h1 - h0) / std::sqrt(binary64_of(norm));
  return gap < 0x1p-8 ? 0 : gap < 0x1p-6 ? 1 : gap < 0x1p-4 ? 2 : gap < 0x1p-2 ? 3 : 4;  // NaN: 4
}

// sigma^2 = the mean squared distance of tau's vertices to their barycentre, exactly
// sum_i |k t_i - S|^2 / k^3, in binary64 (within a factor 1 + 2^-50).
inline double face_spread(const Front& front, uint32_t face, const int64_t* centre) {
  const uint32_t k = front.k();
  const uint32_t* tau = front.sorted_vertices(face);
  u128 sum = 0;
  for (uint32_t i = 0; i < k; ++i) sum += front.scaled_distance(tau[i], centre);
  return u128_to_double(sum) / (double(k) * double(k) * double(k));
}

// An integer above every G(tau, w') = k^2 |w' - b|^2 of a far-side w' whose key precedes the
// best's (b: tau's barycentre, R: the best cell's circumradius). w' lies on its own sphere
// through tau, whose centre c' sits at height h' <= h over tau's circumcentre c_tau; with
// |c_tau - b|^2 = rho^2 - sigma^2 (tau's vertices lie on its circumsphere, radius rho <= R):
// for h' >= 0, |w' - b| <= R' + |c' - b| = R' + sqrt(R'^2 - sigma^2) <= R + sqrt(R^2 - sigma^2);
// for h' < 0, w' is on the cap beyond tau, within rho of c_tau, and |w' - b| < rho +
// sqrt(rho^2 - sigma^2), no more. So G < k^2 (R + sqrt(R^2 - sigma^2))^2. In binary64 R^2 and
// sigma^2 are within 2^-48 (relative) of their values: widened by 2^-44 each way before the
// subtraction and by 2^-40 after the last product, the result bounds the exact one.
inline u128 delaunay_reach(uint32_t k, double radius2, double spread, u128 cap) {
  const double r2 = radius2 * (1.0 + 0x1p-44), s2 = spread * (1.0 - 0x1p-44);
  const double offset2 = r2 > s2 ? r2 - s2 : 0.0;
  const double root = std::sqrt(r2) + std::sqrt(offset2 * (1.0 + 0x1p-44));
  const double value = double(k) * double(k) * root * root * (1.0 + 0x1p-40);
  if (!(value < 0x1p125)) return cap;                                        // also NaN
  const u128 r = (value < 0x1p63 ? u128(int64_t(value)) : u128(value)) + 2;  // the same truncation, inline below 2^63
  return r < cap ? r : cap;
}

// Calls step(G, v) for the points with lo <= G < hi in (G, v) order until it returns false, as
// nearest_first(centre, k, lo, ...) would (step stops by itself at G >= hi: its bound only
// shrinks), from the uniform grid: one ball query, its points sorted as packed keys G * 2^32 +
// v. False, with nothing called, when the grid cannot answer, hi > 2^32 or the annulus holds
// more than kAnnulusPoints points: then nearest_first does it (a best-first kd walk, whose
// heap traffic made it ~50k instructions a call on the surfaces).
constexpr uint32_t kAnnulusPoints = 128;
template <class Step>
bool annulus_in_order(CandidateQuery& query, uint32_t k, const int64_t* centre, u128 lo, u128 hi, Step& step) {
  if (hi > (u128(1) << 32)) return false;
  uint64_t keys[kAnnulusPoints];
  uint32_t count = 0;
  bool overflow = false;
  auto collect = [&](u128 g, uint32_t v) {
    if (g < lo) return;
    if (count == kAnnulusPoints) overflow = true;
    else keys[count++] = uint64_t(g) << 32 | v;
  };
  if (!query.ball_in_grid(centre, int64_t(k), hi, collect) || overflow) return false;
  std::sort(keys, keys + count);
  for (uint32_t i = 0; i < count; ++i)
    if (!step(u128(keys[i] >> 32), uint32_t(keys[i]))) break;
  return true;
}

// The Delaunay prior: the Delaunay apex of face, the valid vertex beyond the face (same_side 0, not
// degenerate) of smallest circumsphere key, searched in the ball G < 8 N(tau) (where every
// reconstructable corpus mesh has it) and put first in the near list. The near list already
// holds the candidates with (G, v) below its last; the search goes on from there in (G, v)
// order, and stops at the reach of the best so far (no better vertex lies farther: see
// delaunay_reach()) or after kDelaunayVisits vertices (a bound on the work per face that hostile
// streams cannot lift). Exact: keys compare exactly; the reach only ends the search early
// where no better key can lie.
// near: the list (skipped); first: its best entry, or null; key_of(v, key) and radius2(key)
// (the cell's squared circumradius in binary64) for the key type. Returns whether the face has
// a Delaunay apex; best_key is it, improved whether the search found it beyond the list.
template <class Key, class KeyOf, class Radius2>
bool find_delaunay_apex(Front& front, uint32_t face, const int64_t* centre, u128 from, const Key* first,
                        const std::vector<uint32_t>& near, KeyOf&& key_of, Radius2&& radius2, Key& best_key,
                        bool& improved) {
  const uint32_t k = front.k();
  const u128 cap = front.norm(face) * 8;
  const double spread = face_spread(front, face, centre);
  bool found = first && !first->same_side && !first->degenerate;
  Key key;
  u128 bound = cap;
  if (found) best_key = *first, bound = delaunay_reach(k, radius2(best_key), spread, cap);
  uint32_t visits = 0;
  improved = false;
  auto step = [&](u128 g, uint32_t v) {
    if (g >= bound) return false;
    if (visits++ == kDelaunayVisits) return false;  // the cap (its own line: the coverage check's branches.txt)
    if (std::find(near.begin(), near.end(), v) != near.end() || front.excluded(face, v)) return true;
    key_of(v, key);
    if (key.same_side || key.degenerate || (found && !less_key(key, best_key))) return true;
    best_key = key;
    found = improved = true;
    bound = delaunay_reach(k, radius2(best_key), spread, cap);
    return true;
  };
  if (from < bound && !annulus_in_order(front.query(), k, centre, from, bound, step))
    front.query().nearest_first(centre, int64_t(k), from, cap, step);
  return found;
}

}  // namespace connectivity
}  // namespace gencode
