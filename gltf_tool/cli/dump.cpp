#include "dump.h"

#include "gltf_transcoder.h"

#include <tiny_gltf.h>

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <string>

namespace cli {
namespace {

// One value of a component type, with a leading space: the one printing both dumps share.
void print_value(const uint8_t* p, gencode::ComponentType type) {
  switch (type) {
    case gencode::ComponentType::Int8: std::printf(" %d", int(int8_t(*p))); break;
    case gencode::ComponentType::UInt8: std::printf(" %u", unsigned(*p)); break;
    case gencode::ComponentType::Int16: {
      int16_t v;
      std::memcpy(&v, p, 2);
      std::printf(" %d", int(v));
      break;
    }
    case gencode::ComponentType::UInt16: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      std::printf(" %u", unsigned(v));
      break;
    }
    case gencode::ComponentType::UInt32: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      std::printf(" %u", v);
      break;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      std::printf(" %a", double(v));
      break;
    }
  }
}

void dump_accessor(const tinygltf::Model& m, const std::string& label, int index) {
  const tinygltf::Accessor& a = m.accessors[size_t(index)];
  const int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
  const int bytes = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
  const char* type = a.type == TINYGLTF_TYPE_SCALAR ? "SCALAR"
                     : a.type == TINYGLTF_TYPE_VEC2 ? "VEC2"
                     : a.type == TINYGLTF_TYPE_VEC3 ? "VEC3"
                     : a.type == TINYGLTF_TYPE_VEC4 ? "VEC4"
                     : a.type == TINYGLTF_TYPE_MAT2 ? "MAT2"
                     : a.type == TINYGLTF_TYPE_MAT3 ? "MAT3"
                                                    : "MAT4";
  std::printf("accessor %s componentType %d type %s normalized %d count %zu\n", label.c_str(), a.componentType, type,
              a.normalized ? 1 : 0, a.count);
  if (label == "POSITION") {
    std::printf("min");
    for (double v : a.minValues) std::printf(" %a", v);
    std::printf("\nmax");
    for (double v : a.maxValues) std::printf(" %a", v);
    std::printf("\n");
  }
  gencode::ComponentType type_of_values = gencode::ComponentType::Float32;
  gltf_transcoder::to_codec_type(a.componentType, type_of_values);
  const tinygltf::BufferView& view = m.bufferViews[size_t(a.bufferView)];
  const uint8_t* base = m.buffers[size_t(view.buffer)].data.data() + view.byteOffset + a.byteOffset;
  const size_t stride = view.byteStride ? view.byteStride : size_t(comps * bytes);
  for (size_t i = 0; i < a.count; ++i) {
    std::printf("%c", 'e');
    for (int c = 0; c < comps; ++c) {
      const uint8_t* p = base + i * stride + size_t(c * bytes);
      print_value(p, type_of_values);
    }
    std::printf("\n");
  }
}

}  // namespace

void dump_stream(const gencode::DecodedMesh& decoded) {
  const auto& g = decoded.info.grid;
  std::printf("gencode-dump 1\nversion %u.%u\nvertices %" PRIu64 "\ndimension %u\nbits %u\nstep %a\norigin",
              decoded.info.version_major, decoded.info.version_minor, decoded.info.vertex_count, g.dimension, g.bits,
              g.step);
  for (double o : g.origin) std::printf(" %a", o);
  std::printf("\n");
  for (size_t i = 0; i < decoded.info.vertex_count; ++i) {
    std::printf("v");
    for (uint32_t a = 0; a < g.dimension; ++a) std::printf(" %u", decoded.grid_coords[i * g.dimension + a]);
    for (uint32_t a = 0; a < g.dimension; ++a) std::printf(" %a", double(decoded.positions[i * g.dimension + a]));
    std::printf("\n");
  }
  if (decoded.cell_size > 0) {
    std::printf("cells %zu size %u\n", decoded.cell_count(), decoded.cell_size);
    for (size_t c = 0; c < decoded.cell_count(); ++c) {
      std::printf("c");
      for (uint32_t j = 0; j < decoded.cell_size; ++j) std::printf(" %u", decoded.cells[c * decoded.cell_size + j]);
      std::printf("\n");
    }
  }
  // Attributes (format 0.3): a header line each, then one line per vertex in decoded order,
  // integers in decimal and float32 values as exact hex floats.
  for (size_t k = 0; k < decoded.info.attributes.size(); ++k) {
    const gencode::AttributeInfo& a = decoded.info.attributes[k];
    std::printf("attribute %u kind %u components %u type %u normalized %d bits %u\n", a.id, uint32_t(a.kind),
                a.components, uint32_t(a.type), a.normalized ? 1 : 0, a.bits);
    const uint8_t* p = decoded.attributes[k].data();
    const size_t size = gencode::component_type_size(a.type);
    for (size_t i = 0; i < decoded.info.vertex_count; ++i) {
      std::printf("a");
      for (uint32_t c = 0; c < a.components; ++c, p += size) print_value(p, a.type);
      std::printf("\n");
    }
  }
}

void dump_gltf(const tinygltf::Model& m) {
  std::printf("gencode-gltf-dump 1\nmeshes %zu\n", m.meshes.size());
  for (size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& p = m.meshes[mi].primitives[pi];
      std::printf("primitive %zu %zu mode %d\n", mi, pi, p.mode);
      for (const auto& kv : p.attributes) dump_accessor(m, kv.first, kv.second);
      for (size_t t = 0; t < p.targets.size(); ++t)
        for (const auto& kv : p.targets[t]) dump_accessor(m, "target" + std::to_string(t) + "." + kv.first, kv.second);
      if (p.indices >= 0) dump_accessor(m, "indices", p.indices);
    }
}

}  // namespace cli
