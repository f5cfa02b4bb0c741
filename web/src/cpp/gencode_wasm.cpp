// The WebAssembly module's C ABI: a thin wrapper over gencode::read_stream_info and
// gencode::decode_into (codec/include/gencode.h), for web/src/gencode.js. No embind, no
// exceptions, no file system: the module imports almost nothing, so the JS side instantiates it
// itself, the same way in browsers, workers and node.
//
// The caller copies a stream into memory from gc_malloc, calls gc_info (which fills a table of
// float64 words, layout below), allocates the outputs it wants from the sizes in that table and
// calls gc_decode. On failure both return 0 and gc_error() is the decoder's message.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "gencode.h"

// Defined by classic_connectivity_stub.cpp in the core module (1), weak here for the full one.
extern "C" __attribute__((weak)) int gc_is_core() { return 0; }

namespace {
std::string g_error;
double g_table[16 + 2 * gencode::kMaxDimension + 8 * 256];
void* g_outputs[256];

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

void* gc_malloc(size_t n) { return std::malloc(n ? n : 1); }
void gc_free(void* p) { std::free(p); }
const char* gc_error() { return g_error.c_str(); }
double* gc_table() { return g_table; }
void** gc_outputs() { return g_outputs; }
uint32_t gc_version() { return gencode::kVersionMajor * 1000 + gencode::kVersionMinor; }

// Table layout (float64 words; every integer is exact):
//  [0] version_major  [1] version_minor  [2] flags  [3] vertex_count  [4] dimension  [5] bits
//  [6] step  [7] cell_size  [8] cell_count  [9] attribute count A  [10] header_bytes
//  [11] total_bytes  [12] connectivity sections (the classic method's cells, which the core
//  module does not decode: src/cpp/classic_connectivity_stub.cpp)  [13] 1 in the core module
//  [14..15] unused  [16 .. 16+D) origin  [16+D .. 16+2D) extent
//  then A records of 8 words: id kind components type normalized bits output_bytes section
// limits: null (the codec's defaults) or 6 words in gencode::Limits' field order.
int gc_info(const uint8_t* data, size_t size, const double* limits) {
  gencode::StreamInfo info;
  gencode::Status st = gencode::read_stream_info(data, size, info, limits_from(limits));
  if (!st) return g_error = st.message, 0;
  if (info.attributes.size() > 256) return g_error = "more than 256 attributes", 0;
  const uint32_t d = info.grid.dimension;
  double* t = g_table;
  t[0] = info.version_major, t[1] = info.version_minor, t[2] = info.flags;
  t[3] = double(info.vertex_count), t[4] = d, t[5] = info.grid.bits, t[6] = info.grid.step;
  t[7] = info.cell_size, t[8] = double(info.cell_count), t[9] = double(info.attributes.size());
  t[10] = double(info.header_bytes), t[11] = double(info.total_bytes);
  t[12] = 0;
  for (const gencode::SectionInfo& s : info.sections) t[12] += s.type == uint32_t(gencode::SectionType::Connectivity);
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
  return 1;
}

// Decodes into the given buffers (null = not wanted); gc_outputs()[0 .. attribute_count) are the
// attribute buffers, in the order of gc_info's records.
int gc_decode(const uint8_t* data, size_t size, float* positions, uint32_t* grid_coords, uint32_t* cells,
              uint32_t attribute_count, const double* limits) {
  gencode::DecodeTargets targets;
  targets.positions = positions;
  targets.grid_coords = grid_coords;
  targets.cells = cells;
  if (attribute_count > 256) attribute_count = 256;
  targets.attribute_outputs.assign(g_outputs, g_outputs + attribute_count);
  gencode::Status st = gencode::decode_into(data, size, targets, limits_from(limits));
  if (!st) return g_error = st.message, 0;
  return 1;
}

}  // extern "C"
