// The glTF commands of the gencode CLI: compress, decompress, and info on .gltf/.glb files.
#include "gltf_commands.h"

#include <tiny_gltf.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gencode.h"
#include "gltf_transcoder.h"

namespace gltf_commands {

namespace {

using gltf_transcoder::CompressOptions;
using gltf_transcoder::Report;

struct GltfArgs {
  std::vector<std::string> positional;
  CompressOptions options;
  bool quiet = false, json = false;
  std::string report_path;
  std::string note;  // which range step a numeric --range-precision took
};

bool parse_bits(const std::string& option, const std::string& v, uint32_t lo, uint32_t& out, std::string& error) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < long(lo) || n > 30)
    return error = option + " wants a whole number from " + std::to_string(lo) + " to 30, not '" + v + "'", false;
  out = uint32_t(n);
  return true;
}

bool parse(int argc, char** argv, const std::string& command, GltfArgs& args, std::string& error) {
  CompressOptions& o = args.options;
  // Our spellings and Draco's.
  const std::map<std::string, std::pair<uint32_t*, uint32_t>> bits = {
      {"--position-bits", {&o.encode.bits, 1}}, {"-qp", {&o.encode.bits, 1}}, {"--bits", {&o.encode.bits, 1}},
      {"--normal-bits", {&o.normal_bits, 2}},     {"-qn", {&o.normal_bits, 2}},
      {"--texcoord-bits", {&o.texcoord_bits, 1}}, {"-qt", {&o.texcoord_bits, 1}},
      {"--color-bits", {&o.color_bits, 1}},       {"-qc", {&o.color_bits, 1}},
      {"--tangent-bits", {&o.tangent_bits, 2}},   {"-qtg", {&o.tangent_bits, 2}},
      {"--weight-bits", {&o.weight_bits, 1}},     {"-qw", {&o.weight_bits, 1}},
      {"--generic-bits", {&o.generic_bits, 1}},   {"-qg", {&o.generic_bits, 1}}};
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const bool needs_value =
        bits.count(a) || a == "--report" || a == "--prior" || a == "--range-precision" || a == "--range";
    if (needs_value && i + 1 >= argc) return error = a + " needs a value", false;
    if (needs_value && command != "compress" && a != "--report")
      return error = a + " is an option of compress", false;
    if (bits.count(a)) {
      if (!parse_bits(a, argv[++i], bits.at(a).second, *bits.at(a).first, error)) return false;
    } else if (a == "--report") {
      args.report_path = argv[++i];
    } else if (a == "--prior") {
      if (!parse_prior(argv[++i], o.encode.connectivity.prior, error)) return false;
    } else if (a == "--range-precision") {
      gencode::ConnectivityOptions& c = o.encode.connectivity;
      if (!parse_range_precision(argv[++i], c.range_precision, c.range_step, error, &args.note)) return false;
    } else if (a == "--range") {
      if (!parse_range_kind(argv[++i], o.encode.connectivity.range_kind, error)) return false;
    } else if (a == "--fallback" && command == "compress") {
      o.fallback = true;
    } else if (a == "--per-primitive-grid" && command == "compress") {
      o.per_primitive_grid = true;
    } else if (a == "--json" && command == "info") {
      args.json = true;
    } else if (a == "--quiet" || a == "-q") {
      args.quiet = true;
    } else if (a.size() > 1 && a[0] == '-') {
      return error = "unknown option '" + a + "' for " + command, false;
    } else {
      args.positional.push_back(a);
    }
  }
  return true;
}

nlohmann::ordered_json report_json(const Report& report) {
  nlohmann::ordered_json j;
  j["input_bytes"] = report.input_bytes;
  j["output_bytes"] = report.output_bytes;
  j["primitives"] = nlohmann::ordered_json::array();
  for (const auto& p : report.primitives) {
    nlohmann::ordered_json e;
    e["mesh"] = p.mesh;
    e["primitive"] = p.primitive;
    e["mode"] = p.mode;
    e["vertices"] = p.vertices;
    e["cells"] = p.cells;
    if (!p.skipped.empty()) e["skipped"] = p.skipped;
    e["raw_bytes"] = p.raw_bytes;
    e["stream_bytes"] = p.stream_bytes;
    e["bits_per_vertex"] = p.vertices ? double(p.stream_bytes) * 8.0 / double(p.vertices) : 0.0;
    nlohmann::ordered_json s = nlohmann::ordered_json::object();
    for (const auto& sec : p.sections) s[sec.name] = sec.bytes;
    e["sections"] = s;
    j["primitives"].push_back(e);
  }
  j["warnings"] = report.warnings;
  return j;
}

