// decode_stream IN.gnc: a raw GEncode stream decoded with the library alone; prints each vertex
// as the conformance dumps do ("v", grid coordinates, positions in hexadecimal floating point).
#include <gencode.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: decode_stream IN.gnc\n"), 2;
  std::ifstream file(argv[1], std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  gencode::DecodedMesh mesh;
  const gencode::Status status = gencode::decode(bytes.data(), bytes.size(), mesh);  // default limits
  if (!status) return std::fprintf(stderr, "decode_stream: %s\n", status.message.c_str()), 1;
  const size_t d = mesh.info.grid.dimension;
  for (size_t v = 0; v < mesh.info.vertex_count; ++v) {
    std::printf("v");
    for (size_t a = 0; a < d; ++a) std::printf(" %u", mesh.grid_coords[v * d + a]);
    for (size_t a = 0; a < d; ++a) std::printf(" %a", double(mesh.positions[v * d + a]));
    std::printf("\n");
  }
  return 0;
}
