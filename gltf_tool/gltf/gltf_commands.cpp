// The glTF commands of the gencode CLI: compress, decompress, info, and the decoded model that
// dump prints. Usage errors are the caller's (cli/); these report what was done.
#include "gltf_commands.h"

#include <tiny_gltf.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <new>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "atomic_file.h"
#include "gltf_transcoder.h"

namespace gltf_commands {

using gltf_transcoder::Report;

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
    if (!p.method.empty()) e["method"] = p.method;
    e["vertices"] = p.vertices;
    e["cells"] = p.cells;
    if (!p.skipped.empty()) e["skipped"] = p.skipped;
    if (!p.input_compression.empty()) {
      e["input_compression"] = p.input_compression;
      e["input_compressed_bytes"] = p.input_compressed_bytes;
    }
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

namespace {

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
  const std::string text = report_json(report).dump(2) + "\n";
  return gencode::io::write_file_atomically(path, text.data(), text.size(), error);
}

// A progress bar on a terminal, for assets of several primitives.
gltf_transcoder::Progress progress_bar(bool quiet) {
  const bool tty = isatty(2) && !quiet;
  return [tty](size_t done, size_t total) {
    if (!tty || total < 2) return;
    const int width = 30, filled = int(width * done / total);
    std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu primitives", filled, "##############################", width - filled, "",
                 done, total);
    if (done == total) std::fprintf(stderr, "\r%*s\r", width + 40, "");
    std::fflush(stderr);
  };
}

// Prints what was done unless quiet, and writes the JSON report when asked for one.
bool print_report(const std::string& in, const std::string& out, bool decoding, const Output& output,
                  const Report& report, std::string& error) {
  if (!output.quiet) {
    for (const std::string& w : report.warnings) std::fprintf(stderr, "gencode: warning: %s\n", w.c_str());
    for (const auto& p : report.primitives) print_primitive(p, decoding);
    std::fprintf(stderr, "%s: %zu bytes -> %s: %zu bytes (%.3fx)\n", in.c_str(), report.input_bytes, out.c_str(),
                 report.output_bytes,
                 report.input_bytes ? double(report.output_bytes) / double(report.input_bytes) : 0.0);
  }
  return output.report_path.empty() || write_report(output.report_path, report, error);
}

// Writes OUT (its folder made first when asked) and notes its size.
bool save(const tinygltf::Model& model, const std::string& in, const std::string& out, bool make_folder, Report& report,
          std::string& error) {
  if (make_folder) {
    std::error_code ec;
    const std::filesystem::path folder = std::filesystem::path(out).parent_path();
    if (!folder.empty()) std::filesystem::create_directories(folder, ec);
    if (ec) return error = folder.string() + ": cannot create it: " + ec.message(), false;
  }
  if (!gltf_transcoder::save_model(model, out, in, error)) return false;
  report.output_bytes = gltf_transcoder::asset_bytes(out);
  return true;
}

// Loads IN; the report starts with its size and the loader's warnings.
bool load(const std::string& in, tinygltf::Model& model, Report& report, std::string& error) {
  if (!gltf_transcoder::load_model(in, model, error, report.warnings, &report.decoded_on_load)) return false;
  report.input_bytes = gltf_transcoder::asset_bytes(in);
  return true;
}

// Runs one file's work; a hostile file can ask for more memory than there is (an accessor
// without data may declare any count), which fails that file with a message rather than ending
// the program, so that a batch goes on with the other files.
template <class Work>
bool out_of_memory_is_an_error(const std::string& in, std::string& error, Work work) {
  try {
    return work();
  } catch (const std::bad_alloc&) {
    return error = in + ": out of memory", false;
  }
}

}  // namespace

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

bool compress_file(const std::string& in, const std::string& out, const gltf_transcoder::CompressOptions& options,
                   Report& report, std::string& error, const gltf_transcoder::Progress& progress, bool make_folder) {
  return out_of_memory_is_an_error(in, error, [&] {
    tinygltf::Model model;
    if (!load(in, model, report, error)) return false;
    if (!gltf_transcoder::compress_model(model, options, report, error, progress))
      return error = in + ": " + error, false;
    if (!save(model, in, out, make_folder, report, error)) return false;
    const std::string larger = gltf_transcoder::larger_output_warning(report);
    if (!larger.empty()) report.warnings.push_back(larger);
    return true;
  });
}

bool decompress_file(const std::string& in, const std::string& out, Report& report, std::string& error,
                     bool make_folder) {
  return out_of_memory_is_an_error(in, error, [&] {
    tinygltf::Model model;
    if (!load(in, model, report, error)) return false;
    if (!gltf_transcoder::decompress_model(model, report, error)) return error = in + ": " + error, false;
    return save(model, in, out, make_folder, report, error);
  });
}

bool compress(const std::string& in, const std::string& out, const gltf_transcoder::CompressOptions& options,
              const Output& output, std::string& error) {
  Report report;
  return compress_file(in, out, options, report, error, progress_bar(output.quiet)) &&
         print_report(in, out, false, output, report, error);
}

bool decompress(const std::string& in, const std::string& out, const Output& output, std::string& error) {
  Report report;
  return decompress_file(in, out, report, error) && print_report(in, out, true, output, report, error);
}

bool decoded_model(const std::string& in, tinygltf::Model& model, std::string& error) {
  return out_of_memory_is_an_error(in, error, [&] {
    Report report;
    if (!load(in, model, report, error)) return false;
    if (!gltf_transcoder::decompress_model(model, report, error)) return error = in + ": " + error, false;
    return true;
  });
}

bool info(const std::string& in, bool json, std::string& error) {
  tinygltf::Model model;
  Report report;
  if (!load(in, model, report, error)) return false;
  if (!gltf_transcoder::inspect_model(model, report, error)) return error = in + ": " + error, false;
  report.output_bytes = report.input_bytes;
  if (json) {
    std::printf("%s\n", report_json(report).dump(2).c_str());
    return true;
  }
  std::printf("%s: %zu bytes, %zu primitive(s)\n", in.c_str(), report.input_bytes, report.primitives.size());
  for (const auto& p : report.primitives) {
    std::printf("  mesh %d primitive %d: %s, %zu vertices, %zu cells", p.mesh, p.primitive, p.mode.c_str(), p.vertices,
                p.cells);
    if (!p.skipped.empty()) {
      std::printf(", %s\n", p.skipped.c_str());
      continue;
    }
    std::printf(", %s method, stream %zu bytes (%.2f bits/vertex; decoded %zu bytes)\n", p.method.c_str(),
                p.stream_bytes, p.vertices ? double(p.stream_bytes) * 8.0 / double(p.vertices) : 0.0, p.raw_bytes);
    for (const auto& s : p.sections) std::printf("    %-20s %zu bytes\n", s.name.c_str(), s.bytes);
  }
  return true;
}

}  // namespace gltf_commands