void print_primitive(const gltf_transcoder::PrimitiveReport& p, bool decoding) {
  std::fprintf(stderr, "mesh %d primitive %d: %s, %zu vertices, %zu cells", p.mesh, p.primitive, p.mode.c_str(),
               p.vertices, p.cells);
  if (!p.skipped.empty()) {
    std::fprintf(stderr, ": %s\n", p.skipped.c_str());
    return;
  }
  if (decoding) {
    std::fprintf(stderr, ": stream %zu -> %zu bytes\n", p.stream_bytes, p.raw_bytes);
    return;
  }
  std::fprintf(stderr, ": %zu -> %zu bytes (%.2f bits/vertex;", p.raw_bytes, p.stream_bytes,
               p.vertices ? double(p.stream_bytes) * 8.0 / double(p.vertices) : 0.0);
  for (const auto& s : p.sections) std::fprintf(stderr, " %s %zu", s.name.c_str(), s.bytes);
  std::fprintf(stderr, ")\n");
}

bool write_report(const std::string& path, const Report& report, std::string& error) {
  std::ofstream f(path);
  if (!f) return error = "cannot create " + path, false;
  f << report_json(report).dump(2) << "\n";
  return bool(f) || (error = "cannot write " + path, false);
}

int fail(const std::string& why) {
  std::fprintf(stderr, "gencode: error: %s\n", why.c_str());
  return 1;
}

int usage(const std::string& why) {
  std::fprintf(stderr, "gencode: %s (see gencode --help)\n", why.c_str());
  return 2;
}

// The canonical dump of a decoded asset (conformance/README.md, "The glTF dump"): every
// primitive's accessors in a fixed order, floats as C99 hex floats so comparison is exact.
void dump_accessor(const tinygltf::Model& m, const std::string& label, int index) {
  const tinygltf::Accessor& a = m.accessors[size_t(index)];
  const int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
  const int bytes = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
  const char* type = a.type == TINYGLTF_TYPE_SCALAR ? "SCALAR" : a.type == TINYGLTF_TYPE_VEC2 ? "VEC2"
                     : a.type == TINYGLTF_TYPE_VEC3 ? "VEC3" : a.type == TINYGLTF_TYPE_VEC4 ? "VEC4"
                     : a.type == TINYGLTF_TYPE_MAT2 ? "MAT2" : a.type == TINYGLTF_TYPE_MAT3 ? "MAT3" : "MAT4";
  std::printf("accessor %s componentType %d type %s normalized %d count %zu\n", label.c_str(), a.componentType, type,
              a.normalized ? 1 : 0, a.count);
  if (label == "POSITION") {
    std::printf("min");
    for (double v : a.minValues) std::printf(" %a", v);
    std::printf("\nmax");
    for (double v : a.maxValues) std::printf(" %a", v);
    std::printf("\n");
  }
  const tinygltf::BufferView& view = m.bufferViews[size_t(a.bufferView)];
  const uint8_t* base = m.buffers[size_t(view.buffer)].data.data() + view.byteOffset + a.byteOffset;
  const size_t stride = view.byteStride ? view.byteStride : size_t(comps * bytes);
  for (size_t i = 0; i < a.count; ++i) {
    std::printf("%c", 'e');
    for (int c = 0; c < comps; ++c) {
      const uint8_t* p = base + i * stride + size_t(c * bytes);
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: std::printf(" %d", int(int8_t(*p))); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: std::printf(" %u", unsigned(*p)); break;
        case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); std::printf(" %d", int(v)); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); std::printf(" %u", unsigned(v)); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); std::printf(" %u", v); break; }
        default: { float v; std::memcpy(&v, p, 4); std::printf(" %a", double(v)); break; }
      }
    }
    std::printf("\n");
  }
}

void dump_model(const tinygltf::Model& m) {
  std::printf("gencode-gltf-dump 1\nmeshes %zu\n", m.meshes.size());
  for (size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& p = m.meshes[mi].primitives[pi];
      std::printf("primitive %zu %zu mode %d\n", mi, pi, p.mode);
      for (const auto& kv : p.attributes) dump_accessor(m, kv.first, kv.second);
      for (size_t t = 0; t < p.targets.size(); ++t)
        for (const auto& kv : p.targets[t]) dump_accessor(m, "target" + std::to_string(t) + "." + kv.first, kv.second);
      if (p.indices >= 0) dump_accessor(m, "indices", p.indices);
    }
}

}  // namespace

bool parse_prior(const std::string& v, gencode::Prior& prior, std::string& error) {
  if (v == "delaunay") prior = gencode::Prior::Delaunay;
  else if (v == "circumradius") prior = gencode::Prior::Circumradius;
  else if (v == "distance") prior = gencode::Prior::Distance;
  else if (v == "aspect") prior = gencode::Prior::AspectRatio;
  else if (v == "volume") prior = gencode::Prior::Volume;
  else return error = "--prior wants delaunay, circumradius, distance, aspect or volume, not '" + v + "'", false;
  return true;
}

