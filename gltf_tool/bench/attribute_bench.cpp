// gencode_attribute_bench: attribute bytes of GEncode against Draco on the triangle primitives
// of glTF files, at the same quantisation (positions --position-bits, normals 10, texture
// coordinates 12, colours 8 by default).
//
// GEncode's figure is each attribute section's size. Draco's is the growth of its stream when
// the attribute is added to a positions-only mesh (same encoder, cl 10 unless --cl): that is
// the attribute's data plus what the attribute's seams cost the connectivity. The Draco mesh is
// built like Draco's OBJ reader builds one (a point per corner, then value and point
// deduplication), so seams are attribute seams and not cuts in the mesh. Every GEncode stream is
// decoded back and checked against its input (vertex count, attribute sizes).
//
//   gencode_attribute_bench [--position-bits 14] [--cl 10] FILES_OR_DIRS...
#include <tiny_gltf.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "draco/compression/encode.h"
#include "draco/core/encoder_buffer.h"
#include "draco/mesh/mesh.h"
#include "gencode.h"
#include "gltf_transcoder.h"
#include "options.h"

namespace {

struct Channel {
  std::string name;  // glTF semantic
  gencode::AttributeKind kind;
  draco::GeometryAttribute::Type draco_type;
  uint32_t bits;
  uint32_t components = 0;
  gencode::ComponentType type = gencode::ComponentType::Float32;
  bool normalized = false;
  std::vector<double> values;
};

gencode::ComponentType component_type(int gltf) {
  gencode::ComponentType type = gencode::ComponentType::Float32;
  gltf_transcoder::to_codec_type(gltf, type);
  return type;
}

// An accessor as doubles (normalised integers as their float meaning). False if unreadable.
bool read_accessor(const tinygltf::Model& model, int index, std::vector<double>& out, uint32_t& components) {
  if (index < 0 || size_t(index) >= model.accessors.size()) return false;
  const tinygltf::Accessor& acc = model.accessors[index];
  if (acc.bufferView < 0 || acc.sparse.isSparse) return false;
  const tinygltf::BufferView& view = model.bufferViews[acc.bufferView];
  const tinygltf::Buffer& buffer = model.buffers[view.buffer];
  components = uint32_t(tinygltf::GetNumComponentsInType(uint32_t(acc.type)));
  const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(acc.componentType));
  if (components == 0 || csize <= 0) return false;
  const size_t stride = view.byteStride ? view.byteStride : size_t(csize) * components;
  const size_t start = view.byteOffset + acc.byteOffset;
  if (acc.count > 0 && start + stride * (acc.count - 1) + size_t(csize) * components > buffer.data.size()) return false;
  out.resize(acc.count * components);
  for (size_t i = 0; i < acc.count; ++i)
    for (uint32_t j = 0; j < components; ++j) {
      const uint8_t* p = buffer.data.data() + start + i * stride + size_t(j) * csize;
      double v = 0, max = 1;
      switch (acc.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, p, 4);
          v = f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE:
          v = int8_t(p[0]);
          max = 127;
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          v = p[0];
          max = 255;
          break;
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          int16_t s;
          std::memcpy(&s, p, 2);
          v = s;
          max = 32767;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t s;
          std::memcpy(&s, p, 2);
          v = s;
          max = 65535;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          uint32_t s;
          std::memcpy(&s, p, 4);
          v = s;
          break;
        }
        default: return false;
      }
      out[i * components + j] = acc.normalized ? std::max(-1.0, v / max) : v;
    }
  return true;
}

