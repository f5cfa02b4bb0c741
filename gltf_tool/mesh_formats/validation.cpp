// The structural checks every writer applies first (and the fuzzer applies to every mesh a
// reader gives): indices in range, finite coordinates, consistent offsets.
#include <cmath>
#include <new>
#include <string>

#include "mesh_io.h"
#include "reader.h"

namespace gencode::io {
namespace {

bool validate_impl(const Mesh& m, std::string& error) {
  if (m.dimension < 1 || m.dimension > kMaxDimension)
    return refuse(error, "dimension " + std::to_string(m.dimension) + " is not in 1.." + std::to_string(kMaxDimension));
  if (m.positions.size() % m.dimension)
    return refuse(error, std::to_string(m.positions.size()) + " coordinates are not a multiple of the dimension");
  size_t n = m.vertex_count();
  if (n > kMaxCount) return refuse(error, "too many vertices");
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (!std::isfinite(m.positions[i]))
      return refuse(error, "vertex " + std::to_string(i / m.dimension) + " has a coordinate that is not finite");
  auto index_error = [&](const char* what, size_t i, uint32_t v) {
    error = std::string(what) + " " + std::to_string(i) + " refers to vertex " + std::to_string(v) + " of " +
            std::to_string(n);
    return false;
  };
  if (m.polygon_offsets.empty()) {
    if (!m.polygon_vertices.empty()) return refuse(error, "polygon vertices without polygon offsets");
  } else {
    if (m.polygon_offsets[0] != 0) return refuse(error, "polygon offsets do not start at 0");
    if (m.polygon_offsets.back() != m.polygon_vertices.size())
      return refuse(error, "the last polygon offset is not the number of polygon vertices");
    for (size_t i = 0; i + 1 < m.polygon_offsets.size(); ++i) {
      if (m.polygon_offsets[i + 1] < m.polygon_offsets[i] || m.polygon_offsets[i + 1] - m.polygon_offsets[i] < 3)
        return refuse(error, "polygon " + std::to_string(i) + " has fewer than 3 vertices");
      for (uint32_t k = m.polygon_offsets[i]; k < m.polygon_offsets[i + 1]; ++k)
        if (m.polygon_vertices[k] >= n) return index_error("polygon", i, m.polygon_vertices[k]);
    }
  }
  if (m.edges.size() % 2) return refuse(error, "odd number of edge indices");
  for (size_t i = 0; i < m.edges.size(); ++i)
    if (m.edges[i] >= n) return index_error("edge", i / 2, m.edges[i]);
  if (!m.simplices.empty()) {
    if (m.simplex_size < 1 || m.simplex_size > kMaxSimplexSize)
      return refuse(
          error, "simplex size " + std::to_string(m.simplex_size) + " is not in 1.." + std::to_string(kMaxSimplexSize));
    if (m.simplices.size() % m.simplex_size)
      return refuse(error, "simplex indices are not a multiple of the simplex size");
    for (size_t i = 0; i < m.simplices.size(); ++i)
      if (m.simplices[i] >= n) return index_error("simplex", i / m.simplex_size, m.simplices[i]);
  }
  return true;
}

}  // namespace

bool validate_mesh(const Mesh& m, std::string& error) {
  try {
    return validate_impl(m, error);
  } catch (const std::bad_alloc&) {
    error = "out of memory";
  }
  return false;
}

}  // namespace gencode::io
