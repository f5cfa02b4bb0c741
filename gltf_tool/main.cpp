// gencode: the command-line front end of the GEncode codec.
//   gencode encode IN OUT.gnc [--bits N]
//   gencode decode IN.gnc OUT
//   gencode info IN.gnc [--json]
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <nlohmann/json.hpp>

#include "gencode.h"
#include "gltf_commands.h"
#include "mesh_io.h"

namespace {

const char* kUsage =
    "usage:\n"
    "  gencode compress IN OUT [options]   glTF (.gltf or .glb) to EXT_gencode_compression\n"
    "      --position-bits N (-qp, default 14)  --normal-bits N (-qn, 10)  --texcoord-bits N (-qt, 12)\n"
    "      --color-bits N (-qc, 8)  --tangent-bits N (-qtg, 10)  --weight-bits N (-qw, 8)\n"
    "      --generic-bits N (-qg, 12)  --prior P  --range K  --range-precision R (as for encode)\n"
    "      --per-primitive-grid  one position grid per primitive instead of one for the asset\n"
    "      --fallback   keep an uncompressed copy, so loaders without the extension still work\n"
    "      --report out.json  --quiet\n"
    "      Draco-compressed input (KHR_draco_mesh_compression) is decoded first.\n"
    "  gencode decompress IN OUT [--report out.json] [--quiet]   back to plain glTF 2.0\n"
    "  gencode info FILE.glb|FILE.gltf [--json]   per primitive: vertices, cells, section bytes\n"
    "  gencode dump FILE.glb|FILE.gltf   the canonical text dump of the decoded asset (conformance/)\n"
    "  gencode encode IN OUT.gnc [--bits N] [--prior P] [--range K] [--range-precision R] [--context-levels K] [--verify] [--quiet]\n"
    "      IN: .obj .off (also nOFF) .ply (ascii, binary) .node/.ele .mesh\n"
    "      --bits N   quantisation bits per coordinate, 1..30 (default 12); the same meaning as\n"
    "                 Draco's -qp N: step = largest side of the bounding box / (2^N - 1)\n"
    "      --prior P  delaunay (default: the Delaunay criterion, with an exact search for the\n"
    "                 empty-sphere apex), circumradius (the same order over the 8 nearest only),\n"
    "                 distance, aspect (best-shaped cell first) or volume (largest cell first):\n"
    "                 how each front face's candidate apexes are ordered\n"
    "      --range K  distance (default) or circumradius: what names an apex outside the near\n"
    "                 list: the shell of its distance to the face, or of its cell's circumradius\n"
    "      --range-precision R  rough (default), regular or detailed (also 0, 1, 2): shells of\n"
    "                 ratio 1.414, 1.189, 1.091 in distance; or any ratio above 1 (e.g. 1.5, 2.0),\n"
    "                 taken to the nearest step of 2^-17 octaves (the step used is printed)\n"
    "      --context-levels K   0..255 (default 0): code K levels below each isolated vertex\n"
    "                 with adaptive contexts: slightly smaller streams, slower decoding\n"
    "      --verify   decode the stream at once and check it against the input (positions\n"
    "                 within half a step, the same oriented cells); reports the round trip\n"
    "  gencode decode IN.gnc OUT [--quiet]\n"
    "      OUT by extension: .ply .obj .off .node\n"
    "  gencode info IN.gnc [--json]\n"
    "  gencode dump IN.gnc   the canonical text dump of the decoded stream (conformance/)\n"
    "  gencode --help | --version\n"
    "Vertices are coded by the kd-tree geometry coder, cells (edges, triangles, tetrahedra, ...\n"
    "of any dimension) by the advancing-front connectivity coder; polygons are triangulated.\n";

int usage_error(const std::string& why) {
  std::fprintf(stderr, "gencode: %s\n%s", why.c_str(), kUsage);
  return 2;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "gencode: error: %s\n", why.c_str());
  return 1;
}

