// The WebAssembly module's C ABI: a thin wrapper over gencode::read_stream_info and
// gencode::decode_into (codec/include/gencode.h), for web/src/gencode.js. No embind, no
// exceptions, no file system: the module imports almost nothing, so the JS side instantiates it
// itself, the same way in browsers, workers and node.
//
// The caller copies a stream into the input buffer from gc_input and calls gc_decode, which
// reads the header once into a table of float64 words (layout below) and then, unless only the
// header is wanted, decodes every wanted output into buffers that stay valid until the next
// gc_input, which gives back everything a call allocated (arena.cpp). On failure it returns 0
// and gc_error() is the decoder's message.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "gencode.h"
#include "message.h"

// Defined by core_stubs.cpp in the core module (1), weak here for the full one.
extern "C" __attribute__((weak)) int gc_is_core() { return 0; }

void arena_reset();  // arena.cpp

namespace {
// The last refusal's message: not a std::string, whose buffer would be in the arena that the
// next call empties.
char g_error[1024];
double g_table[16 + 2 * gencode::kMaxDimension + 8 * 256];
double g_limits[6];
// gc_decode's output pointers: [0] positions [1] grid coordinates [2] cells [3 + k] attribute k.
void* g_outputs[3 + 256];
uint8_t* g_input = nullptr;

int fail(const std::string& message) {
  const size_t n = message.size() < sizeof g_error - 1 ? message.size() : sizeof g_error - 1;
  std::memcpy(g_error, message.data(), n);
  g_error[n] = 0;
  return 0;
}

gencode::Limits limits_from(const double* l) {
  gencode::Limits limits;
  if (l) {
    limits.max_vertices = uint64_t(l[0]);
    limits.max_dimension = uint32_t(l[1]);
    limits.max_vertices_per_byte = uint64_t(l[2]);
    limits.max_cells = uint64_t(l[3]);
    limits.max_cells_per_byte = uint64_t(l[4]);
    limits.max_attribute_bytes = uint64_t(l[5]);
  }
  return limits;
}

}  // namespace

