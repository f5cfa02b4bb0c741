// decode_gltf IN.glb OUT.glb: what an engine does with a compressed asset: load it, decode every
// EXT_gencode_compression primitive in place, use the plain model (here: write it out, so that
// the test can compare it with the conformance dump).
// The engine's own tinygltf (the binding does not carry one), with its default image callbacks,
// which the binding's loader and writer objects refer to.
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>

#include <gencode/gltf_transcoder.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: decode_gltf IN.glb OUT.glb\n"), 2;
  tinygltf::Model model;
  std::string error;
  std::vector<std::string> warnings;
  // load_model: tinygltf's loader, with what compressed assets need (an indices accessor without
  // a bufferView; EXT_meshopt_compression views). A model loaded otherwise decodes the same.
  gltf_transcoder::Report report;
  if (!gltf_transcoder::load_model(argv[1], model, error, warnings) ||
      !gltf_transcoder::decompress_model(model, report, error))
    return std::fprintf(stderr, "decode_gltf: %s\n", error.c_str()), 1;
  for (const gltf_transcoder::PrimitiveReport& p : report.primitives)
    std::printf("mesh %d primitive %d: %zu vertices, %zu cells\n", p.mesh, p.primitive, p.vertices, p.cells);
  for (const tinygltf::Accessor& a : model.accessors)
    if (a.bufferView < 0 && !a.sparse.isSparse)
      return std::fprintf(stderr, "decode_gltf: an accessor without data\n"), 1;
  if (!gltf_transcoder::save_model(model, argv[2], argv[1], error))
    return std::fprintf(stderr, "decode_gltf: %s\n", error.c_str()), 1;
  return 0;
}
