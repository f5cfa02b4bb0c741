// Polygons as triangles (fans), and the one pure simplicial complex the codec takes from a
// mesh file that may hold several kinds of cell.
#include <algorithm>
#include <new>
#include <string>
#include <vector>

#include "mesh_io.h"
#include "reader.h"

namespace gencode::io {
namespace {

size_t fan_triangulate(Mesh& m, size_t split) {
  size_t triangles = 0;
  for (size_t i = 0; i < m.polygon_count(); ++i)
    triangles += std::max<size_t>(m.polygon_offsets[i + 1] - m.polygon_offsets[i], 2) - 2;
  if (triangles * 3 > kMaxCount) return 0;  // offsets would overflow
  std::vector<uint32_t> offsets, vertices;
  offsets.reserve(triangles + 1);
  vertices.reserve(triangles * 3);
  offsets.push_back(0);
  for (size_t i = 0; i < m.polygon_count(); ++i) {
    const uint32_t* v = m.polygon_vertices.data() + m.polygon_offsets[i];
    uint32_t n = m.polygon_offsets[i + 1] - m.polygon_offsets[i];
    for (uint32_t k = 1; k + 1 < n; ++k) {
      vertices.insert(vertices.end(), {v[0], v[k], v[k + 1]});
      offsets.push_back(uint32_t(vertices.size()));
    }
  }
  m.polygon_offsets = std::move(offsets);
  m.polygon_vertices = std::move(vertices);
  return split;
}

}  // namespace

size_t triangulate_polygons(Mesh& m) {
  // Inconsistent offsets would make the fan walk out of bounds: such a mesh is left alone.
  if (m.polygon_offsets.empty() || m.polygon_offsets[0] != 0 || m.polygon_offsets.back() != m.polygon_vertices.size())
    return 0;
  size_t split = 0;
  for (size_t i = 0; i < m.polygon_count(); ++i) {
    if (m.polygon_offsets[i + 1] < m.polygon_offsets[i]) return 0;
    split += m.polygon_offsets[i + 1] - m.polygon_offsets[i] > 3;
  }
  if (!split) return 0;
  try {
    return fan_triangulate(m, split);
  } catch (const std::bad_alloc&) {
    return 0;  // the mesh is untouched: the new arrays replace the old ones only at the end
  }
}

void simplicial_cells(const Mesh& mesh, uint32_t& cell_size, std::vector<uint32_t>& cells,
                      std::vector<std::string>& notes) {
  cells.clear();
  cell_size = 0;
  const size_t edge_count = mesh.edges.size() / 2;
  if (mesh.simplex_size > 0 && !mesh.simplices.empty()) {
    cell_size = mesh.simplex_size;
    cells = mesh.simplices;
    if (mesh.polygon_count() > 0)
      notes.push_back(std::to_string(mesh.polygon_count()) + " polygons dropped beside the simplices");
  } else if (mesh.polygon_count() > 0) {
    Mesh tri = mesh;
    const size_t split = triangulate_polygons(tri);
    if (split > 0) notes.push_back(std::to_string(split) + " polygons with more than 3 vertices triangulated (fans)");
    cell_size = 3;
    cells = tri.polygon_vertices;
  } else if (edge_count > 0) {
    cell_size = 2;
    cells = mesh.edges;
    return;
  }
  if (cell_size > 0 && edge_count > 0)
    notes.push_back(std::to_string(edge_count) + " edges dropped beside the higher-dimensional cells");
}

}  // namespace gencode::io
