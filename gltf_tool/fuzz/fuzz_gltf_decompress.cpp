// libFuzzer target for the glTF binding's decoder side: a primitive using EXT_gencode_compression
// whose accessors, mode, attribute ids and stream come from the fuzzer, decoded with
// gltf_transcoder::decompress_model. It must fail with a message or succeed, never crash.
// Input: 8 control bytes (mode, index type, vertex count, attribute types, ids), then the stream.
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <cstdint>
#include <string>

#include "gltf_transcoder.h"

namespace {
int pick(uint8_t b, std::initializer_list<int> choices) { return choices.begin()[b % choices.size()]; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 8) return 0;
  tinygltf::Model m;
  m.buffers.emplace_back();
  m.buffers[0].data.assign(data + 8, data + size);
  if (m.buffers[0].data.empty()) m.buffers[0].data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteLength = m.buffers[0].data.size();
  m.bufferViews.push_back(view);
  const size_t vertices = size_t(data[2]) | size_t(data[3]) << 8;
  auto accessor = [&](int type, int component_type, size_t count, bool normalized) {
    tinygltf::Accessor a;
    a.type = type, a.componentType = component_type, a.count = count, a.normalized = normalized;
    m.accessors.push_back(a);
    return int(m.accessors.size() - 1);
  };
  tinygltf::Primitive p;
  p.mode = pick(data[0], {4, 1, 0, 4, 4});
  p.attributes["POSITION"] = accessor(TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, vertices, false);
  p.attributes["NORMAL"] = accessor(pick(data[4], {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC2}),
                                    pick(data[4] >> 1, {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE}),
                                    vertices, data[4] & 0x80);
  p.attributes["TEXCOORD_0"] = accessor(
      TINYGLTF_TYPE_VEC2, pick(data[5], {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}),
      vertices + (data[5] >> 7), (data[5] >> 1) & 1);
  if (p.mode != 0 || (data[1] & 0x80))
    p.indices = accessor(TINYGLTF_TYPE_SCALAR,
                         pick(data[1], {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                        TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE}),
                         size_t(data[6]) * 3, false);
  tinygltf::Value::Object ids, ext;
  ids["POSITION"] = tinygltf::Value(int(data[7] & 1));
  ids["NORMAL"] = tinygltf::Value(int((data[7] >> 1) & 3));
  ids["TEXCOORD_0"] = tinygltf::Value(int((data[7] >> 3) & 3));
  ext["bufferView"] = tinygltf::Value(0);
  ext["attributes"] = tinygltf::Value(ids);
  p.extensions[gltf_transcoder::kExtensionName] = tinygltf::Value(ext);
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(p);
  m.meshes.push_back(mesh);
  gltf_transcoder::Report report;
  std::string error;
  if (!gltf_transcoder::decompress_model(m, report, error) && error.empty()) __builtin_trap();
  return 0;
}
