// The glTF commands of the gencode CLI (gencode compress | decompress | info on .gltf/.glb).
#pragma once

#include <string>

namespace gltf_commands {

// Whether a path names a glTF file (.gltf or .glb, any case).
bool is_gltf_path(const std::string& path);

// Runs argv[1] (compress, decompress or info) with its arguments; returns the exit status
// (0 done, 1 error, 2 usage error). Messages go to stderr, the info report to stdout.
int run(int argc, char** argv);

}  // namespace gltf_commands