bool read_file(const std::string& path, std::vector<uint8_t>& bytes, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return error = "cannot open " + path, false;
  bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  if (f.bad()) return error = "cannot read " + path, false;
  return true;
}

bool write_file(const std::string& path, const std::vector<uint8_t>& bytes, std::string& error) {
  std::ofstream f(path, std::ios::binary);
  if (!f) return error = "cannot create " + path, false;
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!f) return error = "cannot write " + path, false;
  return true;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Args {
  std::vector<std::string> positional;
  gencode::EncodeOptions encode;  // bits, context levels, connectivity
  bool json = false, quiet = false, verify = false;
  std::string note;  // which range step a numeric --range-precision took
};

// Parses options after the command; returns an empty string or the error.
std::string parse_args(int argc, char** argv, const std::string& command, Args& args) {
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bits" || a == "-qp") {
      if (command != "encode") return a + " is an option of encode";
      if (i + 1 >= argc) return a + " needs a value";
      const std::string v = argv[++i];
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < long(gencode::kMinBits) || n > long(gencode::kMaxBits))
        return "--bits wants a whole number from " + std::to_string(gencode::kMinBits) + " to " +
               std::to_string(gencode::kMaxBits) + ", not '" + v + "'";
      args.encode.bits = uint32_t(n);
    } else if (a == "--context-levels") {
      if (command != "encode") return a + " is an option of encode";
      if (i + 1 >= argc) return a + " needs a value";
      const std::string v = argv[++i];
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 0 || n > 255)
        return "--context-levels wants a whole number from 0 to 255, not '" + v + "'";
      args.encode.context_levels = uint32_t(n);
    } else if (a == "--prior" || a == "--range-precision" || a == "--range") {
      if (command != "encode") return a + " is an option of encode";
      if (i + 1 >= argc) return a + " needs a value";
      const std::string v = argv[++i];
      std::string error;
      gencode::ConnectivityOptions& c = args.encode.connectivity;
      if (!(a == "--prior"   ? gltf_commands::parse_prior(v, c.prior, error)
            : a == "--range" ? gltf_commands::parse_range_kind(v, c.range_kind, error)
                             : gltf_commands::parse_range_precision(v, c.range_precision, c.range_step, error,
                                                                    &args.note)))
        return error;
    } else if (a == "--json") {
      if (command != "info") return "--json is an option of info";
      args.json = true;
    } else if (a == "--verify") {
      if (command != "encode") return "--verify is an option of encode";
      args.verify = true;
    } else if (a == "--quiet" || a == "-q") {
      args.quiet = true;
    } else if (a.size() > 1 && a[0] == '-') {
      return "unknown option '" + a + "'";
    } else {
      args.positional.push_back(a);
    }
  }
  return {};
}

