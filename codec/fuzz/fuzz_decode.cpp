// libFuzzer target: any byte string given to the stream decoder must yield a decoded point set
// or a clear error, never a crash, a sanitizer report, a hang or a huge allocation.
#include <cstddef>
#include <cstdint>

#include "gencode.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gencode::Limits limits;
  limits.max_vertices = 1u << 16;  // keeps each run small; the limit logic is what is tested
  limits.max_cells = 1u << 12;
  limits.max_attribute_bytes = 1u << 24;
  gencode::DecodedMesh out;
  gencode::Status st = gencode::decode(data, size, out, limits);
  if (st) {
    // A success must be self-consistent.
    if (out.grid_coords.size() != out.info.vertex_count * out.info.grid.dimension) __builtin_trap();
    for (size_t i = 0; i < out.grid_coords.size(); ++i)
      if (out.grid_coords[i] > out.info.grid.extent[i % out.info.grid.dimension]) __builtin_trap();
    for (uint32_t v : out.cells)
      if (v >= out.info.vertex_count) __builtin_trap();
    if (out.attributes.size() != out.info.attributes.size()) __builtin_trap();
    for (size_t k = 0; k < out.attributes.size(); ++k)
      if (out.attributes[k].size() != out.info.attributes[k].output_bytes) __builtin_trap();
  } else if (st.message.empty()) {
    __builtin_trap();
  }
  return 0;
}
