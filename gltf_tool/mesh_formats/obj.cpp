// Wavefront OBJ: `v`, `f` and `l` statements; texture and normal references are skipped.
#include "formats.h"

#include <charconv>
#include <string>
#include <vector>

#include "chunked_writer.h"
#include "reader.h"
#include "write_helpers.h"

namespace gencode::io {

bool read_obj(std::string_view data, Reader& r, Mesh& m) {
  Cursor c(data);
  m.dimension = 3;
  // Positive indices may point forward (some writers emit faces first); the largest such index
  // is checked once all vertices are known.
  uint64_t forward_max = 0;
  size_t forward_line = 0;

  // Parses one `f`/`l` vertex reference (`i`, `i/t`, `i//n`, `i/t/n`) into a 0-based index.
  auto parse_ref = [&](uint32_t& index) -> bool {
    int64_t value;
    auto res = std::from_chars(skip_plus(c.p, c.end), c.end, value);
    const char* q = res.ptr;
    if (res.ec != std::errc() || (q != c.end && *q != '/' && !is_separator(*q)))
      return r.fail(c.line, "'" + c.token() + "' is not a valid vertex reference");
    uint64_t count = m.positions.size() / 3;
    uint64_t v;
    if (value > 0) {
      v = uint64_t(value) - 1;
      if (v >= kMaxCount) return r.fail(c.line, "vertex index " + std::to_string(value) + " is too large");
      if (v >= count && v >= forward_max) {
        forward_max = v;
        forward_line = c.line;
      }
    } else if (value < 0) {
      if (uint64_t(-(value + 1)) >= count)  // -(value+1) avoids negating INT64_MIN
        return r.fail(c.line, "relative vertex index " + std::to_string(value) + " points before the first vertex");
      v = count - uint64_t(-(value + 1)) - 1;
    } else {
      return r.fail(c.line, "vertex index 0 (OBJ indices start at 1)");
    }
    while (q < c.end && !is_separator(*q)) ++q;  // texture and normal indices are not kept
    c.p = q;
    index = uint32_t(v);
    return true;
  };

  for (; c.p < c.end; c.next_line()) {
    if (c.at_line_end()) continue;
    const char* keyword_start = c.p;
    std::string_view keyword = c.word();
    if (keyword == "v") {
      for (int i = 0; i < 3; ++i) {
        double x;
        Parse s = parse_double(c, x);
        if (s != Parse::ok) return parse_failure(r, c, s, "vertex coordinate");
        m.positions.push_back(x);
      }
      // A 4th value (w) or vertex colours may follow; neither is kept.
    } else if (keyword == "f") {
      size_t first = m.polygon_vertices.size();
      while (!c.at_line_end()) {
        uint32_t v;
        if (!parse_ref(v)) return false;
        m.polygon_vertices.push_back(v);
      }
      size_t n = m.polygon_vertices.size() - first;
      if (n < 3) return r.fail(c.line, "face has " + std::to_string(n) + " vertices; at least 3 are needed");
      if (!push_polygon_end(r, c.line, m)) return false;
    } else if (keyword == "l") {
      size_t n = 0;
      uint32_t previous = 0;
      while (!c.at_line_end()) {
        uint32_t v;
        if (!parse_ref(v)) return false;
        if (n++ > 0) {
          m.edges.push_back(previous);
          m.edges.push_back(v);
        }
        previous = v;
      }
      if (n < 2) return r.fail(c.line, "line has " + std::to_string(n) + " vertices; at least 2 are needed");
    } else if (keyword == "vn" || keyword == "vt" || keyword == "vp" || keyword == "g" || keyword == "o" ||
               keyword == "s" || keyword == "usemtl" || keyword == "mtllib") {
      // Attributes and grouping: not part of the geometry this tool compresses.
    } else {
      r.warn_ignored(c.line, std::string_view(keyword_start, keyword.size()), "statement");
    }
  }
  uint64_t count = m.positions.size() / 3;
  if (forward_line && forward_max >= count)
    return r.fail(forward_line, "vertex index " + std::to_string(forward_max + 1) + " is out of range: the file has " +
                                    std::to_string(count) + " vertices");
  return true;
}

bool write_obj(const Mesh& m, ChunkedWriter& o, std::string& why) {
  if (m.dimension != 3) return refuse(why, "OBJ holds 3-D positions only");
  if (!simplices_are(m, {2, 3}))
    return refuse(why, "OBJ cannot hold simplices of size " + std::to_string(m.simplex_size));
  std::string& out = o.text;
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    out += "v ";
    put_vertex(out, m, i);
    out += '\n';
    o.spill();
  }
  for_each_face(m, [&](const uint32_t* v, size_t n) {
    out += 'f';
    for (size_t k = 0; k < n; ++k) {
      out += ' ';
      put(out, uint64_t(v[k]) + 1);
    }
    out += '\n';
    o.spill();
  });
  // Consecutive edges sharing an end become one polyline: the reader splits it back into the
  // same pairs in the same order.
  std::vector<uint32_t> pairs = m.edges;
  if (m.simplex_size == 2) pairs.insert(pairs.end(), m.simplices.begin(), m.simplices.end());
  for (size_t i = 0; i < pairs.size(); i += 2) {
    out += "l ";
    put(out, uint64_t(pairs[i]) + 1);
    out += ' ';
    put(out, uint64_t(pairs[i + 1]) + 1);
    while (i + 2 < pairs.size() && pairs[i + 2] == pairs[i + 1]) {
      i += 2;
      out += ' ';
      put(out, uint64_t(pairs[i + 1]) + 1);
    }
    out += '\n';
    o.spill();
  }
  return true;
}

}  // namespace gencode::io
