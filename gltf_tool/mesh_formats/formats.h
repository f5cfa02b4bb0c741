// The readers and writers of each format, for the dispatch in mesh_io.cpp (one file per format:
// obj.cpp, off.cpp, ply.cpp, tetgen.cpp, medit.cpp). A reader fills an empty mesh from the
// file's bytes and reports through `r`; a writer takes a validated mesh and gives false with
// `why` when the format cannot hold it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "chunked_writer.h"
#include "mesh_io.h"
#include "reader.h"

namespace gencode::io {

bool read_obj(std::string_view data, Reader& r, Mesh& m);
bool write_obj(const Mesh& m, ChunkedWriter& o, std::string& why);

bool read_off(std::string_view data, Reader& r, Mesh& m);
bool write_off(const Mesh& m, ChunkedWriter& o, std::string& why);

bool read_ply(std::string_view data, Reader& r, Mesh& m);
bool write_ply(const Mesh& m, ChunkedWriter& o, std::string& why, bool double_precision);

// `base` receives the first point id (0 or 1), which the .ele indices are relative to.
bool read_node(std::string_view data, Reader& r, Mesh& m, int64_t& base);
bool read_ele(std::string_view data, Reader& r, Mesh& m, int64_t base);
// Writes the .node and, when the mesh has cells, the .ele beside it (from either path).
bool write_tetgen(const std::string& path, const Mesh& m, std::string& error, bool ele_path);

bool read_medit(std::string_view data, Reader& r, Mesh& m);
bool write_medit(const Mesh& m, ChunkedWriter& o, std::string& why);

}  // namespace gencode::io
