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

// A triangle mesh's input, without attributes.
gencode::MeshInput triangle_mesh(const std::vector<double>& xyz, const std::vector<uint32_t>& tris) {
  gencode::MeshInput in;
  in.coords = xyz.data();
  in.vertex_count = xyz.size() / 3;
  in.cell_size = 3;
  in.cells = tris.data();
  in.cell_count = tris.size() / 3;
  return in;
}

// The method byte of a stream's attribute section `index`.
int attribute_method(const std::vector<uint8_t>& stream, size_t index) {
  gencode::StreamInfo info;
  if (!gencode::read_stream_info(stream.data(), stream.size(), info) || index >= info.attributes.size()) return -1;
  return stream[size_t(info.sections[info.attributes[index].section].offset)];
}

// Fixtures for attribute branches the sphere above does not reach (conformance/README.md,
// "Decoder coverage"), each checked here to take its branch.
bool write_branch_fixtures(const std::string& dir) {
  using K = gencode::AttributeKind;
  using T = gencode::ComponentType;
  // A developable surface (a quarter cylinder, 10 x 10 jittered vertices) with texture coordinates that
  // unroll it without distortion: the shape-preserving prediction (Generic method 1) is exact
  // but for rounding, and the encoder picks it. Integer values stored as float32, the extremes
  // +-2^24 among them. Normals by geometry (method 1) on the surface, and 4 vertices that no
  // cell uses: their N is 0, so their prediction falls back to method 0's.
  const uint32_t side = 10;
  std::vector<double> xyz, uv, ints, normal;
  std::vector<uint32_t> tris;
  uint64_t jitter = 15;
  for (uint32_t y = 0; y < side; ++y)
    for (uint32_t x = 0; x < side; ++x) {
      // Jittered: the parallelogram (method 0) misses by the jitter, the shape does not.
      jitter = jitter * 6364136223846793005ull + 1442695040888963407ull;
      const double ja = double(jitter >> 40) / double(1 << 24) - 0.5,
                   jz = double((jitter >> 16) & 0xFFFFFF) / double(1 << 24) - 0.5;
      const double a = 1.5707963267948966 * (x + 0.35 * ja) / (side - 1), radius = 3.0, z = 0.4 * (y + 0.35 * jz);
      xyz.insert(xyz.end(), {radius * std::cos(a), radius * std::sin(a), z});
      uv.insert(uv.end(), {radius * a / 5.0, z / 5.0});
      normal.insert(normal.end(), {std::cos(a), std::sin(a), 0.0});
      const double big = 16777216.0;
      ints.insert(ints.end(), {(x + y) % 5 == 0 ? big : double(x) * 1000 - 4000.0, y == 3 ? -big : double(y)});
    }
  for (uint32_t y = 0; y + 1 < side; ++y)
    for (uint32_t x = 0; x + 1 < side; ++x) {
      const uint32_t a = y * side + x;
      tris.insert(tris.end(), {a, a + 1, a + side + 1, a, a + side + 1, a + side});
    }
  const double lone[4][3] = {{5, 5, 5}, {-1, 2, 0.5}, {0.5, -2, 3}, {4, 0, -1}};
  for (const auto& p : lone) {
    xyz.insert(xyz.end(), p, p + 3);
    uv.insert(uv.end(), {0.25, 0.75});
    normal.insert(normal.end(), {p[0] / 7, p[1] / 7, p[2] / 7});
    ints.insert(ints.end(), {-7.0, 9.0});
  }
  gencode::MeshInput in = triangle_mesh(xyz, tris);
  auto attribute = [](uint32_t id, K kind, uint32_t m, const std::vector<double>& v, uint32_t bits, T type) {
    gencode::AttributeInput a;
    a.id = id, a.kind = kind, a.components = m, a.values = v.data(), a.bits = bits, a.type = type;
    return a;
  };
  in.attributes = {attribute(1, K::Generic, 2, uv, 14, T::Float32), attribute(2, K::Integer, 2, ints, 0, T::Float32),
                   attribute(3, K::Normal, 3, normal, 10, T::Float32)};
  gencode::EncodeOptions options{12};
  options.method = gencode::Method::Classic;
  options.checksum = false;
  options.binary32_grids = false;  // and before binary32 grids (format 0.6)
  gencode::EncodeResult enc;
  gencode::Status st = gencode::encode(in, options, enc);
  if (!st) return std::fprintf(stderr, "%s\n", st.message.c_str()), false;
  const int uv_method = attribute_method(enc.stream, 0), normal_method = attribute_method(enc.stream, 2);
  if (uv_method != 1 || (normal_method != 1 && normal_method != 2))
    return std::fprintf(stderr, "methods %d and %d: want 1 and 1 or 2\n", uv_method, normal_method), false;
  if (!write(dir + "/valid/attributes_shape_preserving_uv_float32_integers_normals_without_cells.gnc", enc.stream))
    return false;
  // The same surface with normals pointing inward (geometric prediction with flip = 1) and
  // integers of the two types not used above: int8 and uint32, their extremes among them.
  std::vector<double> inward(normal.size()), small, wide;
  for (size_t i = 0; i < normal.size(); ++i) inward[i] = -normal[i];
  for (size_t v = 0; v < in.vertex_count; ++v) {
    small.insert(small.end(), {v % 7 == 0 ? -128.0 : v % 11 == 0 ? 127.0 : double(int(v % 50) - 25)});
    wide.insert(wide.end(), {v % 5 == 0 ? 4294967295.0 : double(v * 40503u % 65536u) * 65536.0});
  }
  in.attributes = {attribute(1, K::Normal, 3, inward, 10, T::Float32), attribute(2, K::Integer, 1, small, 0, T::Int8),
                   attribute(3, K::Integer, 1, wide, 0, T::UInt32)};
  st = gencode::encode(in, options, enc);
  if (!st) return std::fprintf(stderr, "%s\n", st.message.c_str()), false;
  gencode::StreamInfo info;
  if (!gencode::read_stream_info(enc.stream.data(), enc.stream.size(), info)) return false;
  const size_t normal_at = size_t(info.sections[info.attributes[0].section].offset);
  if (enc.stream[normal_at] == 0 || enc.stream[normal_at + 7] != 1)
    return std::fprintf(stderr, "normals: method %d, flip %d: want a geometric method, flip 1\n", enc.stream[normal_at],
                        enc.stream[normal_at + 7]),
           false;
  return write(dir + "/valid/attributes_inward_normals_int8_uint32_integers.gnc", enc.stream);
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
  gencode::MeshInput in = triangle_mesh(xyz, tris);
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
  gencode::EncodeOptions options{10};
  options.checksum = false;        // these four were written before the checksum section
  options.binary32_grids = false;  // and before binary32 grids (format 0.6)
  options.surface_points = false;  // and before the mixed section lost its empty kd-tree part (0.9)
  gencode::Status st = gencode::encode(in, options, enc);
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
  return ok && write_branch_fixtures(dir) ? 0 : 1;
}
