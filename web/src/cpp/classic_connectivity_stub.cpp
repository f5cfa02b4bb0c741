// The core module's stand-in for the classic method's connectivity decoder
// (codec/src/connectivity/coder.cpp): the core module (web/CMakeLists.txt, gencode_core.wasm)
// links every codec source but that decoder and the exact predicates only it uses, and these
// definitions take its place, so that a stream with a connectivity section fails with a
// message that src/gencode.js recognises, and decodes again in the full module.
#include "connectivity/coder.h"

extern "C" int gc_is_core() { return 1; }

namespace gencode {

namespace {
Status not_in_core() {
  return Status::failure("gencode-web core module: no classic connectivity decoder (the full module has it)");
}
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

}  // namespace gencode
