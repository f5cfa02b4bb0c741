// Geomview OFF: [ST][C][N][4][n]OFF headers, polygons; colours and normals are skipped.
#include "formats.h"

#include <string>

#include "chunked_writer.h"
#include "reader.h"
#include "write_helpers.h"

namespace gencode::io {

bool read_off(std::string_view data, Reader& r, Mesh& m) {
  Cursor c(data);
  if (!c.next_token()) return r.fail(1, "empty file");
  uint32_t dimension = 3;
  Cursor peek_keyword = c;
  std::string_view keyword = peek_keyword.word();
  bool has_keyword = keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF";
  // Some writers leave the keyword out and start with the counts.
  if (!has_keyword && !(keyword[0] >= '0' && keyword[0] <= '9'))
    return r.fail(c.line, "not an OFF file: '" + std::string(keyword) + "'");
  if (has_keyword) {
    c = peek_keyword;
    // Geomview's [ST][C][N][4][n]OFF: only 4 and n change what is stored per vertex.
    std::string_view prefix = keyword.substr(0, keyword.size() - 3);
    if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
    if (!prefix.empty() && prefix[0] == 'C') prefix.remove_prefix(1);
    if (!prefix.empty() && prefix[0] == 'N') prefix.remove_prefix(1);
    bool homogeneous = !prefix.empty() && prefix[0] == '4';
    if (homogeneous) prefix.remove_prefix(1);
    bool any_dimension = !prefix.empty() && prefix[0] == 'n';
    if (any_dimension) prefix.remove_prefix(1);
    if (!prefix.empty()) return r.fail(c.line, "unknown OFF keyword '" + std::string(keyword) + "'");
    if (!c.at_line_end()) {
      Cursor peek = c;
      if (peek.word() == "BINARY") return r.fail(c.line, "binary OFF is not supported");
    }
    if (any_dimension) {
      int64_t d;
      Parse s = next_int(c, d);
      if (s != Parse::ok) return parse_failure(r, c, s, "dimension");
      if (d < 1 || d > int64_t(kMaxDimension))
        return r.fail(c.line, "dimension " + std::to_string(d) + " is not in 1.." + std::to_string(kMaxDimension));
      dimension = uint32_t(d);
    }
    if (homogeneous) ++dimension;
    if (dimension > kMaxDimension)
      return r.fail(c.line,
                    "dimension " + std::to_string(dimension) + " is more than " + std::to_string(kMaxDimension));
  }
  int64_t value;
  uint64_t vertex_count, face_count;
  if (!parse_count(r, c, next_int(c, value), value, "vertex count", vertex_count)) return false;
  if (!parse_count(r, c, next_int(c, value), value, "face count", face_count)) return false;
  if (!c.at_line_end()) {  // the edge count is optional and unused
    Parse s = parse_int(c, value);
    if (s != Parse::ok) return parse_failure(r, c, s, "edge count");
  }
  c.next_line();
  if (!check_room(r, c, vertex_count, dimension, "vertices") || !check_room(r, c, face_count, 4, "faces")) return false;
  m.dimension = dimension;
  m.positions.reserve(vertex_count * dimension);
  for (uint64_t i = 0; i < vertex_count; ++i, c.next_line()) {
    if (!c.next_record())
      return r.fail(c.line,
                    "file ends after " + std::to_string(i) + " of " + std::to_string(vertex_count) + " vertices");
    for (uint32_t k = 0; k < dimension; ++k) {
      double x;
      Parse s = parse_double(c, x);
      if (s != Parse::ok) return parse_failure(r, c, s, "vertex coordinate");
      m.positions.push_back(x);
    }
  }
  if (face_count) {
    m.polygon_offsets.reserve(face_count + 1);
    m.polygon_vertices.reserve(face_count * 3);
  }
  for (uint64_t i = 0; i < face_count; ++i, c.next_line()) {
    if (!c.next_record())
      return r.fail(c.line, "file ends after " + std::to_string(i) + " of " + std::to_string(face_count) + " faces");
    uint64_t n;
    if (!parse_count(r, c, parse_int(c, value), value, "face size", n)) return false;
    if (n < 3) return r.fail(c.line, "face has " + std::to_string(n) + " vertices; at least 3 are needed");
    for (uint64_t k = 0; k < n; ++k) {
      Parse s = parse_int(c, value);
      if (s != Parse::ok) return parse_failure(r, c, s, "vertex index");
      if (value < 0 || uint64_t(value) >= vertex_count)
        return r.fail(c.line, "vertex index " + std::to_string(value) + " is out of range: the file has " +
                                  std::to_string(vertex_count) + " vertices");
      m.polygon_vertices.push_back(uint32_t(value));
    }
    // Anything after the indices is a face colour.
    if (!push_polygon_end(r, c.line, m)) return false;
  }
  return true;
}

bool write_off(const Mesh& m, ChunkedWriter& o, std::string& why) {
  if (!m.edges.empty() || !simplices_are(m, {3})) return refuse(why, "OFF holds faces only");
  std::string& out = o.text;
  if (m.dimension == 3) {
    out += "OFF\n";
  } else {
    out += "nOFF\n";
    put(out, uint64_t(m.dimension));
    out += '\n';
  }
  put(out, uint64_t(m.vertex_count()));
  out += ' ';
  put(out, uint64_t(face_count(m)));
  out += " 0\n";
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    put_vertex(out, m, i);
    out += '\n';
    o.spill();
  }
  for_each_face(m, [&](const uint32_t* v, size_t n) {
    put(out, uint64_t(n));
    for (size_t k = 0; k < n; ++k) {
      out += ' ';
      put(out, uint64_t(v[k]));
    }
    out += '\n';
    o.spill();
  });
  return true;
}

}  // namespace gencode::io
