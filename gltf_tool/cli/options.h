// The one option parser of the tools: `gencode` (encode, decode, info, dump, compress,
// decompress) and the benches. Every option is one row of a table in options.cpp (its
// spellings, the commands that take it, whether it takes a value, what it sets), so an option
// has one name, one range and one message wherever it is taken; a new option is a new row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gencode.h"
#include "gltf_transcoder.h"

namespace cli {

enum class Command : uint32_t {
  Encode,
  Decode,
  Info,
  Dump,  // raw streams and mesh files (info and dump also take glTF)
  Compress,
  Decompress,  // glTF
  Bench,
  GltfBench,
  AttributeBench,
};

const char* command_name(Command command);

struct Options {
  std::vector<std::string> positional;
  gencode::EncodeOptions encode;              // encode and gencode_bench: 12 position bits by default
  gltf_transcoder::CompressOptions compress;  // compress and the attribute bench: 14 by default
  bool json = false, quiet = false, verify = false, help = false;
  std::string report_path;
  unsigned jobs = 1;  // compress and decompress: threads (files of a batch, primitives of a file)
  std::string note;   // which range step a numeric --range-precision took, to print unless quiet
  // The benches.
  int repeats = 5, cl = 10;  // timing repeats; Draco's compression level
  bool no_draco = false;     // gencode_bench --mesh: GEncode alone (the scaling runs: Draco's side is slow at 10^7)
  bool mesh = false;         // gencode_bench: whole meshes against Draco's edgebreaker
  std::vector<size_t> synthetic, synthetic_meshes;
  std::string draco_transcoder = "draco_transcoder";
};

// The codec options a command's --bits, --prior, ... set: compress's own (positions 14 bits by
// default, as Draco's -qp) or encode's (12).
gencode::EncodeOptions& encode_options(Options& options, Command command);

// Parses argv[first..argc) for `command` into `options`; false with the message otherwise (a
// usage error: exit status 2).
bool parse_options(int argc, char** argv, int first, Command command, Options& options, std::string& error);

// The connectivity options' names: --prior delaunay (the default), circumradius, distance,
// aspect or volume (also their numbers 0..4); --range-precision rough, regular or detailed
// (also 0, 1, 2), or a number above 1 (other than the whole numbers 0, 1, 2, which keep their
// meanings; "2.0" is a number): the ratio of the range shells in distance, mapped to the
// nearest step (gencode::range_step_for_base), and `note`, when given, says which step and
// exact ratio it took; --range distance (the default) or circumradius.
bool parse_prior(const std::string& name, gencode::Prior& prior, std::string& error);
// --method auto (the default: per mesh, the smaller stream), classic or mixed.
bool parse_method(const std::string& name, gencode::Method& method, std::string& error);
const char* method_name(gencode::Method method);
bool parse_range_precision(const std::string& name, uint32_t& precision, uint32_t& step, std::string& error,
                           std::string* note = nullptr);
bool parse_range_kind(const std::string& name, gencode::RangeKind& kind, std::string& error);

}  // namespace cli