// Draco stream size of the mesh with positions and the given channels.
size_t draco_bytes(const std::vector<double>& xyz, const std::vector<uint32_t>& tris,
                   const std::vector<const Channel*>& channels, int position_bits, int cl) {
  const size_t n = xyz.size() / 3, nt = tris.size() / 3;
  draco::Mesh mesh;
  mesh.set_num_points(uint32_t(3 * nt));
  auto add = [&](draco::GeometryAttribute::Type type, const std::vector<double>& values, uint32_t components) {
    draco::GeometryAttribute ga;
    ga.Init(type, nullptr, int8_t(components), draco::DT_FLOAT32, false, components * sizeof(float), 0);
    const int id = mesh.AddAttribute(ga, false, uint32_t(n));
    draco::PointAttribute* att = mesh.attribute(id);
    std::vector<float> f(components);
    for (size_t i = 0; i < n; ++i) {
      for (uint32_t j = 0; j < components; ++j) f[j] = float(values[i * components + j]);
      att->SetAttributeValue(draco::AttributeValueIndex(uint32_t(i)), f.data());
    }
    for (size_t k = 0; k < 3 * nt; ++k)
      att->SetPointMapEntry(draco::PointIndex(uint32_t(k)), draco::AttributeValueIndex(tris[k]));
  };
  add(draco::GeometryAttribute::POSITION, xyz, 3);
  for (const Channel* c : channels) add(c->draco_type, c->values, c->components);
  mesh.SetNumFaces(nt);
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t c = uint32_t(3 * t);
    mesh.SetFace(draco::FaceIndex(uint32_t(t)),
                 {{draco::PointIndex(c), draco::PointIndex(c + 1), draco::PointIndex(c + 2)}});
  }
  if (!mesh.DeduplicateAttributeValues()) return 0;
  mesh.DeduplicatePointIds();
  draco::Encoder enc;
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, position_bits);
  for (const Channel* c : channels) enc.SetAttributeQuantization(c->draco_type, int(c->bits));
  enc.SetSpeedOptions(10 - cl, 10 - cl);
  draco::EncoderBuffer buffer;
  if (!enc.EncodeMeshToBuffer(mesh, &buffer).ok()) return 0;
  return buffer.size();
}

struct Totals {
  size_t gencode = 0, draco = 0;
};

