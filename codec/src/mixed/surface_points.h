// SurfacePoints: the mixed method's leftover points that lie on the decoded surface (format
// 0.9). A scan cleaned or decimated keeps the vertices its removed triangles used: points on the
// surface that no cell references (stanford-bunny has 1,113, one per 31 used vertices). The
// kd-tree coder places each such point in its 3-D cell, about 25 bits each there; here a point
// names a front triangle instead, by the gap from the previous point's triangle (the points are
// an unordered set, coded sorted by triangle: about log2(T / S) + 1.4 bits for S points among T
// triangles, not log2 T), then its coordinates on the two grid axes across the triangle's
// normal, predicted inside the triangle's projection, then the third from the triangle's plane:
// about 20 bits on stanford-bunny (codec/notes/mixed-method.md, "Surface points"). Points with
// no triangle near them stay with the kd-tree coder.
// Specified in extension_spec/bitstream.md, "Mixed section", "Surface points".
#pragma once

#include <cstdint>
#include <vector>

#include <utility>

#include "gencode.h"
#include "mixed/surface_front.h"
#include "range_coder.h"

namespace gencode::mixed {

// Codes the surface points, in order: (triangle, index into `rest`), `rest` holding 3 grid
// coordinates a point. (The encoder's side of the template in surface_points.cpp.)
void encode_surface_points(RangeEncoder& enc, const SurfaceFront& front, const uint32_t* extent,
                           const std::vector<std::pair<uint32_t, uint32_t>>& surface,
                           const std::vector<uint32_t>& rest);

// Decodes `count` surface points after the front pass into out (3 grid coordinates each).
Status decode_surface_points(RangeDecoder& dec, const SurfaceFront& front, const uint32_t* extent, size_t count,
                             uint32_t* out);

// Encoder: for each of `count` points (grid coordinates, 3 each), the front triangle it is
// cheapest to code from, or kNoIndex when no triangle has a vertex in the search cells around it
// (side 2^search_shift, about the mean edge) or when the best one's residuals would take more
// than max_bits.
std::vector<uint32_t> choose_surface_triangles(const SurfaceFront& front, uint32_t search_shift, const uint32_t* points,
                                               size_t count, uint32_t max_bits);

}  // namespace gencode::mixed