int cmd_encode(const Args& args) {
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
                                            cells.data(), cell_count,
                                            args.encode, result);
  const double encode_ms = ms_since(t0);
  if (!st) return fail(in + ": " + st.message);
  if (!write_file(out, result.stream, error)) return fail(error);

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
    for (size_t i = 0; i < mesh.vertex_count(); ++i)
      for (uint32_t a = 0; a < d; ++a) {
        const double e = std::abs(gencode::dequantize(decoded.info.grid, a, decoded.grid_coords[i * d + a]) -
                                  mesh.positions[size_t(result.order[i]) * d + a]);
        if (e > max_error) max_error = e;
      }
    // The decoded cells, renumbered to input vertices, must be the input's oriented cells.
    std::vector<uint32_t> back(decoded.cells.size());
    for (size_t i = 0; i < back.size(); ++i) back[i] = result.order[decoded.cells[i]];
    if (decoded.cell_size != (cell_count ? cell_size : 0) || back.size() != cells.size() ||
        !gencode::same_oriented_cells(cells.data(), back.data(), cell_count, cell_size))
      return fail("internal error: the decoded cells differ from the input's");
  }
  if (!args.quiet) {
    const size_t n = mesh.vertex_count();
    const double raw = double(n) * d * 4;
    std::printf("%s -> %s\n", in.c_str(), out.c_str());
    std::printf("  vertices          %zu (dimension %u)\n", n, d);
    if (cell_count)
      std::printf("  cells             %zu of dimension %u\n", cell_count, cell_size - 1);
    std::printf("  quantisation      %u bits, step %.9g\n", args.encode.bits, info.grid.step);
    std::printf("  stream            %zu bytes (geometry %zu, connectivity %zu)\n", result.stream.size(),
                result.geometry_bytes, result.connectivity_bytes);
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

int cmd_decode(const Args& args) {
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
  if (!gencode::io::write_mesh(args.positional[1], mesh, error, info.grid.bits > 24)) return fail(error);
  if (!args.quiet)
    std::printf("%s -> %s: %" PRIu64 " vertices, dimension %u, %zu cells, decoded in %.1f ms\n",
                args.positional[0].c_str(), args.positional[1].c_str(), info.vertex_count,
                mesh.dimension, cell_count, decode_ms);
  return 0;
}

const char* section_name(uint32_t type) {
  return type == uint32_t(gencode::SectionType::Geometry)       ? "geometry"
         : type == uint32_t(gencode::SectionType::Connectivity) ? "connectivity"
         : type == uint32_t(gencode::SectionType::Attribute)    ? "attribute"
                                                                 : "unknown";
}

// The canonical dump conformance/ compares decoders with: header fields, then one line per
// vertex in decoded order: grid coordinates, then float32 positions as exact hex floats.
int cmd_dump(const Args& args) {
  if (args.positional.size() != 1) return usage_error("dump takes IN.gnc");
  std::string error;
  gencode::DecodedMesh decoded;
  if (!load_stream(args.positional[0], decoded, error)) return fail(error);
  const auto& g = decoded.info.grid;
  std::printf("gencode-dump 1\nversion %u.%u\nvertices %" PRIu64 "\ndimension %u\nbits %u\nstep %a\norigin",
              decoded.info.version_major, decoded.info.version_minor, decoded.info.vertex_count, g.dimension,
              g.bits, g.step);
  for (double o : g.origin) std::printf(" %a", o);
  std::printf("\n");
  for (size_t i = 0; i < decoded.info.vertex_count; ++i) {
    std::printf("v");
    for (uint32_t a = 0; a < g.dimension; ++a) std::printf(" %u", decoded.grid_coords[i * g.dimension + a]);
    for (uint32_t a = 0; a < g.dimension; ++a) std::printf(" %a", double(decoded.positions[i * g.dimension + a]));
    std::printf("\n");
  }
  if (decoded.cell_size > 0) {
    std::printf("cells %zu size %u\n", decoded.cell_count(), decoded.cell_size);
    for (size_t c = 0; c < decoded.cell_count(); ++c) {
      std::printf("c");
      for (uint32_t j = 0; j < decoded.cell_size; ++j) std::printf(" %u", decoded.cells[c * decoded.cell_size + j]);
      std::printf("\n");
    }
  }
  // Attributes (format 0.3): a header line each, then one line per vertex in decoded order,
  // integers in decimal and float32 values as exact hex floats.
  for (size_t k = 0; k < decoded.info.attributes.size(); ++k) {
    const gencode::AttributeInfo& a = decoded.info.attributes[k];
    std::printf("attribute %u kind %u components %u type %u normalized %d bits %u\n", a.id, uint32_t(a.kind), a.components,
                uint32_t(a.type), a.normalized ? 1 : 0, a.bits);
    const uint8_t* p = decoded.attributes[k].data();
    const size_t size = gencode::component_type_size(a.type);
    for (size_t i = 0; i < decoded.info.vertex_count; ++i) {
      std::printf("a");
      for (uint32_t c = 0; c < a.components; ++c, p += size) {
        switch (a.type) {
          case gencode::ComponentType::Int8: std::printf(" %d", int(int8_t(*p))); break;
          case gencode::ComponentType::UInt8: std::printf(" %u", unsigned(*p)); break;
          case gencode::ComponentType::Int16: { int16_t v; std::memcpy(&v, p, 2); std::printf(" %d", int(v)); break; }
          case gencode::ComponentType::UInt16: { uint16_t v; std::memcpy(&v, p, 2); std::printf(" %u", unsigned(v)); break; }
          case gencode::ComponentType::UInt32: { uint32_t v; std::memcpy(&v, p, 4); std::printf(" %u", v); break; }
          default: { float v; std::memcpy(&v, p, 4); std::printf(" %a", double(v)); break; }
        }
      }
      std::printf("\n");
    }
  }
  return 0;
}

int cmd_info(const Args& args) {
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
  }
  const auto& g = info.grid;
  const double bpv = info.vertex_count ? bytes.size() * 8.0 / double(info.vertex_count) : 0.0;
  if (args.json) {
    nlohmann::ordered_json j;
    j["file"] = args.positional[0];
    j["version"] = std::to_string(info.version_major) + "." + std::to_string(info.version_minor);
    j["flags"] = info.flags;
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
    j["connectivity_bytes"] = connectivity;
    j["bits_per_vertex"] = bpv;
    j["sections"] = nlohmann::ordered_json::array();
    for (const auto& sec : info.sections)
      j["sections"].push_back({{"type", sec.type}, {"name", section_name(sec.type)}, {"offset", sec.offset},
                               {"bytes", sec.size}});
    j["attributes"] = nlohmann::ordered_json::array();
    for (const auto& a : info.attributes)
      j["attributes"].push_back({{"id", a.id}, {"kind", uint32_t(a.kind)}, {"components", a.components},
                                 {"type", uint32_t(a.type)}, {"normalized", a.normalized}, {"bits", a.bits},
                                 {"bytes", info.sections[a.section].size}});
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s: GEncode stream version %u.%u\n", args.positional[0].c_str(), info.version_major,
              info.version_minor);
  std::printf("  vertices          %" PRIu64 "\n", info.vertex_count);
  if (info.cell_count) std::printf("  cells             %" PRIu64 " of dimension %u\n", info.cell_count, info.cell_size - 1);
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

}  // namespace

