// The glTF commands of the gencode CLI (gencode compress | decompress | info | dump on .gltf and
// .glb): load, run the transcoder, save, report. False with the message on failure; the caller
// (cli/) parses the options, checks the usage and sets the exit status.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "gltf_transcoder.h"

namespace tinygltf {
class Model;
}

namespace gltf_commands {

// Whether a path names a glTF file (.gltf or .glb, any case).
bool is_gltf_path(const std::string& path);

// What a command prints besides its output file.
struct Output {
  bool quiet = false;       // no per-primitive lines, no progress bar
  std::string report_path;  // a JSON report, when not empty
};

// The work of compress and decompress on one file, nothing printed: load, transcode, save (the
// output's folder made first when `make_folder`, and only once the output is complete).
bool compress_file(const std::string& in, const std::string& out, const gltf_transcoder::CompressOptions& options,
                   gltf_transcoder::Report& report, std::string& error, const gltf_transcoder::Progress& progress = {},
                   bool make_folder = false);
bool decompress_file(const std::string& in, const std::string& out, gltf_transcoder::Report& report, std::string& error,
                     bool make_folder = false);
// The JSON form of a report (--report).
nlohmann::ordered_json report_json(const gltf_transcoder::Report& report);

// compress_file / decompress_file, then what was done printed unless quiet, and the report.
bool compress(const std::string& in, const std::string& out, const gltf_transcoder::CompressOptions& options,
              const Output& output, std::string& error);
bool decompress(const std::string& in, const std::string& out, const Output& output, std::string& error);
// Per primitive: vertices, cells, bytes per section (stdout; JSON with `json`).
bool info(const std::string& in, bool json, std::string& error);
// The plain model a compressed asset decodes to (for the canonical dump).
bool decoded_model(const std::string& in, tinygltf::Model& model, std::string& error);

}  // namespace gltf_commands
