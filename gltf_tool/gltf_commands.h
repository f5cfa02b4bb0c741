// The glTF commands of the gencode CLI (gencode compress | decompress | info on .gltf/.glb).
#pragma once

#include <cstdint>
#include <string>

#include "gencode.h"

namespace gltf_commands {

// Whether a path names a glTF file (.gltf or .glb, any case).
bool is_gltf_path(const std::string& path);

// The connectivity options' names, shared by `gencode encode` and `gencode compress`: --prior
// delaunay (4, the default), circumradius (1), distance (0), aspect (2) or volume (3);
// --range-precision rough, regular or detailed (also 0, 1, 2), or a number above 1 (other than
// the whole numbers 0, 1, 2, which keep their meanings; "2.0" is a number): the ratio of the
// range shells in distance, mapped to the nearest step (gencode::range_step_for_base), and
// `note`, when given, says which step and exact ratio it took; --range distance (the default)
// or circumradius. False with a message otherwise.
bool parse_prior(const std::string& name, gencode::Prior& prior, std::string& error);
bool parse_range_precision(const std::string& name, uint32_t& precision, uint32_t& step, std::string& error,
                           std::string* note = nullptr);
bool parse_range_kind(const std::string& name, gencode::RangeKind& kind, std::string& error);

// Runs argv[1] (compress, decompress or info) with its arguments; returns the exit status
// (0 done, 1 error, 2 usage error). Messages go to stderr, the info report to stdout.
int run(int argc, char** argv);

}  // namespace gltf_commands
