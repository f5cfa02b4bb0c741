// Medit .mesh (ASCII): Vertices, Edges, Triangles, Quadrilaterals, Tetrahedra sections.
#include "formats.h"

#include <string>
#include <vector>

#include "chunked_writer.h"
#include "reader.h"
#include "write_helpers.h"

namespace gencode::io {

bool read_medit(std::string_view data, Reader& r, Mesh& m) {
  Cursor c(data);
  uint32_t dimension = 0;
  bool have_vertices = false, ended = false;
  uint64_t vertex_count = 0;
  std::vector<uint32_t> cells[5];  // by size: [2] edges, [3] triangles, [4] tetrahedra
  struct Section {
    const char* keyword;
    uint32_t size;
    bool quad;
  };
  const Section sections[] = {
      {"Edges", 2, false}, {"Triangles", 3, false}, {"Quadrilaterals", 4, true}, {"Tetrahedra", 4, false}};
  int64_t value;
  while (!ended && c.next_token()) {
    size_t line = c.line;
    std::string_view keyword = c.word();
    const Section* section = nullptr;
    for (const Section& s : sections)
      if (iequals(keyword, s.keyword)) section = &s;
    if (iequals(keyword, "MeshVersionFormatted")) {
      Parse s = next_int(c, value);
      if (s != Parse::ok) return parse_failure(r, c, s, "version");
    } else if (iequals(keyword, "Dimension")) {
      Parse s = next_int(c, value);
      if (s != Parse::ok) return parse_failure(r, c, s, "dimension");
      if (value != 2 && value != 3) return r.fail(c.line, "dimension " + std::to_string(value) + " is not 2 or 3");
      if (have_vertices && uint32_t(value) != dimension) return r.fail(line, "Dimension after Vertices");
      dimension = uint32_t(value);
    } else if (iequals(keyword, "Vertices")) {
      if (!dimension) return r.fail(line, "Vertices before Dimension");
      if (have_vertices) return r.fail(line, "second Vertices section");
      if (!parse_count(r, c, next_int(c, value), value, "vertex count", vertex_count)) return false;
      if (!check_room(r, c, vertex_count, dimension + 1, "vertices")) return false;
      m.positions.reserve(vertex_count * dimension);
      for (uint64_t i = 0; i < vertex_count; ++i) {
        for (uint32_t k = 0; k < dimension; ++k) {
          double x;
          Parse s = next_double(c, x);
          if (s != Parse::ok) return parse_failure(r, c, s, "coordinate of vertex " + std::to_string(i + 1));
          m.positions.push_back(x);
        }
        Parse s = next_int(c, value);  // the reference (colour / region) is not kept
        if (s != Parse::ok) return parse_failure(r, c, s, "reference of vertex " + std::to_string(i + 1));
      }
      have_vertices = true;
    } else if (section) {
      // Checking indices as they come needs the vertex count; Medit writers put Vertices first.
      if (!have_vertices) return r.fail(line, std::string(section->keyword) + " before Vertices");
      uint64_t count;
      if (!parse_count(r, c, next_int(c, value), value, std::string(section->keyword) + " count", count)) return false;
      if (!check_room(r, c, count, section->size + 1, section->keyword)) return false;
      std::vector<uint32_t>& out = section->quad ? m.polygon_vertices : cells[section->size];
      out.reserve(out.size() + count * section->size);
      for (uint64_t i = 0; i < count; ++i) {
        for (uint32_t k = 0; k < section->size; ++k) {
          Parse s = next_int(c, value);
          if (s != Parse::ok) return parse_failure(r, c, s, "vertex index");
          if (value < 1 || uint64_t(value) > vertex_count)
            return r.fail(c.line, "vertex index " + std::to_string(value) + " is out of range 1.." +
                                      std::to_string(vertex_count));
          out.push_back(uint32_t(value - 1));
        }
        if (section->quad && !push_polygon_end(r, c.line, m)) return false;
        Parse s = next_int(c, value);
        if (s != Parse::ok) return parse_failure(r, c, s, "reference");
      }
    } else if (iequals(keyword, "End")) {
      ended = true;
    } else {
      // Every Medit value is a number, so an unknown section ends at the next word.
      if (!(keyword.size() &&
            ((keyword[0] >= '0' && keyword[0] <= '9') || keyword[0] == '-' || keyword[0] == '+' || keyword[0] == '.')))
        r.warn_ignored(line, keyword, "section");
      else return r.fail(line, "number '" + std::string(keyword) + "' outside any section");
      while (c.next_token()) {
        char ch = *c.p;
        if (!((ch >= '0' && ch <= '9') || ch == '-' || ch == '+' || ch == '.')) break;
        c.word();
      }
    }
  }
  if (!dimension) return r.fail("no Dimension");
  if (!ended) r.warn("no End keyword");
  m.dimension = dimension;
  const char* names[5] = {"", "", "edges", "triangles", "tetrahedra"};
  for (uint32_t size = 4; size >= 2; --size) {
    if (cells[size].empty()) continue;
    if (m.simplex_size == 0) {
      m.simplex_size = size;
      m.simplices = std::move(cells[size]);
    } else {
      r.warn("ignored " + std::to_string(cells[size].size() / size) + " " + names[size] + " (kept the " +
             std::to_string(m.simplex_count()) + " " + names[m.simplex_size] + ")");
    }
  }
  return true;
}

bool write_medit(const Mesh& m, ChunkedWriter& o, std::string& why) {
  if (m.dimension != 3) return refuse(why, "Medit output is 3-D only");
  if (!simplices_are(m, {2, 3, 4}))
    return refuse(why, "Medit cannot hold simplices of size " + std::to_string(m.simplex_size));
  std::vector<uint32_t> by_size[5];  // [2] Edges, [3] Triangles, [4] Quadrilaterals
  by_size[2] = m.edges;
  for (size_t i = 0; i < m.polygon_count(); ++i) {
    uint32_t n = m.polygon_offsets[i + 1] - m.polygon_offsets[i];
    if (n != 3 && n != 4)
      return refuse(why, "Medit holds triangles and quadrilaterals only; polygon " + std::to_string(i) + " has " +
                             std::to_string(n) + " vertices");
    by_size[n].insert(by_size[n].end(), m.polygon_vertices.begin() + m.polygon_offsets[i],
                      m.polygon_vertices.begin() + m.polygon_offsets[i + 1]);
  }
  // Simplices go before polygon triangles so that a triangle mesh keeps its order.
  if (m.simplex_size == 2 || m.simplex_size == 3)
    by_size[m.simplex_size].insert(by_size[m.simplex_size].begin(), m.simplices.begin(), m.simplices.end());
  std::string& out = o.text;
  out += "MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n";
  put(out, uint64_t(m.vertex_count()));
  out += '\n';
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    put_vertex(out, m, i);
    out += " 0\n";
    o.spill();
  }
  auto section = [&](const char* keyword, const std::vector<uint32_t>& cells, uint32_t size) {
    if (cells.empty()) return;
    out += '\n';
    out += keyword;
    out += '\n';
    put(out, uint64_t(cells.size() / size));
    out += '\n';
    for (size_t i = 0; i < cells.size(); i += size) {
      for (uint32_t k = 0; k < size; ++k) {
        put(out, uint64_t(cells[i + k]) + 1);
        out += ' ';
      }
      out += "0\n";
      o.spill();
    }
  };
  section("Edges", by_size[2], 2);
  section("Triangles", by_size[3], 3);
  section("Quadrilaterals", by_size[4], 4);
  if (m.simplex_size == 4) section("Tetrahedra", m.simplices, 4);
  out += "\nEnd\n";
  return true;
}

}  // namespace gencode::io
