// Position quantisation with Draco's meaning of "bits" (-qp N), so sizes compare at equal
// precision: origin = bounding-box minimum, step = largest side / (2^N - 1).
#include <cmath>
#include <string>

#include "dequantize.h"
#include "gencode.h"

namespace gencode {

Status quantize(const double* coords, size_t vertex_count, uint32_t dimension, uint32_t bits, Quantization& grid,
                std::vector<uint32_t>& grid_coords) {
  if (dimension < 1 || dimension > kMaxDimension)
    return Status::failure("ambient dimension " + std::to_string(dimension) + " is outside 1.." +
                           std::to_string(kMaxDimension));
  if (bits < kMinBits || bits > kMaxBits)
    return Status::failure("quantisation bits " + std::to_string(bits) + " is outside " + std::to_string(kMinBits) +
                           ".." + std::to_string(kMaxBits));
  if (vertex_count > 0xFFFFFFFFull) return Status::failure("more than 2^32 - 1 vertices");

  std::vector<double> lo(dimension, 0.0), hi(dimension, 0.0);
  for (size_t i = 0; i < vertex_count; ++i) {
    for (uint32_t a = 0; a < dimension; ++a) {
      const double x = coords[i * dimension + a];
      if (!std::isfinite(x))
        return Status::failure("vertex " + std::to_string(i) + " has a " + (std::isnan(x) ? "NaN" : "infinite") +
                               " coordinate (axis " + std::to_string(a) + ")");
      if (i == 0 || x < lo[a]) lo[a] = x;
      if (i == 0 || x > hi[a]) hi[a] = x;
    }
  }
  double side = 0.0;
  for (uint32_t a = 0; a < dimension; ++a) {
    const double s = hi[a] - lo[a];
    if (!std::isfinite(s))
      return Status::failure("the bounding box is too large for float64 (axis " + std::to_string(a) + ")");
    if (s > side) side = s;
  }
  const uint32_t max_q = uint32_t((uint64_t(1) << bits) - 1);
  // A single point (or all coincident): any positive step reproduces it exactly.
  double step = side > 0.0 ? side / double(max_q) : 1.0;
  if (!(step > 0.0) || !std::isfinite(step)) step = 1.0;

  grid.dimension = dimension;
  grid.bits = bits;
  grid.origin = lo;
  grid.step = step;
  grid.extent.assign(dimension, 0);
  grid_coords.resize(vertex_count * dimension);
  for (size_t i = 0; i < vertex_count; ++i) {
    for (uint32_t a = 0; a < dimension; ++a) {
      const double t = (coords[i * dimension + a] - lo[a]) / step;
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
    return Status::failure("the grid needs a dimension in 1.." + std::to_string(kMaxDimension) +
                           " and one origin coordinate per axis");
  if (grid.bits < kMinBits || grid.bits > kMaxBits)
    return Status::failure("quantisation bits " + std::to_string(grid.bits) + " is outside " +
                           std::to_string(kMinBits) + ".." + std::to_string(kMaxBits));
  if (!(grid.step > 0.0) || !std::isfinite(grid.step))
    return Status::failure("the grid step must be positive and finite");
  for (double o : grid.origin)
    if (!std::isfinite(o)) return Status::failure("the grid origin must be finite");
  if (vertex_count > 0xFFFFFFFFull) return Status::failure("more than 2^32 - 1 vertices");
  const double max_q = double((uint64_t(1) << grid.bits) - 1);
  grid.extent.assign(dimension, 0);
  grid_coords.resize(vertex_count * dimension);
  for (size_t i = 0; i < vertex_count; ++i) {
    for (uint32_t a = 0; a < dimension; ++a) {
      const double x = coords[i * dimension + a];
      if (!std::isfinite(x))
        return Status::failure("vertex " + std::to_string(i) + " has a " + (std::isnan(x) ? "NaN" : "infinite") +
                               " coordinate (axis " + std::to_string(a) + ")");
      const double r = std::floor((x - grid.origin[a]) / grid.step + 0.5);
      if (!(r >= 0.0) || !(r <= max_q))
        return Status::failure("vertex " + std::to_string(i) + " lies outside the given grid (axis " +
                               std::to_string(a) + ")");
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
