// The formats by extension, and the public entry points, none of which throws.
#include "mesh_io.h"

#include <exception>
#include <new>
#include <string>
#include <vector>

#include "files.h"
#include "formats.h"

namespace gencode::io {
namespace {

bool read_by_format(std::string_view data, std::string_view format, Reader& r, Mesh& m) {
  int64_t base;
  if (iequals(format, "obj")) return read_obj(data, r, m);
  if (iequals(format, "off")) return read_off(data, r, m);
  if (iequals(format, "ply")) return read_ply(data, r, m);
  if (iequals(format, "node")) return read_node(data, r, m, base);
  if (iequals(format, "mesh")) return read_medit(data, r, m);
  return r.fail("unknown mesh format '" + std::string(format) + "'");
}

bool write_impl(const std::string& path, const Mesh& m, std::string& error, bool double_precision) {
  if (!validate_mesh(m, error)) return refuse(error, path + ": " + error);
  std::string_view ext = extension_of(path);
  if (iequals(ext, "node") || iequals(ext, "ele")) return write_tetgen(path, m, error, iequals(ext, "ele"));
  ChunkedWriter out(path);
  std::string why;
  bool ok;
  if (iequals(ext, "obj")) ok = write_obj(m, out, why);
  else if (iequals(ext, "off")) ok = write_off(m, out, why);
  else if (iequals(ext, "ply")) ok = write_ply(m, out, why, double_precision);
  else if (iequals(ext, "mesh")) ok = write_medit(m, out, why);
  else return refuse(error, path + ": unknown mesh format '" + std::string(ext) + "'");
  if (!ok) return refuse(error, path + ": " + why);
  return out.finish(error);
}

bool read_impl(const std::string& path, Mesh& mesh, std::string& error, std::vector<std::string>* warnings) {
  std::string_view ext = extension_of(path);
  Mesh m;
  std::string data;
  if (iequals(ext, "node") || iequals(ext, "ele")) {
    std::string node_path = iequals(ext, "ele") ? sibling(path, "node") : path;
    std::string ele_path = iequals(ext, "ele") ? path : sibling(path, "ele");
    if (!read_file(node_path, data, error)) return false;
    Reader node_reader{node_path, error, warnings, {}};
    int64_t base;
    if (!read_node(data, node_reader, m, base)) return false;
    if (iequals(ext, "ele") || file_exists(ele_path)) {
      if (!read_file(ele_path, data, error)) return false;
      Reader ele_reader{ele_path, error, warnings, {}};
      if (!read_ele(data, ele_reader, m, base)) return false;
    }
  } else {
    Reader r{path, error, warnings, {}};
    if (!iequals(ext, "obj") && !iequals(ext, "off") && !iequals(ext, "ply") && !iequals(ext, "mesh"))
      return r.fail("unknown mesh format '" + std::string(ext) + "' (expected .obj .off .ply .node .ele .mesh)");
    if (!read_file(path, data, error)) return false;
    if (!read_by_format(data, ext, r, m)) return false;
  }
  mesh = std::move(m);
  return true;
}

// Runs one entry point's work; what it throws (memory running out on a large file, mostly)
// becomes a message naming the file.
template <typename Work>
bool without_throwing(const std::string& name, std::string& error, Work&& work) {
  error.clear();
  try {
    return work();
  } catch (const std::bad_alloc&) {
    error = name + ": out of memory";
  } catch (const std::exception& e) {
    error = name + ": " + e.what();
  }
  return false;
}

}  // namespace

bool read_mesh(const std::string& path, Mesh& mesh, std::string& error, std::vector<std::string>* warnings) {
  return without_throwing(path, error, [&] { return read_impl(path, mesh, error, warnings); });
}

bool read_mesh_from_memory(std::string_view data, std::string_view format, const std::string& name, Mesh& mesh,
                           std::string& error, std::vector<std::string>* warnings) {
  return without_throwing(name, error, [&] {
    Reader r{name, error, warnings, {}};
    Mesh m;
    if (!read_by_format(data, format, r, m)) return false;
    mesh = std::move(m);
    return true;
  });
}

bool write_mesh(const std::string& path, const Mesh& mesh, std::string& error, bool double_precision) {
  return without_throwing(path, error, [&] { return write_impl(path, mesh, error, double_precision); });
}

}  // namespace gencode::io
