// The core module's stand-in for the mixed section's surface point decoder
// (codec/src/mixed/surface_points.cpp, format 0.9): streams with surface points are rare (vertices
// that no triangle uses but that lie on the surface), and the decoder's 900 bytes brotli would
// take the core module past its size goal. A stream with them fails here with a message
// src/gencode.js never shows: gc_decode (gencode_wasm.cpp) sends it to the full module first,
// from the stream info's surface point count.
#include "mixed/surface_points.h"

namespace gencode::mixed {

Status decode_surface_points(RangeDecoder&, const SurfaceFront&, const uint32_t*, size_t, uint32_t*) {
  return Status::failure("gencode-web core module: no surface point decoder (the full module has it)");
}

}  // namespace gencode::mixed
