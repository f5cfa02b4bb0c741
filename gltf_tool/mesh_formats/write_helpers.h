// What the writers share: numbers as the shortest text that parses back to the same value, and
// the faces in the order OBJ, OFF and PLY write them.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>

#include "mesh_io.h"

namespace gencode::io {

inline void put(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that parses back exactly
  out.append(buf, r.ptr);
}

inline void put(std::string& out, uint64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

inline void put_vertex(std::string& out, const Mesh& m, size_t i) {
  for (uint32_t k = 0; k < m.dimension; ++k) {
    if (k) out += ' ';
    put(out, m.positions[i * m.dimension + k]);
  }
}

// Faces for OBJ/OFF/PLY: the polygons, then triangles held as simplices.
template <typename F>
void for_each_face(const Mesh& m, F&& f) {
  for (size_t i = 0; i < m.polygon_count(); ++i)
    f(&m.polygon_vertices[m.polygon_offsets[i]], size_t(m.polygon_offsets[i + 1] - m.polygon_offsets[i]));
  if (m.simplex_size == 3)
    for (size_t i = 0; i < m.simplex_count(); ++i) f(&m.simplices[i * 3], size_t(3));
}

inline size_t face_count(const Mesh& m) { return m.polygon_count() + (m.simplex_size == 3 ? m.simplex_count() : 0); }

inline bool simplices_are(const Mesh& m, std::initializer_list<uint32_t> sizes) {
  if (m.simplices.empty()) return true;
  return std::find(sizes.begin(), sizes.end(), m.simplex_size) != sizes.end();
}

}  // namespace gencode::io
