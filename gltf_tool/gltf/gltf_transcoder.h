// The glTF transcoder: EXT_gencode_compression (extension_spec/README.md) over tinygltf models.
//
// compress: every mesh primitive (TRIANGLES, strips and fans as triangles; LINES, strips and
// loops as lines; POINTS) becomes one GEncode stream in a buffer view of its own; its accessors
// keep count, componentType, type and normalized but lose their bufferView. Everything that is
// not mesh data (scene graph, materials, textures, images, skins, animations, cameras, extras,
// other extensions) is kept. KHR_draco_mesh_compression input is decoded first (libdraco,
// through tinygltf). decompress: the reverse, a plain glTF 2.0 asset.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gencode.h"

namespace tinygltf {
class Model;
}

namespace gltf_transcoder {

class TaskPool;

constexpr const char* kExtensionName = "EXT_gencode_compression";

struct CompressOptions {
  // The codec's options, as for `gencode encode`: encode.bits are the position bits (-qp, 14 by
  // default), encode.connectivity the connectivity options; the grid is set per primitive.
  gencode::EncodeOptions encode{14};
  // The attributes' quantisation bits, with Draco's meanings (-qn -qt -qc -qtg -qw -qg).
  uint32_t normal_bits = 10, texcoord_bits = 12, color_bits = 8, tangent_bits = 10, weight_bits = 8, generic_bits = 12;
  // One position grid for the whole asset (the default: meshes that touch keep bit-identical
  // shared positions), or one per primitive (finer for small parts of a large scene).
  bool per_primitive_grid = false;
  // Keep an uncompressed copy of the decoded data in a separate buffer; the extension is then
  // only in extensionsUsed, so loaders without it still show the asset.
  bool fallback = false;
  // Input already on an integer grid (KHR_mesh_quantization: 8- or 16-bit positions, normalised
  // integer attributes) is coded losslessly on that grid, at its own bits, and decompresses to
  // its own component types; positions then get a grid of their own (not the asset's).
  bool keep_quantization = false;
  // The primitives are read, encoded and checked on this pool when given (not owned), and the
  // independent parts of each primitive's encode (EncodeOptions::parallel_for) with them; one
  // at a time otherwise. The output is the same byte for byte.
  TaskPool* pool = nullptr;
};

struct SectionBytes {
  std::string name;  // "geometry", "connectivity", or the attribute's semantic
  size_t bytes = 0;
};

struct PrimitiveReport {
  int mesh = 0, primitive = 0;
  std::string mode;    // "triangles", "lines", "points"
  std::string method;  // how positions and cells were coded: "classic" or "mixed"
  size_t vertices = 0, cells = 0;
  size_t raw_bytes = 0;     // the primitive's accessor data before compression
  size_t stream_bytes = 0;  // its GEncode stream
  std::vector<SectionBytes> sections;
  std::string skipped;  // why it was left uncompressed, when it was
  // compress: the extension the primitive came compressed with (KHR_draco_mesh_compression,
  // EXT_gencode_compression), and its compressed bytes there; empty and 0 otherwise.
  std::string input_compression;
  size_t input_compressed_bytes = 0;
};

struct Report {
  std::vector<PrimitiveReport> primitives;
  size_t input_bytes = 0, output_bytes = 0;  // whole files, with their .bin buffers
  std::vector<std::string> warnings;
  // Compression extensions of the whole input that the loader decoded (EXT_meshopt_compression).
  std::vector<std::string> decoded_on_load;
  size_t fallback_bytes = 0;  // compress --fallback: the uncompressed copy's bytes
};

// The codec's component type of a glTF componentType; false (and `out` unchanged) for one the
// codec has no type for.
bool to_codec_type(int component_type, gencode::ComponentType& out);

// Called with (primitives done, primitives in all) during long work.
using Progress = std::function<void(size_t, size_t)>;

// In-memory forms, for tests and embedding. compress_model takes plain, Draco-compressed and
// EXT_gencode_compression input (decoded first, then coded at the given settings).
bool compress_model(tinygltf::Model& model, const CompressOptions& options, Report& report, std::string& error,
                    const Progress& progress = {});
bool decompress_model(tinygltf::Model& model, Report& report, std::string& error);
// Fills the report from a compressed model without changing it (gencode info).
bool inspect_model(const tinygltf::Model& model, Report& report, std::string& error);

// File forms: .gltf (buffers external or as data URIs) or .glb in, .gltf (with a .bin beside it)
// or .glb out, chosen by the output's extension.
// `decoded`, when given, gets the names of compression extensions decoded while loading.
bool load_model(const std::string& path, tinygltf::Model& model, std::string& error, std::vector<std::string>& warnings,
                std::vector<std::string>* decoded = nullptr);
// When a compressed asset is larger than its input: a warning that says which primitives and why
// (left as they were, compressed input smaller than the stream, tiny primitives, the fallback
// copy); empty when the output is not larger.
std::string larger_output_warning(const Report& report);
bool save_model(const tinygltf::Model& model, const std::string& path, const std::string& input_path,
                std::string& error);
// The bytes of a glTF file and its external buffers (what "size" means in reports).
size_t asset_bytes(const std::string& path);

}  // namespace gltf_transcoder