extern "C" {

// The limits' 6 words (gencode::Limits' field order), written by the caller.
double* gc_limits() { return g_limits; }
const char* gc_error() { return g_error; }
double* gc_table() { return g_table; }
void** gc_outputs() { return g_outputs; }
uint32_t gc_version() { return gencode::kVersionMajor * 1000 + gencode::kVersionMinor; }
// The input buffer, for a stream of n bytes (and what follows it: gc_decode's ids); null when
// the memory cannot grow so far. It starts a call: everything the previous one allocated, its
// outputs too, is given back (arena.cpp).
uint8_t* gc_input(size_t n) {
  arena_reset();
  return g_input = static_cast<uint8_t*>(std::malloc(n ? n : 1));
}

// Reads the header and the section table, and fills a table of float64 words (every integer
// is exact):
//  [0] version_major  [1] version_minor  [2] flags  [3] vertex_count  [4] dimension  [5] bits
//  [6] step  [7] cell_size  [8] cell_count  [9] attribute count A  [10] header_bytes
//  [11] total_bytes  [12] what the core module does not decode (src/cpp/core_stubs.cpp): the
//  connectivity sections (the classic method's cells), plus 1 when the mixed section has surface
//  points  [13] 1 in the core module
//  [14] the outputs' address and [15] their bytes (one block, in the order of gc_outputs; set
//  by a decode)  [16 .. 16+D) origin  [16+D .. 16+2D) extent
//  then A records of 8 words: id kind components type normalized bits output_bytes section
// limits: null (the codec's defaults) or 6 words in gencode::Limits' field order. Then, unless
// want has bit 16 (the header only) or the core module meets what it does not decode (returns 2:
// the full module decodes it), decodes the stream (read once: not again by decode_into) into
// this module's output buffers, whose addresses it leaves in gc_outputs() (null: not wanted).
// want: 1 positions, 2 grid coordinates, 4 cells, 8 every attribute (else those whose id is one
// of the id_count float64 values at ids).
int gc_decode(size_t size, const double* limits, uint32_t want, const double* ids, uint32_t id_count) {
  const gencode::Limits l = limits_from(limits);
  gencode::StreamInfo info;
  gencode::Status st = gencode::read_stream_info(g_input, size, info, l);
  if (!st) return fail(st.message);
  const size_t count = 3 + info.attributes.size();
  if (count > 3 + 256) return fail("more than 256 attributes");
  const uint32_t d = info.grid.dimension;
  double* t = g_table;
  t[0] = info.version_major, t[1] = info.version_minor, t[2] = info.flags;
  t[3] = double(info.vertex_count), t[4] = d, t[5] = info.grid.bits, t[6] = info.grid.step;
  t[7] = info.cell_size, t[8] = double(info.cell_count), t[9] = double(info.attributes.size());
  t[10] = double(info.header_bytes), t[11] = double(info.total_bytes);
  t[12] = 0;
  for (const gencode::SectionInfo& s : info.sections) t[12] += s.type == uint32_t(gencode::SectionType::Connectivity);
  t[12] += info.surface_points > 0;
  t[13] = gc_is_core();
  for (uint32_t a = 0; a < d; ++a) {
    t[16 + a] = a < info.grid.origin.size() ? info.grid.origin[a] : 0.0;
    t[16 + d + a] = a < info.grid.extent.size() ? info.grid.extent[a] : 0.0;
  }
  double* r = t + 16 + 2 * d;
  for (const gencode::AttributeInfo& a : info.attributes) {
    r[0] = a.id, r[1] = double(uint32_t(a.kind)), r[2] = a.components, r[3] = double(uint32_t(a.type));
    r[4] = a.normalized ? 1 : 0, r[5] = a.bits, r[6] = double(a.output_bytes), r[7] = a.section;
    r += 8;
  }
  if (want & 16) return 1;
  if (t[12] > 0 && t[13] == 1) return 2;
  // Output k's bytes (8-byte aligned, for typed-array views of any type), or ~0 when it is not
  // wanted (wanted and empty, no vertices or no cells: an address all the same, an empty
  // array). Within the limits already; their sum is checked against the 32-bit address space.
  const auto bytes = [&](size_t k) -> uint64_t {
    const uint64_t values = info.vertex_count * d;
    if (k < 3)
      return k == 2 ? (want & 4 && info.cell_size ? (4 * info.cell_count * info.cell_size + 7) & ~7ull : ~0ull)
                    : (want & (k + 1) ? 8 * ((values + 1) / 2) : ~0ull);
    const gencode::AttributeInfo& a = info.attributes[k - 3];
    bool wanted = want & 8;
    for (uint32_t j = 0; j < id_count; ++j) wanted = wanted || ids[j] == a.id;
    return wanted ? (a.output_bytes + 7) & ~7ull : ~0ull;
  };
  uint64_t total = 0;
  for (size_t k = 0; k < count; ++k) total += bytes(k) + 1 ? bytes(k) : 0;
  uint8_t* base =
      total < (uint64_t(1) << 32) - (uint64_t(1) << 24) ? static_cast<uint8_t*>(std::malloc(size_t(total))) : nullptr;
  if (!base) return fail(gencode::failure({"cannot allocate ", total, " bytes of output"}).message);
  t[14] = double(reinterpret_cast<uintptr_t>(base)), t[15] = double(total);
  for (size_t k = 0; k < count; ++k) {
    const uint64_t n = bytes(k);
    g_outputs[k] = n + 1 ? base : nullptr;
    base += n + 1 ? n : 0;
  }
  gencode::DecodeTargets targets;
  targets.positions = static_cast<float*>(g_outputs[0]);
  targets.grid_coords = static_cast<uint32_t*>(g_outputs[1]);
  targets.cells = static_cast<uint32_t*>(g_outputs[2]);
  targets.attribute_outputs.assign(g_outputs + 3, g_outputs + count);
  st = gencode::decode_into(g_input, info, targets, l);
  if (!st) return fail(st.message);
  return 1;
}

}  // extern "C"
