// Mesh file formats for the GEncode tools: OBJ, OFF (and nOFF), PLY, TetGen .node/.ele and
// Medit .mesh, read into and written from one plain Mesh that holds a general complex
// (points, edges, polygons, simplices of any size) in any ambient dimension.
//
// Readers treat every file as untrusted: a bad file gives false and a message naming the file
// and the line (text) or element (binary); counts in headers are checked against the file size
// before anything is allocated for them. No function throws.
//
// Round trip: for a mesh in the form the reader of a format produces, read(write(m)) == m bit
// for bit (text formats write the shortest decimal that parses back to the same double; PLY is
// exact with double_precision, or when every coordinate is a float32).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gencode::io {

constexpr uint32_t kMaxDimension = 16;    // same bound as the codec
constexpr uint32_t kMaxSimplexSize = 17;  // a simplex spanning 16 dimensions; also covers 10-node tets

struct Mesh {
  uint32_t dimension = 3;         // ambient dimension (1..16)
  std::vector<double> positions;  // vertex_count() * dimension, row-major
  // Polygon faces read from OBJ/OFF/PLY (any size >= 3; triangles are polygons of size 3):
  std::vector<uint32_t> polygon_offsets;   // empty, or polygon_count+1 entries starting at 0
  std::vector<uint32_t> polygon_vertices;  // 0-based
  std::vector<uint32_t> edges;             // OBJ `l` lines (and PLY `edge`), consecutive pairs, 0-based
  // Simplices of a fixed size from .ele / Medit .mesh: simplex_size vertices each
  // (2 edges, 3 triangles, 4 tetrahedra, 5 ...)
  uint32_t simplex_size = 0;
  std::vector<uint32_t> simplices;  // simplex_count * simplex_size, orientation as in the file

  size_t vertex_count() const { return dimension ? positions.size() / dimension : 0; }
  size_t polygon_count() const { return polygon_offsets.empty() ? 0 : polygon_offsets.size() - 1; }
  size_t simplex_count() const { return simplex_size ? simplices.size() / simplex_size : 0; }
};

// Reads by extension (case-insensitive): .obj .off .ply .node (reads the .ele beside it when
// present) .ele (reads the .node beside it) .mesh.
// On failure `mesh` is left unchanged and `error` says why; warnings (ignored sections, dropped
// lower-dimensional Medit cells, ...) are appended to `warnings` when given.
//
// What lands where:
//   OBJ  `v` (first 3 coordinates), `f` -> polygons, `l` -> edges; normals, UVs, groups ignored.
//   OFF  [ST][C][N][4][n]OFF; `4` adds one coordinate (4OFF is 4-D, 4nOFF is n+1-D); extra
//        per-vertex and per-face values (colours, normals) are ignored.
//   PLY  vertex x,y,z; face vertex_indices/vertex_index -> polygons; edge vertex1,vertex2 -> edges.
//   .node/.ele  ids 0- or 1-based (the first .node id decides); cells -> simplices.
//   .mesh  the highest-dimensional of Tetrahedra/Triangles/Edges -> simplices (the others are
//        dropped with a warning), Quadrilaterals -> polygons.
bool read_mesh(const std::string& path, Mesh& mesh, std::string& error, std::vector<std::string>* warnings = nullptr);

// Same readers on a buffer (for fuzzers and tests). `format` is an extension without the dot:
// obj off ply node mesh; "node" reads the points only. `name` only labels messages.
bool read_mesh_from_memory(std::string_view data, std::string_view format, const std::string& name, Mesh& mesh,
                           std::string& error, std::vector<std::string>* warnings = nullptr);

// Writes by extension:
//   .obj  3-D only; polygons and 3-simplices as `f`, edges and 2-simplices as `l` (chains merged).
//   .off  OFF for 3-D, nOFF otherwise; polygons and 3-simplices as faces; no edges.
//   .ply  binary_little_endian, float32 coordinates (float64 with `double_precision`; float32
//         refuses values it cannot hold finitely); 3-D only; faces, and edges as `edge` element.
//   .node (and .ele beside it) any dimension; the one kind of cell present becomes the .ele:
//         simplices, or polygons when all have the same size, or edges. With no cells, a stale
//         .ele beside the .node is removed so that reading the .node back gives this mesh.
//         Writing to a .ele path writes the same pair (and needs cells).
//   .mesh Medit ASCII, 3-D only: edges/2-simplices -> Edges, 3-simplices and triangle polygons ->
//         Triangles, quadrilaterals -> Quadrilaterals, 4-simplices -> Tetrahedra.
// The mesh is validated first (indices in range, finite coordinates, consistent offsets).
bool write_mesh(const std::string& path, const Mesh& mesh, std::string& error, bool double_precision = false);

// Fan-triangulates polygons of size > 3 into triangles (v0 vi vi+1), each in place of its
// polygon; returns how many polygons were split. Inconsistent offsets, or memory running out,
// leave the mesh as it was (and give 0).
size_t triangulate_polygons(Mesh& mesh);

// The structural checks write_mesh applies: false with a message when the mesh is inconsistent.
bool validate_mesh(const Mesh& mesh, std::string& error);

}  // namespace gencode::io

namespace gencode::io {

// The pure simplicial complex a mesh file stands for, as the codec takes it: simplices as they
// are; else polygons, fan-triangulated when larger than triangles; else edges. Lower-dimensional
// cells beside higher ones are dropped. `notes` says what was changed or dropped.
void simplicial_cells(const Mesh& mesh, uint32_t& cell_size, std::vector<uint32_t>& cells,
                      std::vector<std::string>& notes);

}  // namespace gencode::io
