// TetGen .node (points of any dimension) and .ele (cells of one size), read and written as a pair.
#include "formats.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "chunked_writer.h"
#include "files.h"
#include "reader.h"
#include "write_helpers.h"

namespace gencode::io {

// `base` receives the first point id (0 or 1), which the .ele indices are relative to.
bool read_node(std::string_view data, Reader& r, Mesh& m, int64_t& base) {
  Cursor c(data);
  if (!c.next_record()) return r.fail(c.line, "empty file (expected '<points> <dimension> <attributes> <markers>')");
  int64_t value;
  uint64_t count;
  if (!parse_count(r, c, parse_int(c, value), value, "point count", count)) return false;
  Parse s = parse_int(c, value);
  if (s != Parse::ok) return parse_failure(r, c, s, "dimension");
  if (value < 1 || value > int64_t(kMaxDimension))
    return r.fail(c.line, "dimension " + std::to_string(value) + " is not in 1.." + std::to_string(kMaxDimension));
  uint32_t dimension = uint32_t(value);
  // Attribute and marker counts are optional here; their values sit at the end of each point
  // line, which is ignored anyway.
  for (const char* what : {"attribute count", "marker count"}) {
    if (c.at_line_end()) break;
    uint64_t ignored;
    if (!parse_count(r, c, parse_int(c, value), value, what, ignored)) return false;
  }
  c.next_line();
  if (!check_room(r, c, count, 1 + dimension, "points")) return false;
  m.dimension = dimension;
  m.positions.reserve(count * dimension);
  base = 0;
  for (uint64_t i = 0; i < count; ++i, c.next_line()) {
    if (!c.next_record())
      return r.fail(c.line, "file ends after " + std::to_string(i) + " of " + std::to_string(count) + " points");
    s = parse_int(c, value);
    if (s != Parse::ok) return parse_failure(r, c, s, "point id");
    if (i == 0) {
      if (value != 0 && value != 1)
        return r.fail(c.line, "first point id is " + std::to_string(value) + "; expected 0 or 1");
      base = value;
    } else if (uint64_t(value) != uint64_t(base) + i) {
      // Ids are positions in the list for the .ele; a gap would silently shift every index.
      return r.fail(c.line, "point id " + std::to_string(value) + "; expected " + std::to_string(uint64_t(base) + i));
    }
    for (uint32_t k = 0; k < dimension; ++k) {
      double x;
      s = parse_double(c, x);
      if (s != Parse::ok) return parse_failure(r, c, s, "coordinate");
      m.positions.push_back(x);
    }
  }
  return true;
}

bool read_ele(std::string_view data, Reader& r, Mesh& m, int64_t base) {
  Cursor c(data);
  if (!c.next_record()) return r.fail(c.line, "empty file (expected '<cells> <nodes per cell> <attributes>')");
  int64_t value;
  uint64_t count;
  if (!parse_count(r, c, parse_int(c, value), value, "cell count", count)) return false;
  Parse s = parse_int(c, value);
  if (s != Parse::ok) return parse_failure(r, c, s, "nodes per cell");
  if (value < 1 || value > int64_t(kMaxSimplexSize))
    return r.fail(c.line,
                  "nodes per cell " + std::to_string(value) + " is not in 1.." + std::to_string(kMaxSimplexSize));
  uint32_t size = uint32_t(value);
  c.next_line();
  if (!check_room(r, c, count, 1 + size, "cells")) return false;
  uint64_t vertex_count = m.vertex_count();
  m.simplex_size = size;
  m.simplices.reserve(count * size);
  for (uint64_t i = 0; i < count; ++i, c.next_line()) {
    if (!c.next_record())
      return r.fail(c.line, "file ends after " + std::to_string(i) + " of " + std::to_string(count) + " cells");
    s = parse_int(c, value);  // the cell id: cells are taken in file order
    if (s != Parse::ok) return parse_failure(r, c, s, "cell id");
    for (uint32_t k = 0; k < size; ++k) {
      s = parse_int(c, value);
      if (s != Parse::ok) return parse_failure(r, c, s, "vertex index");
      // Compare before subtracting: value - base could overflow for hostile values.
      if (value < base || uint64_t(value - base) >= vertex_count)
        return r.fail(c.line, "vertex index " + std::to_string(value) + " is out of range: the points have ids " +
                                  std::to_string(base) + ".." + std::to_string(int64_t(vertex_count) + base - 1));
      m.simplices.push_back(uint32_t(value - base));
    }
  }
  return true;
}

namespace {

// The cells a .ele can hold: one fixed size, one kind.
bool ele_cells(const Mesh& m, std::vector<uint32_t>& cells, uint32_t& size, std::string& why) {
  int kinds = !m.simplices.empty() + (m.polygon_count() > 0) + !m.edges.empty();
  if (kinds > 1) return refuse(why, ".ele holds one kind of cell; the mesh has several (simplices, polygons, edges)");
  size = 0;
  if (!m.simplices.empty()) {
    size = m.simplex_size;
    cells = m.simplices;
  } else if (m.polygon_count()) {
    size = m.polygon_offsets[1] - m.polygon_offsets[0];
    for (size_t i = 1; i < m.polygon_count(); ++i)
      if (m.polygon_offsets[i + 1] - m.polygon_offsets[i] != size)
        return refuse(why, ".ele needs cells of one size; polygon " + std::to_string(i) + " has " +
                               std::to_string(m.polygon_offsets[i + 1] - m.polygon_offsets[i]) +
                               " vertices, polygon 0 has " + std::to_string(size));
    cells = m.polygon_vertices;
  } else if (!m.edges.empty()) {
    size = 2;
    cells = m.edges;
  }
  if (size > kMaxSimplexSize) return refuse(why, ".ele cells of " + std::to_string(size) + " vertices are too large");
  return true;
}

}  // namespace

bool write_tetgen(const std::string& path, const Mesh& m, std::string& error, bool ele_path) {
  std::string node_path = ele_path ? sibling(path, "node") : path;
  std::string ele_path_name = ele_path ? path : sibling(path, "ele");
  std::vector<uint32_t> cells;
  uint32_t size;
  std::string why;
  if (!ele_cells(m, cells, size, why)) return refuse(error, path + ": " + why);
  if (ele_path && cells.empty()) return refuse(error, path + ": the mesh has no cells for a .ele");
  ChunkedWriter node(node_path);
  std::string& out = node.text;
  put(out, uint64_t(m.vertex_count()));
  out += ' ';
  put(out, uint64_t(m.dimension));
  out += " 0 0\n";
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    put(out, uint64_t(i));
    out += ' ';
    put_vertex(out, m, i);
    out += '\n';
    node.spill();
  }
  if (!node.finish(error)) return false;
  if (cells.empty()) {
    if (file_exists(ele_path_name) && std::remove(ele_path_name.c_str()) != 0)
      return refuse(error, ele_path_name + ": cannot remove the stale .ele: " + std::strerror(errno));
    return true;
  }
  ChunkedWriter ele(ele_path_name);
  std::string& text = ele.text;
  size_t count = cells.size() / size;
  put(text, uint64_t(count));
  text += ' ';
  put(text, uint64_t(size));
  text += " 0\n";
  for (size_t i = 0; i < count; ++i) {
    put(text, uint64_t(i));
    for (uint32_t k = 0; k < size; ++k) {
      text += ' ';
      put(text, uint64_t(cells[i * size + k]));
    }
    text += '\n';
    ele.spill();
  }
  return ele.finish(error);
}

}  // namespace gencode::io
