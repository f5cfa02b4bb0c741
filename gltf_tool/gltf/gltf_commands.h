// The glTF commands of the gencode CLI (gencode compress | decompress | info | dump on .gltf and
// .glb): load, run the transcoder, save, report. False with the message on failure; the caller
// (cli/) parses the options, checks the usage and sets the exit status.
#pragma once

#include <string>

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

bool compress(const std::string& in, const std::string& out, const gltf_transcoder::CompressOptions& options,
              const Output& output, std::string& error);
bool decompress(const std::string& in, const std::string& out, const Output& output, std::string& error);
// Per primitive: vertices, cells, bytes per section (stdout; JSON with `json`).
bool info(const std::string& in, bool json, std::string& error);
// The plain model a compressed asset decodes to (for the canonical dump).
bool decoded_model(const std::string& in, tinygltf::Model& model, std::string& error);

}  // namespace gltf_commands
