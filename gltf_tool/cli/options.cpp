#include "options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cli {
namespace {

constexpr uint32_t bit(Command c) { return uint32_t(1) << uint32_t(c); }

// Which commands take an option.
constexpr uint32_t kEncode = bit(Command::Encode), kCompress = bit(Command::Compress), kBench = bit(Command::Bench),
                   kInfo = bit(Command::Info), kGltfBench = bit(Command::GltfBench),
                   kAttributeBench = bit(Command::AttributeBench);
constexpr uint32_t kConnectivity = kEncode | kCompress | kBench;  // the connectivity options
constexpr uint32_t kAll = ~uint32_t(0);

bool whole_number(const std::string& name, const std::string& v, long lo, long hi, long& out, std::string& error) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < lo || n > hi)
    return error = name + " wants a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", not '" +
                   v + "'",
           false;
  out = n;
  return true;
}

// A quantisation width: 1..30 (normals and tangents 2..30, a sign and an angle at least).
bool bits_value(const std::string& name, const std::string& v, uint32_t lo, uint32_t& out, std::string& error) {
  long n;
  if (!whole_number(name, v, long(lo), long(gencode::kMaxBits), n, error)) return false;
  out = uint32_t(n);
  return true;
}

struct Context {
  Options& o;
  Command command;
  const std::string& name;   // as spelled on the command line
  const std::string& value;  // empty for a flag
  std::string& error;
  gencode::EncodeOptions& encode() { return encode_options(o, command); }
};

using gltf_transcoder::CompressOptions;

// The apply function of an attribute's bits (compress): the field and the least width.
template <uint32_t CompressOptions::*field, uint32_t lo>
bool attribute_bits(Context& c) {
  return bits_value(c.name, c.value, lo, c.o.compress.*field, c.error);
}

struct OptionRow {
  const char* names[3];  // our spelling first, then the others (Draco's where it has one)
  uint32_t commands;
  bool takes_value;
  bool (*apply)(Context&);
};

const OptionRow kOptions[] =
    {
        // The codec's options.
        {{"--bits", "--position-bits", "-qp"},
         kConnectivity | kAttributeBench,
         true,
         [](Context& c) { return bits_value(c.name, c.value, 1, c.encode().bits, c.error); }},
        {{"--context-levels"},
         kEncode | kBench,
         true,
         [](Context& c) {
  long n;
  if (!whole_number(c.name, c.value, 0, 255, n, c.error)) return false;
  c.encode().context_levels = uint32_t(n);
  return true;
         }},
        {{"--method"},
         kConnectivity,
         true,
         [](Context& c) { return parse_method(c.value, c.encode().method, c.error); }},
        {{"--prior"},
         kConnectivity,
         true,
         [](Context& c) { return parse_prior(c.value, c.encode().connectivity.prior, c.error); }},
        {{"--range"},
         kConnectivity,
         true,
         [](Context& c) { return parse_range_kind(c.value, c.encode().connectivity.range_kind, c.error); }},
        {{"--range-precision"},
         kConnectivity,
         true,
         [](Context& c) {
  gencode::ConnectivityOptions& k = c.encode().connectivity;
  return parse_range_precision(c.value, k.range_precision, k.range_step, c.error, &c.o.note);
         }},
                {{"--weld"}, kConnectivity, false, [](Context& c) { return c.encode().weld = true; }},
                // The stream's integrity check (a checksum section, on by default): 6 bytes per stream.
    {{"--no-checksum"}, kConnectivity, false, [](Context& c) { return c.encode().checksum = false, true; }},
                // Streams as format 0.5 wrote them: grids in binary64 (16 bytes more per stream), the mixed
    // method's residuals in the frame and on the normal's contexts; 0.5 decoders read them, and
    // the conformance generators use it for their older fixtures.
    {{"--binary64-grids"},
     kConnectivity,
     false,
     [](Context& c) {
  gencode::EncodeOptions& e = c.encode();
  return e.binary32_grids = e.axis_residuals = e.magnitude_contexts = e.surface_points = false, true;
     }},
    // Streams for 0.6 decoders: the mixed method's residuals in the frame only (0.7 adds axes),
    // on the normal's contexts (0.8 adds magnitudes), leftover points by the kd-tree (0.9).
    {{"--no-axis-residuals"},
     kConnectivity,
     false,
     [](Context& c) {
  gencode::EncodeOptions& e = c.encode();
  return e.axis_residuals = e.magnitude_contexts = e.surface_points = false, true;
     }},
    // Streams for 0.7 decoders: the mixed method's residuals on the normal's contexts only.
    {{"--no-magnitude-contexts"},
     kConnectivity,
     false,
     [](Context& c) { return c.encode().magnitude_contexts = c.encode().surface_points = false, true; }},
    // Streams for 0.8 decoders: every leftover point by the kd-tree.
    {{"--no-surface-points"}, kConnectivity, false, [](Context& c) { return c.encode().surface_points = false, true; }},
    // glTF: the attributes' bits, with Draco's meanings and spellings.
    {{"--normal-bits", "-qn"}, kCompress, true, attribute_bits<&CompressOptions::normal_bits, 2>},
    {{"--texcoord-bits", "-qt"}, kCompress, true, attribute_bits<&CompressOptions::texcoord_bits, 1>},
    {{"--color-bits", "-qc"}, kCompress, true, attribute_bits<&CompressOptions::color_bits, 1>},
    {{"--tangent-bits", "-qtg"}, kCompress, true, attribute_bits<&CompressOptions::tangent_bits, 2>},
    {{"--weight-bits", "-qw"}, kCompress, true, attribute_bits<&CompressOptions::weight_bits, 1>},
    {{"--generic-bits", "-qg"}, kCompress, true, attribute_bits<&CompressOptions::generic_bits, 1>},
    {{"--per-primitive-grid"}, kCompress, false, [](Context& c) { return c.o.compress.per_primitive_grid = true; }},
    {{"--fallback"}, kCompress, false, [](Context& c) { return c.o.compress.fallback = true; }},
    {{"--keep-quantization"}, kCompress, false, [](Context& c) { return c.o.compress.keep_quantization = true; }},
    {{"--report"},
     kCompress | bit(Command::Decompress),
     true,
     [](Context& c) { return c.o.report_path = c.value, true; }},
    {{"--jobs", "-j"},
     kCompress | bit(Command::Decompress),
     true,
     [](Context& c) {
  long n;
  return whole_number(c.name, c.value, 1, 256, n, c.error) && (c.o.jobs = unsigned(n), true);
     }},
    // Output and checking.
    {{"--verify"}, kEncode, false, [](Context& c) { return c.o.verify = true; }},
    {{"--json"}, kInfo | kBench | kGltfBench, false, [](Context& c) { return c.o.json = true; }},
    {{"--quiet", "-q"}, kAll, false, [](Context& c) { return c.o.quiet = true; }},
    {{"--help", "-h"}, kBench | kGltfBench | kAttributeBench, false, [](Context& c) { return c.o.help = true; }},
    // The benches.
    {{"--repeats"},
     kBench,
     true,
     [](Context& c) {
  long n;
  return whole_number(c.name, c.value, 1, 1000, n, c.error) && (c.o.repeats = int(n), true);
     }},
    {{"--cl"},
     kBench | kAttributeBench,
     true,
     [](Context& c) {
  long n;
  return whole_number(c.name, c.value, 0, 10, n, c.error) && (c.o.cl = int(n), true);
     }},
    {{"--mesh"}, kBench, false, [](Context& c) { return c.o.mesh = true; }},
    {{"--no-draco"}, kBench, false, [](Context& c) { return c.o.no_draco = true; }},
    {{"--synthetic"},
     kBench,
     true,
     [](Context& c) {
  long n;
  return whole_number(c.name, c.value, 1, 100000000, n, c.error) && (c.o.synthetic.push_back(size_t(n)), true);
     }},
    {{"--synthetic-mesh"},
     kBench,
     true,  // implies --mesh
     [](Context& c) {
  long n;
  if (!whole_number(c.name, c.value, 2, 100000000, n, c.error)) return false;
  c.o.synthetic_meshes.push_back(size_t(n));
  return c.o.mesh = true;
     }},
    {{"--draco-transcoder"}, kGltfBench, true, [](Context& c) { return c.o.draco_transcoder = c.value, true; }},
    };

