// Writes the conformance fixtures of the attribute sections (format 0.3): a small mesh with one
// attribute of every kind, and two streams it damages in one way each.
//   gencode_attribute_fixture STREAMS_DIR   (conformance/streams; then `gencode dump` makes the .txt;
//   see conformance/generators/README.md)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "gencode.h"

namespace {

bool write(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return bool(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gencode_attribute_fixture STREAMS_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  // A 6 x 8 latitude-longitude sphere with a texture seam (duplicated column and poles).
  const uint32_t rings = 6, segments = 8, w = segments + 1;
  std::vector<double> xyz, normal, uv, tangent, colour, weights, joints;
  for (uint32_t r = 0; r <= rings; ++r)
    for (uint32_t s = 0; s <= segments; ++s) {
      const double th = 3.14159265358979 * r / rings, ph = 2 * 3.14159265358979 * s / segments;
      const double p[3] = {std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
      for (double x : p) xyz.push_back(x), normal.push_back(x);
      uv.insert(uv.end(), {double(s) / segments, double(r) / rings});
      tangent.insert(tangent.end(), {-std::sin(ph), 0.0, std::cos(ph), s % 3 ? 1.0 : -1.0});
      colour.insert(colour.end(), {double(r * 40) / 255, double(s * 30) / 255, 1.0});
      weights.insert(weights.end(), {1.0 - r / 6.0, r / 6.0, 0.0});
      joints.insert(joints.end(), {double(r % 3), 7.0});
    }
  std::vector<uint32_t> tris;
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      const uint32_t a = r * w + s, b = a + 1, c = a + w, d = c + 1;
      if (r > 0) tris.insert(tris.end(), {a, b, c});
      if (r + 1 < rings) tris.insert(tris.end(), {b, d, c});
    }
  gencode::MeshInput in;
  in.coords = xyz.data();
  in.vertex_count = xyz.size() / 3;
  in.cell_size = 3;
  in.cells = tris.data();
  in.cell_count = tris.size() / 3;
  auto add = [&](uint32_t id, gencode::AttributeKind kind, uint32_t m, const std::vector<double>& v, uint32_t bits,
                 gencode::ComponentType type, bool normalized) {
    gencode::AttributeInput a;
    a.id = id;
    a.kind = kind;
    a.components = m;
    a.values = v.data();
    a.bits = bits;
    a.type = type;
    a.normalized = normalized;
    in.attributes.push_back(a);
  };
  using K = gencode::AttributeKind;
  using T = gencode::ComponentType;
  add(1, K::Normal, 3, normal, 8, T::Float32, false);
  add(2, K::Generic, 2, uv, 10, T::Float32, false);
  add(3, K::Tangent, 4, tangent, 6, T::Int16, true);
  add(4, K::Generic, 3, colour, 8, T::UInt8, true);
  add(5, K::Weights, 3, weights, 8, T::UInt8, true);
  add(6, K::Integer, 2, joints, 0, T::UInt16, false);
  gencode::EncodeResult enc;
  gencode::Status st = gencode::encode(in, gencode::EncodeOptions{10}, enc);
  if (!st) return std::fprintf(stderr, "%s\n", st.message.c_str()), 1;
  gencode::StreamInfo info;
  st = gencode::read_stream_info(enc.stream.data(), enc.stream.size(), info);
  if (!st) return std::fprintf(stderr, "%s\n", st.message.c_str()), 1;
  bool ok = write(dir + "/valid/attributes_every_kind.gnc", enc.stream);
  // The first attribute section's method byte, then the second's id (a one-byte varint).
  std::vector<uint8_t> bad = enc.stream;
  bad[info.sections[info.attributes[0].section].offset] = 9;
  ok = ok && write(dir + "/invalid/attribute_unknown_method.gnc", bad);
  bad = enc.stream;
  bad[info.sections[info.attributes[1].section].offset + 1] = uint8_t(info.attributes[0].id);
  ok = ok && write(dir + "/invalid/attribute_duplicate_id.gnc", bad);
  bad = enc.stream;  // a Normal declared with 4 components
  bad[info.sections[info.attributes[0].section].offset + 3] = 4;
  ok = ok && write(dir + "/invalid/attribute_normal_components.gnc", bad);
  return ok ? 0 : 1;
}
