// gencode encode / decode / info / dump on mesh files and raw GEncode streams.
#include "stream_commands.h"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "dump.h"
#include "exit_status.h"
#include "gencode.h"
#include "mesh_io.h"

namespace cli {
namespace {

bool read_file(const std::string& path, std::vector<uint8_t>& bytes, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return error = "cannot open " + path, false;
  bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  if (f.bad()) return error = "cannot read " + path, false;
  return true;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Reads and decodes a stream file; the error names the file.
bool load_stream(const std::string& path, gencode::DecodedMesh& decoded, std::string& error,
                 double* decode_ms = nullptr) {
  std::vector<uint8_t> bytes;
  if (!read_file(path, bytes, error)) return false;
  const auto t0 = std::chrono::steady_clock::now();
  gencode::Status st = gencode::decode(bytes.data(), bytes.size(), decoded);
  if (decode_ms) *decode_ms = ms_since(t0);
  if (!st) return error = path + ": " + st.message, false;
  return true;
}

const char* section_name(uint32_t type) {
  return type == uint32_t(gencode::SectionType::Geometry)       ? "geometry"
         : type == uint32_t(gencode::SectionType::Connectivity) ? "connectivity"
         : type == uint32_t(gencode::SectionType::Attribute)    ? "attribute"
         : type == uint32_t(gencode::SectionType::Mixed)        ? "mixed"
         : type == uint32_t(gencode::SectionType::Checksum)     ? "checksum"
                                                                : "unknown";
}

}  // namespace

int run_encode(const Options& args) {
  if (!args.note.empty() && !args.quiet) std::fprintf(stderr, "gencode: %s\n", args.note.c_str());
  if (args.positional.size() != 2) return usage_error("encode takes IN and OUT.gnc");
  const std::string& in = args.positional[0];
  const std::string& out = args.positional[1];
  gencode::io::Mesh mesh;
  std::string error;
  std::vector<std::string> warnings;
  auto t0 = std::chrono::steady_clock::now();
  if (!gencode::io::read_mesh(in, mesh, error, &warnings)) return fail(error);
  const double read_ms = ms_since(t0);
  for (const std::string& w : warnings) std::fprintf(stderr, "gencode: warning: %s\n", w.c_str());
  uint32_t cell_size = 0;
  std::vector<uint32_t> cells;
  std::vector<std::string> notes;
  gencode::io::simplicial_cells(mesh, cell_size, cells, notes);
  for (const std::string& n : notes) std::fprintf(stderr, "gencode: warning: %s: %s\n", in.c_str(), n.c_str());
  const size_t cell_count = cell_size ? cells.size() / cell_size : 0;
  gencode::EncodeResult result;
  t0 = std::chrono::steady_clock::now();
  gencode::Status st = gencode::encode_mesh(mesh.positions.data(), mesh.vertex_count(), mesh.dimension, cell_size,
                                            cells.data(), cell_count, args.encode, result);
  const double encode_ms = ms_since(t0);
  if (!st) return fail(in + ": " + st.message);
  if (!gencode::io::write_file_atomically(out, result.stream.data(), result.stream.size(), error)) return fail(error);

  // With --verify, decode the stream back at once and check it against the input: the report
  // then states what a reader of OUT will get. Off by default: it costs a whole decode.
  gencode::StreamInfo info;
  st = gencode::read_stream_info(result.stream.data(), result.stream.size(), info);
  if (!st) return fail("internal error: the stream just written does not parse: " + st.message);
  double max_error = 0, decode_ms = 0;
  const uint32_t d = mesh.dimension;
  if (args.verify) {
    gencode::DecodedMesh decoded;
    t0 = std::chrono::steady_clock::now();
    st = gencode::decode(result.stream.data(), result.stream.size(), decoded);
    decode_ms = ms_since(t0);
    if (!st) return fail("internal error: the stream just written does not decode: " + st.message);
    for (size_t i = 0; i < decoded.info.vertex_count; ++i)
      for (uint32_t a = 0; a < d; ++a) {
        const double e = std::abs(gencode::dequantize(decoded.info.grid, a, decoded.grid_coords[i * d + a]) -
                                  mesh.positions[size_t(result.order[i]) * d + a]);
        if (e > max_error) max_error = e;
      }
    // The decoded cells, renumbered to input vertices, must be the input's oriented cells.
    std::vector<uint32_t> back(decoded.cells.size());
    for (size_t i = 0; i < back.size(); ++i) back[i] = result.order[decoded.cells[i]];
    if (decoded.cell_size != (cell_count ? cell_size : 0) || back.size() != cells.size() ||
        !gencode::same_oriented_cells(gencode::cells_as_coded(cells.data(), cells.size(), result).data(), back.data(),
                                      cell_count, cell_size))
      return fail("internal error: the decoded cells differ from the input's");
  }
  if (!args.quiet) {
    const size_t n = mesh.vertex_count();
    const double raw = double(n) * d * 4;
    std::printf("%s -> %s\n", in.c_str(), out.c_str());
    std::printf("  vertices          %zu (dimension %u)\n", n, d);
    if (args.encode.weld) std::printf("  welded            %zu vertices coded\n", info.vertex_count);
    if (cell_count) std::printf("  cells             %zu of dimension %u\n", cell_count, cell_size - 1);
    std::printf("  quantisation      %u bits, step %.9g\n", args.encode.bits, info.grid.step);
    if (result.method == gencode::Method::Mixed)
      std::printf("  stream            %zu bytes (mixed method: positions and cells %zu)\n", result.stream.size(),
                  result.geometry_bytes);
    else
      std::printf("  stream            %zu bytes (classic method: geometry %zu, connectivity %zu)\n",
                  result.stream.size(), result.geometry_bytes, result.connectivity_bytes);
    const double per = n ? 8.0 / n : 0.0;
    std::printf("  bits per vertex   %.3f (geometry %.3f, connectivity %.3f)\n", result.stream.size() * per,
                result.geometry_bytes * per, result.connectivity_bytes * per);
    std::printf("  vs float32        %.2fx smaller\n", result.stream.size() ? raw / result.stream.size() : 0.0);
    if (args.verify) {
      std::printf("  round trip        ok, max error %.3g (%.3f steps)%s\n", max_error, max_error / info.grid.step,
                  cell_count ? ", cells and orientations identical" : "");
      std::printf("  time              read %.1f ms, encode %.1f ms, decode %.1f ms\n", read_ms, encode_ms, decode_ms);
    } else {
      std::printf("  time              read %.1f ms, encode %.1f ms\n", read_ms, encode_ms);
    }
  }
  return 0;
}

int run_decode(const Options& args) {
  if (args.positional.size() != 2) return usage_error("decode takes IN.gnc and OUT");
  std::string error;
  std::vector<uint8_t> bytes;
  if (!read_file(args.positional[0], bytes, error)) return fail(error);
  // Only the grid coordinates and the cells, into the buffers the mesh keeps: the file gets its
  // own float64 dequantisation, so the decoder's float32 positions would be a wasted copy.
  const auto t0 = std::chrono::steady_clock::now();
  gencode::StreamInfo info;
  gencode::Status st = gencode::read_stream_info(bytes.data(), bytes.size(), info);
  std::vector<uint32_t> grid_coords;
  gencode::io::Mesh mesh;
  if (st) {
    grid_coords.resize(size_t(info.vertex_count) * info.grid.dimension);
    mesh.simplices.resize(size_t(info.cell_count) * info.cell_size);
    gencode::DecodeTargets targets;
    targets.grid_coords = grid_coords.data();
    targets.cells = mesh.simplices.empty() ? nullptr : mesh.simplices.data();
    st = gencode::decode_into(bytes.data(), bytes.size(), targets);
  }
  const double decode_ms = ms_since(t0);
  if (!st) return fail(args.positional[0] + ": " + st.message);
  mesh.dimension = info.grid.dimension;
  mesh.positions.resize(grid_coords.size());
  // Files get the float64 dequantisation: exact at every supported bit depth.
  for (size_t i = 0; i < grid_coords.size(); ++i)
    mesh.positions[i] = gencode::dequantize(info.grid, uint32_t(i % mesh.dimension), grid_coords[i]);
  mesh.simplex_size = info.cell_size;
  const size_t cell_count = size_t(info.cell_count);
  // PLY gets float64 coordinates when float32 would move a position by more than half a grid
  // step (more than 24 bits, or a grid far from the origin: at 2e6 float32 has a spacing of
  // 0.125, far coarser than a step of 5e-8 there) or cannot hold it at all.
  double largest = 0;
  for (double x : mesh.positions) largest = std::max(largest, std::fabs(x));
  const bool double_precision = info.grid.bits > 24 || largest > double(std::numeric_limits<float>::max()) ||
                                largest * 0x1p-24 > info.grid.step / 2;
  if (!gencode::io::write_mesh(args.positional[1], mesh, error, double_precision)) return fail(error);
  if (!args.quiet)
    std::printf("%s -> %s: %" PRIu64 " vertices, dimension %u, %zu cells, decoded in %.1f ms\n",
                args.positional[0].c_str(), args.positional[1].c_str(), info.vertex_count, mesh.dimension, cell_count,
                decode_ms);
  return 0;
}

int run_dump(const Options& args) {
  if (args.positional.size() != 1) return usage_error("dump takes IN.gnc");
  std::string error;
  gencode::DecodedMesh decoded;
  if (!load_stream(args.positional[0], decoded, error)) return fail(error);
  dump_stream(decoded);
  return 0;
}

int run_info(const Options& args) {
  if (args.positional.size() != 1) return usage_error("info takes IN.gnc");
  std::vector<uint8_t> bytes;
  std::string error;
  if (!read_file(args.positional[0], bytes, error)) return fail(error);
  gencode::StreamInfo info;
  gencode::Status st = gencode::read_stream_info(bytes.data(), bytes.size(), info);
  if (!st) return fail(args.positional[0] + ": " + st.message);
  uint64_t geometry = 0, connectivity = 0;
  for (const auto& s : info.sections) {
    if (s.type == uint32_t(gencode::SectionType::Geometry)) geometry = s.size;
    if (s.type == uint32_t(gencode::SectionType::Connectivity)) connectivity = s.size;
    if (s.type == uint32_t(gencode::SectionType::Mixed)) geometry = s.size;  // positions and cells together
  }
  const auto& g = info.grid;
  const double bpv = info.vertex_count ? bytes.size() * 8.0 / double(info.vertex_count) : 0.0;
  if (args.json) {
    nlohmann::ordered_json j;
    j["file"] = args.positional[0];
    j["version"] = std::to_string(info.version_major) + "." + std::to_string(info.version_minor);
    j["method"] = method_name(info.method);
    j["flags"] = info.flags;
    j["checksum"] = info.checksum ? "crc32c ok" : "none";
    j["vertices"] = info.vertex_count;
    j["ambient_dimension"] = g.dimension;
    j["bits"] = g.bits;
    j["step"] = g.step;
    j["origin"] = g.origin;
    j["extent"] = g.extent;
    j["bytes"] = bytes.size();
    j["header_bytes"] = info.header_bytes;
    j["geometry_bytes"] = geometry;
    j["cells"] = info.cell_count;
    j["cell_dimension"] = info.cell_size ? int(info.cell_size) - 1 : 0;
    j["surface_points"] = info.surface_points;
    j["connectivity_bytes"] = connectivity;
    j["bits_per_vertex"] = bpv;
    j["sections"] = nlohmann::ordered_json::array();
    for (const auto& sec : info.sections)
      j["sections"].push_back(
          {{"type", sec.type}, {"name", section_name(sec.type)}, {"offset", sec.offset}, {"bytes", sec.size}});
    j["attributes"] = nlohmann::ordered_json::array();
    for (const auto& a : info.attributes)
      j["attributes"].push_back({{"id", a.id},
                                 {"kind", uint32_t(a.kind)},
                                 {"components", a.components},
                                 {"type", uint32_t(a.type)},
                                 {"normalized", a.normalized},
                                 {"bits", a.bits},
                                 {"bytes", info.sections[a.section].size}});
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s: GEncode stream version %u.%u\n", args.positional[0].c_str(), info.version_major, info.version_minor);
  std::printf("  method            %s\n", method_name(info.method));
  std::printf("  checksum          %s\n", info.checksum ? "CRC-32C, matches" : "none");
  std::printf("  vertices          %" PRIu64 "\n", info.vertex_count);
  if (info.cell_count)
    std::printf("  cells             %" PRIu64 " of dimension %u\n", info.cell_count, info.cell_size - 1);
  if (info.surface_points)
    std::printf("  surface points    %" PRIu64 " (leftover vertices coded from the triangles)\n", info.surface_points);
  std::printf("  ambient dimension %u\n", g.dimension);
  std::printf("  quantisation      %u bits, step %.17g\n", g.bits, g.step);
  std::printf("  origin           ");
  for (uint32_t a = 0; a < g.dimension; ++a) std::printf(" %.17g", g.origin[a]);
  std::printf("\n  extent           ");
  for (uint32_t a = 0; a < g.dimension; ++a) std::printf(" %u", g.extent[a]);
  std::printf("\n  bytes             %zu (header %" PRIu64 ")\n", bytes.size(), info.header_bytes);
  for (const auto& s : info.sections)
    std::printf("  section %-12s %" PRIu64 " bytes at %" PRIu64 "\n", section_name(s.type), s.size, s.offset);
  std::printf("  bits per vertex   %.3f\n", bpv);
  return 0;
}

}  // namespace cli
