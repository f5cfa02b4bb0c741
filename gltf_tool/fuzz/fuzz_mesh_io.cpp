// libFuzzer target for the mesh file readers: the first byte picks the format, the rest is the
// file. Any input must give a mesh that passes validate_mesh, or an error with a message.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* formats[] = {"obj", "off", "ply", "node", "mesh"};
  const char* format = formats[data[0] % 5];
  const std::string_view file(reinterpret_cast<const char*>(data + 1), size - 1);
  gencode::io::Mesh mesh;
  std::string error;
  if (gencode::io::read_mesh_from_memory(file, format, "fuzz", mesh, error)) {
    std::string why;
    if (!gencode::io::validate_mesh(mesh, why)) __builtin_trap();
  } else if (error.empty()) {
    __builtin_trap();
  }
  return 0;
}
