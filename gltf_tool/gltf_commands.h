// The glTF commands of the gencode CLI (gencode compress | decompress | info on .gltf/.glb).
#pragma once

#include <cstdint>
#include <string>

namespace gltf_commands {

// Whether a path names a glTF file (.gltf or .glb, any case).
bool is_gltf_path(const std::string& path);

// The connectivity options' names, shared by `gencode encode` and `gencode compress`: --prior
// delaunay (4, the default), circumradius (1), distance (0), aspect (2) or volume (3);
// --range-precision rough, regular or detailed (also 0, 1, 2). False with a message otherwise.
bool parse_prior(const std::string& name, uint32_t& prior, std::string& error);
bool parse_range_precision(const std::string& name, uint32_t& precision, std::string& error);

// Runs argv[1] (compress, decompress or info) with its arguments; returns the exit status
// (0 done, 1 error, 2 usage error). Messages go to stderr, the info report to stdout.
int run(int argc, char** argv);

}  // namespace gltf_commands
