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
};

struct Report {
  std::vector<PrimitiveReport> primitives;
  size_t input_bytes = 0, output_bytes = 0;  // whole files, with their .bin buffers
  std::vector<std::string> warnings;
};

// The codec's component type of a glTF componentType; false (and `out` unchanged) for one the
// codec has no type for.
bool to_codec_type(int component_type, gencode::ComponentType& out);

// Called with (primitives done, primitives in all) during long work.
using Progress = std::function<void(size_t, size_t)>;

// In-memory forms, for tests and embedding.
bool compress_model(tinygltf::Model& model, const CompressOptions& options, Report& report, std::string& error,
                    const Progress& progress = {});
bool decompress_model(tinygltf::Model& model, Report& report, std::string& error);
// Fills the report from a compressed model without changing it (gencode info).
bool inspect_model(const tinygltf::Model& model, Report& report, std::string& error);

// File forms: .gltf (buffers external or as data URIs) or .glb in, .gltf (with a .bin beside it)
// or .glb out, chosen by the output's extension.
bool load_model(const std::string& path, tinygltf::Model& model, std::string& error,
                std::vector<std::string>& warnings);
bool save_model(const tinygltf::Model& model, const std::string& path, const std::string& input_path,
                std::string& error);
// The bytes of a glTF file and its external buffers (what "size" means in reports).
size_t asset_bytes(const std::string& path);

}  // namespace gltf_transcoder
