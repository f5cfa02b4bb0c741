// Position quantisation with Draco's meaning of "bits" (-qp N), so sizes compare at equal
// precision: origin = bounding-box minimum, step = largest side / (2^N - 1), both moved to the
// nearest binary32 values when that costs no precision (grid_of_box).
#include <algorithm>
#include <cmath>
#include <string>

#include "binary32.h"
#include "dequantize.h"
#include "gencode.h"
#include "message.h"

namespace gencode {

Quantization grid_of_box(const double* lo, const double* hi, uint32_t dimension, uint32_t bits, bool binary32) {
  Quantization grid;
  grid.dimension = dimension;
  grid.bits = bits;
  grid.origin.assign(lo, lo + dimension);
  grid.extent.assign(dimension, 0);
  double side = 0.0;
  for (uint32_t a = 0; a < dimension; ++a) side = std::max(side, hi[a] - lo[a]);
  const double max_q = double((uint64_t(1) << bits) - 1);
  // A single point (or all coincident): any positive step reproduces it exactly.
  grid.step = side > 0.0 ? side / max_q : 1.0;
  if (!(grid.step > 0.0) || !std::isfinite(grid.step)) grid.step = 1.0;
  if (!binary32) return grid;
  // Moving the origin down by d widens the span by d; rounding the step up widens it by at most
  // 2^-23. Both are kept only while the step grows by at most 2^-16: a box far from the origin
  // compared to its size would otherwise lose precision, and keeps its binary64 grid.
  std::vector<double> origin(dimension);
  double span = 0.0;
  for (uint32_t a = 0; a < dimension; ++a) {
    origin[a] = binary32_at_or_below(lo[a]);
    if (std::isnan(origin[a])) return grid;
    span = std::max(span, hi[a] - origin[a]);
  }
  double step = 1.0;
  if (side > 0.0) {
    step = binary32_at_or_above(span / max_q);
    if (!(step > 0.0) || !(step <= grid.step + grid.step * 0x1p-16)) return grid;
  } else {
    for (uint32_t a = 0; a < dimension; ++a)
      if (origin[a] != lo[a]) return grid;  // a lone point stays exact
    if (grid.step != 1.0) return grid;
  }
  grid.origin = std::move(origin);
  grid.step = step;
  return grid;
}

Status quantize(const double* coords, size_t vertex_count, uint32_t dimension, uint32_t bits, Quantization& grid,
                std::vector<uint32_t>& grid_coords, bool binary32) {
  if (dimension < 1 || dimension > kMaxDimension)
    return failure({"ambient dimension ", dimension, " is outside 1..", kMaxDimension});
  if (bits < kMinBits || bits > kMaxBits)
    return failure({"quantisation bits ", bits, " is outside ", kMinBits, "..", kMaxBits});
  if (vertex_count > 0xFFFFFFFFull) return failure("more than 2^32 - 1 vertices");

  std::vector<double> lo(dimension, 0.0), hi(dimension, 0.0);
  for (size_t i = 0; i < vertex_count; ++i) {
    for (uint32_t a = 0; a < dimension; ++a) {
      const double x = coords[i * dimension + a];
      if (!std::isfinite(x))
        return failure(
            {"vertex ", i, " has ", (std::isnan(x) ? "a NaN" : "an infinite"), " coordinate (axis ", a, ")"});
      if (i == 0 || x < lo[a]) lo[a] = x;
      if (i == 0 || x > hi[a]) hi[a] = x;
    }
  }
  for (uint32_t a = 0; a < dimension; ++a)
    if (!std::isfinite(hi[a] - lo[a])) return failure({"the bounding box is too large for float64 (axis ", a, ")"});
  grid = grid_of_box(lo.data(), hi.data(), dimension, bits, binary32);
  const uint32_t max_q = uint32_t((uint64_t(1) << bits) - 1);
  const double step = grid.step;
  grid.extent.assign(dimension, 0);
  grid_coords.resize(vertex_count * dimension);
  for (size_t i = 0; i < vertex_count; ++i) {
    for (uint32_t a = 0; a < dimension; ++a) {
      const double t = (coords[i * dimension + a] - grid.origin[a]) / step;
      double r = std::floor(t + 0.5);
      if (r < 0) r = 0;
      if (r > double(max_q)) r = double(max_q);
      const uint32_t q = uint32_t(r);
      grid_coords[i * dimension + a] = q;
      if (q > grid.extent[a]) grid.extent[a] = q;
    }
  }
  return Status::success();
}

Status quantize_on_grid(const double* coords, size_t vertex_count, Quantization& grid,
                        std::vector<uint32_t>& grid_coords) {
  const uint32_t dimension = grid.dimension;
  if (dimension < 1 || dimension > kMaxDimension || grid.origin.size() != dimension)
    return failure({"the grid needs a dimension in 1..", kMaxDimension, " and one origin coordinate per axis"});
  if (grid.bits < kMinBits || grid.bits > kMaxBits)
    return failure({"quantisation bits ", grid.bits, " is outside ", kMinBits, "..", kMaxBits});
  if (!(grid.step > 0.0) || !std::isfinite(grid.step)) return failure("the grid step must be positive and finite");
  for (double o : grid.origin)
    if (!std::isfinite(o)) return failure("the grid origin must be finite");
  if (vertex_count > 0xFFFFFFFFull) return failure("more than 2^32 - 1 vertices");
  const double max_q = double((uint64_t(1) << grid.bits) - 1);
  grid.extent.assign(dimension, 0);
  grid_coords.resize(vertex_count * dimension);
  for (size_t i = 0; i < vertex_count; ++i) {
    for (uint32_t a = 0; a < dimension; ++a) {
      const double x = coords[i * dimension + a];
      if (!std::isfinite(x))
        return failure(
            {"vertex ", i, " has ", (std::isnan(x) ? "a NaN" : "an infinite"), " coordinate (axis ", a, ")"});
      const double r = std::floor((x - grid.origin[a]) / grid.step + 0.5);
      if (!(r >= 0.0) || !(r <= max_q)) return failure({"vertex ", i, " lies outside the given grid (axis ", a, ")"});
      const uint32_t q = uint32_t(r);
      grid_coords[i * dimension + a] = q;
      if (q > grid.extent[a]) grid.extent[a] = q;
    }
  }
  return Status::success();
}

double dequantize(const Quantization& grid, uint32_t axis, uint32_t q) {
  return dequantize_value(grid.origin[axis], grid.step, q);
}

}  // namespace gencode