void bench_primitive(const std::string& label, const tinygltf::Model& model, const tinygltf::Primitive& prim,
                     int position_bits, int cl, std::vector<Totals>& totals) {
  std::vector<double> xyz;
  uint32_t pc = 0;
  if (!prim.attributes.count("POSITION") || !read_accessor(model, prim.attributes.at("POSITION"), xyz, pc) || pc != 3)
    return;
  const size_t n = xyz.size() / 3;
  std::vector<uint32_t> tris;
  if (prim.indices >= 0) {
    std::vector<double> idx;
    uint32_t ic = 0;
    if (!read_accessor(model, prim.indices, idx, ic)) return;
    for (double v : idx) tris.push_back(uint32_t(v));
  } else {
    for (size_t i = 0; i < n; ++i) tris.push_back(uint32_t(i));
  }
  tris.resize(tris.size() / 3 * 3);
  if (tris.empty() || n < 3) return;

  std::vector<Channel> channels = {
      {"NORMAL", gencode::AttributeKind::Normal, draco::GeometryAttribute::NORMAL, 10},
      {"TEXCOORD_0", gencode::AttributeKind::Generic, draco::GeometryAttribute::TEX_COORD, 12},
      {"COLOR_0", gencode::AttributeKind::Generic, draco::GeometryAttribute::COLOR, 8},
  };
  std::vector<Channel*> present;
  for (Channel& c : channels) {
    if (!prim.attributes.count(c.name)) continue;
    const tinygltf::Accessor& acc = model.accessors[prim.attributes.at(c.name)];
    if (!read_accessor(model, prim.attributes.at(c.name), c.values, c.components) ||
        c.values.size() != n * c.components)
      continue;
    c.type =
        c.kind == gencode::AttributeKind::Normal ? gencode::ComponentType::Float32 : component_type(acc.componentType);
    c.normalized = acc.normalized;
    present.push_back(&c);
  }
  if (present.empty()) return;

  gencode::MeshInput in;
  in.coords = xyz.data();
  in.vertex_count = n;
  in.dimension = 3;
  in.cell_size = 3;
  in.cells = tris.data();
  in.cell_count = tris.size() / 3;
  for (size_t k = 0; k < present.size(); ++k) {
    gencode::AttributeInput a;
    a.id = uint32_t(k);
    a.kind = present[k]->kind;
    a.components = present[k]->components;
    a.type = present[k]->type;
    a.normalized = present[k]->normalized;
    a.bits = present[k]->bits;
    a.values = present[k]->values.data();
    in.attributes.push_back(a);
  }
  gencode::EncodeOptions options;
  options.bits = uint32_t(position_bits);
  gencode::EncodeResult enc;
  gencode::Status st = gencode::encode(in, options, enc);
  if (!st) {
    printf("%-40s GEncode error: %s\n", label.c_str(), st.message.c_str());
    return;
  }
  gencode::DecodedMesh out;
  st = gencode::decode(enc.stream.data(), enc.stream.size(), out);
  if (!st || out.info.vertex_count != n || out.attributes.size() != present.size()) {
    printf("%-40s GEncode round trip failed: %s\n", label.c_str(), st.message.c_str());
    std::exit(1);
  }
  // Decoding time of the attributes: a full decode against one without attribute outputs.
  const auto t0 = std::chrono::steady_clock::now();
  gencode::DecodeTargets bare;
  std::vector<uint32_t> cells(out.cells.size());
  bare.cells = cells.data();
  if (!gencode::decode_into(enc.stream.data(), enc.stream.size(), bare)) std::exit(1);
  const auto t1 = std::chrono::steady_clock::now();
  if (!gencode::decode(enc.stream.data(), enc.stream.size(), out)) std::exit(1);
  const auto t2 = std::chrono::steady_clock::now();
  const double attribute_ms = std::chrono::duration<double, std::milli>((t2 - t1) - (t1 - t0)).count();
  printf("%-40s %7zu %-10s decode %.2f ms for %zu attributes\n", label.c_str(), n, "(time)", attribute_ms,
         present.size());
  const size_t base = draco_bytes(xyz, tris, {}, position_bits, cl);
  std::vector<const Channel*> all;
  for (size_t k = 0; k < present.size(); ++k) {
    const Channel& c = *present[k];
    all.push_back(&c);
    const size_t with = draco_bytes(xyz, tris, {&c}, position_bits, cl);
    const size_t draco = with > base ? with - base : 0;
    const size_t ours = enc.attribute_bytes[k];
    printf("%-40s %7zu %-10s %8zu %8zu  %.3f\n", label.c_str(), n, c.name.c_str(), ours, draco,
           draco ? double(ours) / draco : 0.0);
    const size_t slot = size_t(&c - channels.data());
    totals[slot].gencode += ours;
    totals[slot].draco += draco;
  }
  (void)all;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Options parsed;
  std::string error;
  if (!cli::parse_options(argc, argv, 1, cli::Command::AttributeBench, parsed, error)) {
    fprintf(stderr, "gencode_attribute_bench: %s\n", error.c_str());
    return 2;
  }
  const int position_bits = int(parsed.compress.encode.bits), cl = parsed.cl;
  const std::vector<std::string>& inputs = parsed.positional;
  if (inputs.empty()) {
    fprintf(stderr, "usage: gencode_attribute_bench [--position-bits 14] [--cl 10] FILES_OR_DIRS...\n");
    return 2;
  }
  std::vector<std::string> files;
  for (const std::string& p : inputs) {
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(p)) {
        const std::string ext = e.path().extension().string();
        if (ext == ".gltf" || ext == ".glb") files.push_back(e.path().string());
      }
    } else {
      files.push_back(p);
    }
  }
  std::sort(files.begin(), files.end());
  printf("%-40s %7s %-10s %8s %8s  %s\n", "primitive", "verts", "attribute", "GEncode", "Draco", "ratio");
  std::vector<Totals> totals(3);
  for (const std::string& f : files) {
    tinygltf::TinyGLTF io;
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = f.size() > 4 && f.substr(f.size() - 4) == ".glb" ? io.LoadBinaryFromFile(&model, &err, &warn, f)
                                                                     : io.LoadASCIIFromFile(&model, &err, &warn, f);
    if (!ok) {
      fprintf(stderr, "%s: %s\n", f.c_str(), err.c_str());
      continue;
    }
    for (size_t m = 0; m < model.meshes.size(); ++m)
      for (size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
        const tinygltf::Primitive& prim = model.meshes[m].primitives[p];
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
        const std::string label =
            std::filesystem::path(f).stem().string() + "/" + std::to_string(m) + "." + std::to_string(p);
        bench_primitive(label, model, prim, position_bits, cl, totals);
      }
  }
  const char* names[3] = {"NORMAL", "TEXCOORD_0", "COLOR_0"};
  size_t g = 0, d = 0;
  for (int k = 0; k < 3; ++k) {
    if (totals[k].draco == 0) continue;
    printf("%-40s %7s %-10s %8zu %8zu  %.3f\n", "total", "", names[k], totals[k].gencode, totals[k].draco,
           double(totals[k].gencode) / totals[k].draco);
    g += totals[k].gencode;
    d += totals[k].draco;
  }
  if (d) printf("%-40s %7s %-10s %8zu %8zu  %.3f\n", "total", "", "all", g, d, double(g) / d);
  return 0;
}