bool parse_range_precision(const std::string& v, uint32_t& precision, uint32_t& step, std::string& error,
                           std::string* note) {
  step = 0;
  if (v == "rough" || v == "0") precision = 0;
  else if (v == "regular" || v == "1") precision = 1;
  else if (v == "detailed" || v == "2") precision = 2;
  else {
    char* end = nullptr;
    const double base = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || (step = gencode::range_step_for_base(base)) == 0)
      return error = "--range-precision wants rough, regular, detailed or a ratio above 1 (at most 256), not '" + v +
                     "'", false;
    precision = 0;
    if (note) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "--range-precision %s: range step %u/65536 octaves of G (shells of ratio %.6f in distance)",
                    v.c_str(), step, std::exp2(double(step) / 131072.0));
      *note = text;
    }
  }
  return true;
}

bool parse_range_kind(const std::string& v, gencode::RangeKind& kind, std::string& error) {
  if (v == "distance") kind = gencode::RangeKind::Distance;
  else if (v == "circumradius") kind = gencode::RangeKind::Circumradius;
  else return error = "--range wants distance or circumradius, not '" + v + "'", false;
  return true;
}

bool is_gltf_path(const std::string& path) {
  auto ends = [&](const char* s) {
    const std::string x = s;
    if (path.size() < x.size()) return false;
    for (size_t i = 0; i < x.size(); ++i)
      if (std::tolower(path[path.size() - x.size() + i]) != x[i]) return false;
    return true;
  };
  return ends(".gltf") || ends(".glb");
}

int run(int argc, char** argv) {
  const std::string command = argv[1];
  GltfArgs args;
  std::string error;
  if (!parse(argc, argv, command, args, error)) return usage(error);
  if (!args.note.empty() && !args.quiet) std::fprintf(stderr, "gencode: %s\n", args.note.c_str());
  const size_t want = command == "info" || command == "dump" ? 1 : 2;
  if (args.positional.size() != want)
    return usage(command + (want == 1 ? " takes one glTF file" : " takes IN and OUT (.gltf or .glb)"));
  const std::string& in = args.positional[0];
  if (!is_gltf_path(in) || (want == 2 && !is_gltf_path(args.positional[1])))
    return usage(command + " reads and writes .gltf or .glb files");
  tinygltf::Model model;
  Report report;
  if (!gltf_transcoder::load_model(in, model, error, report.warnings)) return fail(error);
  report.input_bytes = gltf_transcoder::asset_bytes(in);
  const bool tty = isatty(2) && !args.quiet;
  auto progress = [&](size_t done, size_t total) {
    if (!tty || total < 2) return;
    const int width = 30, filled = int(width * done / total);
    std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu primitives", filled, "##############################", width - filled, "",
                 done, total);
    if (done == total) std::fprintf(stderr, "\r%*s\r", width + 40, "");
    std::fflush(stderr);
  };
  bool ok = true;
  if (command == "compress") ok = gltf_transcoder::compress_model(model, args.options, report, error, progress);
  else if (command == "decompress" || command == "dump") ok = gltf_transcoder::decompress_model(model, report, error);
  else ok = gltf_transcoder::inspect_model(model, report, error);
  if (!ok) return fail(in + ": " + error);
  if (want == 2) {
    if (!gltf_transcoder::save_model(model, args.positional[1], in, error)) return fail(error);
    report.output_bytes = gltf_transcoder::asset_bytes(args.positional[1]);
  } else {
    report.output_bytes = report.input_bytes;
  }
  if (command == "dump") {
    dump_model(model);
  } else if (command == "info") {
    if (args.json) {
      std::printf("%s\n", report_json(report).dump(2).c_str());
    } else {
      std::printf("%s: %zu bytes, %zu primitive(s)\n", in.c_str(), report.input_bytes, report.primitives.size());
      for (const auto& p : report.primitives) {
        std::printf("  mesh %d primitive %d: %s, %zu vertices, %zu cells", p.mesh, p.primitive, p.mode.c_str(),
                    p.vertices, p.cells);
        if (!p.skipped.empty()) {
          std::printf(", %s\n", p.skipped.c_str());
          continue;
        }
        std::printf(", stream %zu bytes (%.2f bits/vertex; decoded %zu bytes)\n", p.stream_bytes,
                    p.vertices ? double(p.stream_bytes) * 8.0 / double(p.vertices) : 0.0, p.raw_bytes);
        for (const auto& s : p.sections) std::printf("    %-20s %zu bytes\n", s.name.c_str(), s.bytes);
      }
    }
  } else if (!args.quiet) {
    for (const std::string& w : report.warnings) std::fprintf(stderr, "gencode: warning: %s\n", w.c_str());
    for (const auto& p : report.primitives) print_primitive(p, command == "decompress");
    std::fprintf(stderr, "%s: %zu bytes -> %s: %zu bytes (%.3fx)\n", in.c_str(), report.input_bytes,
                 args.positional[1].c_str(), report.output_bytes,
                 report.input_bytes ? double(report.output_bytes) / double(report.input_bytes) : 0.0);
  }
  if (!args.report_path.empty() && !write_report(args.report_path, report, error)) return fail(error);
  return 0;
}

}  // namespace gltf_commands