// A command runs once and exits, its stages freeing large arrays that the next one allocates
// again (the decoder's face table, then the writer's buffers). glibc hands blocks above 128 KiB
// back to the kernel on free, and every page of a new block costs a fault when first written:
// on the virtual machines this is benchmarked on, 5-14 us per 4 KiB page, 13-15% of a whole
// `gencode decode` of horse. Large blocks come from the heap instead, which keeps freed memory
// for reuse (2873 -> 2226 faults, 5-6% of that decode's wall time; the peak grows by < 1 MiB).
static void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: blocks beyond 32 MiB are still mapped
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

int main(int argc, char** argv) {
  keep_freed_memory();
  if (argc < 2) return usage_error("no command given");
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::printf("gencode %u.%u: geometry-driven mesh compression (Lewiner et al.)\n%s",
                gencode::kVersionMajor, gencode::kVersionMinor, kUsage);
    return 0;
  }
  if (command == "--version") {
    std::printf("gencode stream format %u.%u\n", gencode::kVersionMajor, gencode::kVersionMinor);
    return 0;
  }
  if (command == "compress" || command == "decompress" ||
      ((command == "info" || command == "dump") && argc >= 3 && gltf_commands::is_gltf_path(argv[argc - 1 - (std::string(argv[argc - 1]) == "--json")])))
    return gltf_commands::run(argc, argv);
  if (command != "encode" && command != "decode" && command != "info" && command != "dump")
    return usage_error("unknown command '" + command + "'");
  Args args;
  const std::string error = parse_args(argc, argv, command, args);
  if (!error.empty()) return usage_error(error);
  if (command == "encode") return cmd_encode(args);
  if (command == "decode") return cmd_decode(args);
  if (command == "dump") return cmd_dump(args);
  return cmd_info(args);
}