const OptionRow* find_option(const std::string& name) {
  for (const OptionRow& row : kOptions)
    for (const char* n : row.names)
      if (n && name == n) return &row;
  return nullptr;
}

}  // namespace

const char* command_name(Command command) {
  switch (command) {
    case Command::Encode: return "encode";
    case Command::Decode: return "decode";
    case Command::Info: return "info";
    case Command::Dump: return "dump";
    case Command::Compress: return "compress";
    case Command::Decompress: return "decompress";
    case Command::Bench: return "gencode_bench";
    case Command::GltfBench: return "gencode_gltf_bench";
    case Command::AttributeBench: return "gencode_attribute_bench";
  }
  return "?";
}

gencode::EncodeOptions& encode_options(Options& options, Command command) {
  return command == Command::Compress || command == Command::AttributeBench ? options.compress.encode : options.encode;
}

bool parse_options(int argc, char** argv, int first, Command command, Options& options, std::string& error) {
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    const OptionRow* row = find_option(a);
    if (!row) {
      if (a.size() > 1 && a[0] == '-') return error = "unknown option '" + a + "'", false;
      options.positional.push_back(a);
      continue;
    }
    if (!(row->commands & bit(command))) return error = a + " is not an option of " + command_name(command), false;
    if (row->takes_value && i + 1 >= argc) return error = a + " needs a value", false;
    const std::string value = row->takes_value ? argv[++i] : std::string();
    Context context{options, command, a, value, error};
    if (!row->apply(context)) return false;
  }
  return true;
}

bool parse_method(const std::string& v, gencode::Method& method, std::string& error) {
  if (v == "auto") method = gencode::Method::Auto;
  else if (v == "classic") method = gencode::Method::Classic;
  else if (v == "mixed") method = gencode::Method::Mixed;
  else return error = "--method wants auto, classic or mixed, not '" + v + "'", false;
  return true;
}

const char* method_name(gencode::Method method) {
  switch (method) {
    case gencode::Method::Auto: return "auto";
    case gencode::Method::Classic: return "classic";
    case gencode::Method::Mixed: return "mixed";
  }
  return "?";
}

bool parse_prior(const std::string& v, gencode::Prior& prior, std::string& error) {
  if (v == "delaunay" || v == "4") prior = gencode::Prior::Delaunay;
  else if (v == "circumradius" || v == "1") prior = gencode::Prior::Circumradius;
  else if (v == "distance" || v == "0") prior = gencode::Prior::Distance;
  else if (v == "aspect" || v == "2") prior = gencode::Prior::AspectRatio;
  else if (v == "volume" || v == "3") prior = gencode::Prior::Volume;
  else
    return error = "--prior wants delaunay, circumradius, distance, aspect or volume (or 0..4), not '" + v + "'", false;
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
      return error =
                 "--range-precision wants rough, regular, detailed or a ratio above 1 (at most 256), not '" + v + "'",
             false;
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

}  // namespace cli
