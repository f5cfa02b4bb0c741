// The core module's stand-ins for what it leaves to the full module (web/CMakeLists.txt,
// gencode_core.wasm): the classic method's connectivity decoder (codec/src/connectivity/coder.cpp,
// and the exact predicates only it uses), and the mixed section's surface point decoder
// (codec/src/mixed/surface_points.cpp, format 0.9: rare streams, 900 bytes brotli). gc_decode
// (gencode_wasm.cpp) counts both kinds of stream in the stream info and returns 2 before
// decoding, so src/gencode.js decodes them again in the full module; these refusals are for a
// caller that decodes anyway.
#include "connectivity/coder.h"
#include "mixed/surface_points.h"

extern "C" int gc_is_core() { return 1; }

namespace gencode {

namespace {
Status not_in_core() { return Status::failure("gencode-web core module: the full module decodes this stream"); }
}  // namespace

Status connectivity_decode(const Quantization&, const uint32_t*, size_t, const uint8_t*, size_t, const Limits&,
                           uint32_t&, std::vector<uint32_t>& cells) {
  cells.clear();
  return not_in_core();
}

Status connectivity_decode(const Quantization&, const uint32_t*, size_t, const uint8_t*, size_t, const Limits&,
                           uint32_t&, uint32_t*, size_t) {
  return not_in_core();
}

Status mixed::decode_surface_points(RangeDecoder&, const SurfaceFront&, const uint32_t*, size_t, uint32_t*) {
  return not_in_core();
}

}  // namespace gencode
