// Attribute sections (format 0.3): round trips of every kind on generated meshes, error bounds,
// decode_into, and hostile input.
#include "attribute_coder.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <thread>

#include "gencode.h"
#include "stream_format.h"
#include "test_points.h"

namespace gencode {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A latitude-longitude sphere as glTF stores it: the seam column and the poles are duplicated
// vertices (same position, other texture coordinates).
struct TestMesh {
  std::vector<double> coords, normals, uvs, tangents, colours, weights, joints, ints;
  std::vector<uint32_t> triangles;
  size_t n = 0;
};

TestMesh uv_sphere(uint32_t rings, uint32_t segments) {
  TestMesh m;
  std::mt19937 rng(7);
  for (uint32_t r = 0; r <= rings; ++r)
    for (uint32_t s = 0; s <= segments; ++s) {
      const double th = kPi * r / rings, ph = 2 * kPi * s / segments;
      const double p[3] = {std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
      for (double x : p) m.coords.push_back(2.0 * x + 1.0), m.normals.push_back(x);
      m.uvs.push_back(double(s) / segments);
      m.uvs.push_back(double(r) / rings);
      m.tangents.insert(m.tangents.end(), {-std::sin(ph), 0.0, std::cos(ph), s % 7 == 3 ? -1.0 : 1.0});
      m.colours.insert(m.colours.end(),
                       {double(r * 255 / rings) / 255.0, double(s * 255 / segments) / 255.0, 1.0, 0.0});
      // Two bones blending with height; some vertices with one bone only (exact zeros).
      const double t = double(r) / rings;
      if (r < rings / 4) m.weights.insert(m.weights.end(), {1.0, 0.0, 0.0, 0.0});
      else m.weights.insert(m.weights.end(), {1.0 - t, t * 0.7, t * 0.3, 0.0});
      m.joints.insert(m.joints.end(), {double(r / 4), double(r / 4 + 1), 65535.0, 0.0});
      m.ints.insert(m.ints.end(), {-32768.0 + r, 32767.0 - double(rng() % 3), -1.0});
      ++m.n;
    }
  const uint32_t w = segments + 1;
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      const uint32_t a = r * w + s, b = a + 1, c = a + w, d = c + 1;
      if (r > 0) m.triangles.insert(m.triangles.end(), {a, b, c});
      if (r + 1 < rings) m.triangles.insert(m.triangles.end(), {b, d, c});
    }
  return m;
}

AttributeInput attribute(uint32_t id, AttributeKind kind, uint32_t components, const std::vector<double>& values,
                         uint32_t bits, ComponentType type = ComponentType::Float32, bool normalized = false) {
  AttributeInput a;
  a.id = id;
  a.kind = kind;
  a.components = components;
  a.type = type;
  a.normalized = normalized;
  a.bits = bits;
  a.values = values.data();
  return a;
}

float read_float(const std::vector<uint8_t>& bytes, size_t i) {
  float f;
  std::memcpy(&f, bytes.data() + 4 * i, 4);
  return f;
}

template <typename T>
T read_as(const std::vector<uint8_t>& bytes, size_t i) {
  T v;
  std::memcpy(&v, bytes.data() + sizeof(T) * i, sizeof(T));
  return v;
}

double angle(const double* a, const float* b) {
  double dot = 0, na = 0, nb = 0;
  for (int x = 0; x < 3; ++x) dot += a[x] * b[x], na += a[x] * a[x], nb += double(b[x]) * b[x];
  return std::acos(std::min(1.0, dot / std::sqrt(na * nb)));
}

// The sphere with every kind of attribute.
struct Coded {
  TestMesh mesh;
  MeshInput input;
  EncodeResult enc;
};

void encode_sphere(Coded& c, uint32_t rings = 24, uint32_t segments = 32, uint32_t normal_bits = 10,
                   bool checksum = true) {
  c.mesh = uv_sphere(rings, segments);
  TestMesh& m = c.mesh;
  c.input.coords = m.coords.data();
  c.input.vertex_count = m.n;
  c.input.dimension = 3;
  c.input.cell_size = 3;
  c.input.cells = m.triangles.data();
  c.input.cell_count = m.triangles.size() / 3;
  c.input.attributes = {
      attribute(10, AttributeKind::Normal, 3, m.normals, normal_bits),
      attribute(11, AttributeKind::Generic, 2, m.uvs, 12),
      attribute(12, AttributeKind::Tangent, 4, m.tangents, 8, ComponentType::Int8, true),
      attribute(13, AttributeKind::Generic, 4, m.colours, 8, ComponentType::UInt8, true),
      attribute(14, AttributeKind::Weights, 4, m.weights, 8),
      attribute(15, AttributeKind::Integer, 4, m.joints, 0, ComponentType::UInt16),
      attribute(16, AttributeKind::Integer, 3, m.ints, 0, ComponentType::Int16),
  };
  EncodeOptions options{12};
  options.checksum = checksum;
  ASSERT_TRUE(encode(c.input, options, c.enc));
}

TEST(AttributeCoder, SphereEveryKindWithinItsBounds) {
  Coded c;
  encode_sphere(c);
  const TestMesh& m = c.mesh;
  const std::vector<uint32_t>& order = c.enc.order;
  ASSERT_EQ(c.enc.attribute_bytes.size(), 7u);
  DecodedMesh out;
  Status st = decode(c.enc.stream.data(), c.enc.stream.size(), out);
  ASSERT_TRUE(st) << st.message;
  ASSERT_EQ(out.info.vertex_count, m.n);
  ASSERT_EQ(out.attributes.size(), 7u);
  ASSERT_EQ(out.info.attributes.size(), 7u);
  for (size_t k = 0; k < 7; ++k) {
    EXPECT_EQ(out.info.attributes[k].id, 10 + k);
    EXPECT_EQ(out.attributes[k].size(), out.info.attributes[k].output_bytes);
    EXPECT_EQ(out.info.sections[out.info.attributes[k].section].size, c.enc.attribute_bytes[k]);
  }
  EXPECT_EQ(out.info.attributes[2].type, ComponentType::Int8);
  EXPECT_TRUE(out.info.attributes[2].normalized);
  EXPECT_EQ(out.info.attributes[0].output_bytes, m.n * 12);

  // Positions are untouched by the attributes.
  EncodeResult plain;
  ASSERT_TRUE(
      encode_mesh(m.coords.data(), m.n, 3, 3, m.triangles.data(), m.triangles.size() / 3, EncodeOptions{12}, plain));
  DecodedMesh plain_out;
  ASSERT_TRUE(decode(plain.stream.data(), plain.stream.size(), plain_out));
  EXPECT_EQ(plain_out.positions, out.positions);
  EXPECT_EQ(plain_out.cells, out.cells);
  EXPECT_EQ(plain.order, order);

  const double normal_tolerance = 1.5 / 511;  // radians, 10 bits: 1.5 / C
  const double uv_step = 1.0 / 4095;
  double worst_normal = 0;
  for (size_t i = 0; i < m.n; ++i) {
    const size_t src = order[i];
    float nrm[3] = {read_float(out.attributes[0], 3 * i), read_float(out.attributes[0], 3 * i + 1),
                    read_float(out.attributes[0], 3 * i + 2)};
    worst_normal = std::max(worst_normal, angle(&m.normals[3 * src], nrm));
    EXPECT_NEAR(std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]), 1.0, 1e-6);
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(read_float(out.attributes[1], 2 * i + j), m.uvs[2 * src + j], 0.5 * uv_step + 1e-7) << i;
    // Tangent: int8 normalized, w exactly +-127.
    const int8_t w = read_as<int8_t>(out.attributes[2], 4 * i + 3);
    EXPECT_EQ(w, m.tangents[4 * src + 3] < 0 ? -127 : 127);
    double t[3];
    float tf[3];
    for (int x = 0; x < 3; ++x)
      t[x] = m.tangents[4 * src + x], tf[x] = read_as<int8_t>(out.attributes[2], 4 * i + x) / 127.f;
    EXPECT_LT(angle(t, tf), 0.05);
    // Colours: ubyte at 8 bits, lossless.
    for (int j = 0; j < 4; ++j)
      EXPECT_EQ(read_as<uint8_t>(out.attributes[3], 4 * i + j), uint8_t(std::lround(m.colours[4 * src + j] * 255)));
    // Weights.
    double sum = 0;
    for (int j = 0; j < 4; ++j) {
      const float wj = read_float(out.attributes[4], 4 * i + j);
      sum += wj;
      if (m.weights[4 * src + j] == 0) {
        EXPECT_EQ(wj, 0.0f);
      }
      EXPECT_NEAR(wj, m.weights[4 * src + j], 1.0 / 255);
    }
    EXPECT_NEAR(sum, 1.0, 1e-6);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(read_as<uint16_t>(out.attributes[5], 4 * i + j), m.joints[4 * src + j]);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(read_as<int16_t>(out.attributes[6], 3 * i + j), m.ints[3 * src + j]);
  }
  EXPECT_LT(worst_normal, normal_tolerance);
}

TEST(AttributeCoder, CoincidentVerticesKeepTheirOwnValues) {
  Coded c;
  encode_sphere(c, 8, 12);
  DecodedMesh out;
  ASSERT_TRUE(decode(c.enc.stream.data(), c.enc.stream.size(), out));
  // The seam: vertices s = 0 and s = segments share positions, differ in u (0 and 1).
  size_t seams = 0;
  for (size_t i = 0; i < out.info.vertex_count; ++i) {
    const size_t src = c.enc.order[i];
    if (src % 13 == 0 || src % 13 == 12) {
      EXPECT_NEAR(read_float(out.attributes[1], 2 * i), src % 13 == 0 ? 0.0 : 1.0, 1e-3);
      ++seams;
    }
  }
  EXPECT_EQ(seams, 18u);
}

TEST(AttributeCoder, DecodeIntoEqualsDecode) {
  Coded c;
  encode_sphere(c, 10, 14);
  const auto& s = c.enc.stream;
  DecodedMesh out;
  ASSERT_TRUE(decode(s.data(), s.size(), out));
  StreamInfo info;
  ASSERT_TRUE(read_stream_info(s.data(), s.size(), info));
  std::vector<float> positions(info.vertex_count * 3);
  std::vector<uint32_t> cells(info.cell_count * info.cell_size);
  std::vector<std::vector<uint8_t>> buffers;
  DecodeTargets targets;
  targets.positions = positions.data();
  targets.cells = cells.data();
  for (const AttributeInfo& a : info.attributes) buffers.emplace_back(a.output_bytes, 0xCD);
  for (auto& b : buffers) targets.attribute_outputs.push_back(b.data());
  targets.attribute_outputs[3] = nullptr;  // not wanted
  Status st = decode_into(s.data(), s.size(), targets);
  ASSERT_TRUE(st) << st.message;
  EXPECT_EQ(positions, out.positions);
  EXPECT_EQ(cells, out.cells);
  for (size_t k = 0; k < buffers.size(); ++k)
    if (k != 3) {
      EXPECT_EQ(buffers[k], out.attributes[k]) << k;
    }
  EXPECT_EQ(buffers[3], std::vector<uint8_t>(info.attributes[3].output_bytes, 0xCD));
  // Only one attribute, no cells or positions asked for.
  DecodeTargets one;
  std::vector<uint8_t> uv(info.attributes[1].output_bytes);
  one.attribute_outputs = {nullptr, uv.data()};
  ASSERT_TRUE(decode_into(s.data(), s.size(), one));
  EXPECT_EQ(uv, out.attributes[1]);
  // Given the info read above (the header not read again): the same outputs.
  std::vector<float> positions2(positions.size());
  std::vector<uint32_t> cells2(cells.size());
  std::vector<uint8_t> uv2(uv.size());
  DecodeTargets again;
  again.positions = positions2.data();
  again.cells = cells2.data();
  again.attribute_outputs = {nullptr, uv2.data()};
  ASSERT_TRUE(decode_into(s.data(), info, again));
  EXPECT_EQ(positions2, out.positions);
  EXPECT_EQ(cells2, out.cells);
  EXPECT_EQ(uv2, out.attributes[1]);
}

// An executor (EncodeOptions::parallel_for) changes nothing in what is coded: here every part runs on a thread of its
// own, the last started first, nested calls included, for each method and with the weld.
TEST(AttributeCoder, ExecutorGivesTheSameStream) {
  std::atomic<size_t> parts{0}, calls{0};
  const ParallelFor on_threads = [&](size_t count, const std::function<void(size_t)>& part) {
    ++calls;
    std::vector<std::thread> threads;
    for (size_t i = count; i-- > 0;) threads.emplace_back([&part, &parts, i] { part(i), ++parts; });
    for (std::thread& t : threads) t.join();
  };
  for (const Method method : {Method::Auto, Method::Classic, Method::Mixed})
    for (const bool weld : {false, true}) {
      SCOPED_TRACE(int(method) * 2 + weld);
      Coded c;
      encode_sphere(c, 12, 16);
      EncodeOptions serial{12};
      serial.method = method, serial.weld = weld;
      EncodeOptions parallel = serial;
      parallel.parallel_for = on_threads;
      EncodeResult a, b;
      ASSERT_TRUE(encode(c.input, serial, a));
      const size_t before = parts;
      ASSERT_TRUE(encode(c.input, parallel, b));
      // The two first passes, 7 attributes, and at least one trial each.
      EXPECT_GE(parts - before, 2u + 7u + 7u);
      EXPECT_EQ(a.stream, b.stream);
      EXPECT_EQ(a.order, b.order);
      EXPECT_EQ(a.vertex_map, b.vertex_map);
      EXPECT_EQ(a.attribute_bytes, b.attribute_bytes);
      EXPECT_EQ(a.method, b.method);
    }
  EXPECT_GT(calls, 0u);
  // A part's failure is the serial encoder's: the first attribute in order that fails.
  Coded c;
  encode_sphere(c, 6, 8);
  std::vector<double> bad = c.mesh.uvs;
  bad[5] = std::nan("");
  c.input.attributes[1].values = bad.data();
  EncodeOptions serial{12}, parallel{12};
  parallel.parallel_for = on_threads;
  EncodeResult a, b;
  const Status sa = encode(c.input, serial, a), sb = encode(c.input, parallel, b);
  EXPECT_FALSE(sa);
  EXPECT_EQ(sa.message, sb.message);
}

// Round trip of a mesh given as coordinates and cells, values checked by a callback.
void round_trip(const std::vector<double>& coords, uint32_t d, uint32_t cell_size, const std::vector<uint32_t>& cells,
                const std::vector<AttributeInput>& attributes, DecodedMesh& out, EncodeResult& enc) {
  MeshInput in;
  in.coords = coords.data();
  in.vertex_count = coords.size() / d;
  in.dimension = d;
  in.cell_size = cell_size;
  in.cells = cells.data();
  in.cell_count = cell_size ? cells.size() / cell_size : 0;
  in.attributes = attributes;
  Status st = encode(in, EncodeOptions{12}, enc);
  ASSERT_TRUE(st) << st.message;
  st = decode(enc.stream.data(), enc.stream.size(), out);
  ASSERT_TRUE(st) << st.message;
  ASSERT_EQ(out.info.vertex_count, in.vertex_count);
}

TEST(AttributeCoder, PointSetAndCurve) {
  const size_t n = 500;
  const auto p = testing::sphere_points(n, 3);
  std::vector<double> generic(n * 3), ids(n);
  for (size_t i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) generic[i * 3 + j] = 10 * p[i * 3 + j] * p[i * 3 + (j + 1) % 3];
    ids[i] = double(i % 5);
  }
  for (uint32_t cell_size : {0u, 2u}) {
    std::vector<uint32_t> edges;
    if (cell_size == 2)
      for (uint32_t i = 0; i + 1 < n; ++i) edges.insert(edges.end(), {i, i + 1});
    DecodedMesh out;
    EncodeResult enc;
    round_trip(p, 3, cell_size, edges,
               {attribute(1, AttributeKind::Normal, 3, p, 12), attribute(2, AttributeKind::Generic, 3, generic, 14),
                attribute(3, AttributeKind::Integer, 1, ids, 0, ComponentType::UInt8)},
               out, enc);
    const double step = 20.0 / 16383;
    for (size_t i = 0; i < n; ++i) {
      const size_t src = enc.order[i];
      float nrm[3];
      for (int x = 0; x < 3; ++x) nrm[x] = read_float(out.attributes[0], 3 * i + x);
      EXPECT_LT(angle(&p[3 * src], nrm), 1.5 / 2047);
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(read_float(out.attributes[1], 3 * i + j), generic[3 * src + j], 0.5 * step + 1e-5);
      EXPECT_EQ(out.attributes[2][i], ids[src]);
    }
  }
}

TEST(AttributeCoder, IntegerExtremesAndTetrahedra) {
  // A tetrahedral strip in 3-D: cells of 4 vertices.
  const size_t n = 60;
  std::vector<double> coords;
  std::vector<uint32_t> tets;
  for (size_t i = 0; i < n; ++i) coords.insert(coords.end(), {double(i), double(i % 2), double((i / 2) % 2) + 0.1 * i});
  for (uint32_t i = 0; i + 3 < n; ++i) tets.insert(tets.end(), {i, i + 1, i + 2, i + 3});
  std::vector<double> u32(n), i16(n * 2), i8(n), f(n);
  for (size_t i = 0; i < n; ++i) {
    u32[i] = i % 3 == 0 ? 4294967295.0 : double(i * 1000003 % 4294967296ull);
    i16[2 * i] = -32768.0;
    i16[2 * i + 1] = double(int(i * 977 % 65536) - 32768);
    i8[i] = i % 2 ? -128.0 : 127.0;
    f[i] = double(int(i) - 30) * 1000.0;
  }
  DecodedMesh out;
  EncodeResult enc;
  round_trip(coords, 3, 4, tets,
             {attribute(0, AttributeKind::Integer, 1, u32, 0, ComponentType::UInt32),
              attribute(1, AttributeKind::Integer, 2, i16, 0, ComponentType::Int16),
              attribute(2, AttributeKind::Integer, 1, i8, 0, ComponentType::Int8),
              attribute(3, AttributeKind::Integer, 1, f, 0, ComponentType::Float32),
              attribute(4, AttributeKind::Weights, 1, std::vector<double>(n, 0.25), 12, ComponentType::UInt16, true)},
             out, enc);
  for (size_t i = 0; i < n; ++i) {
    const size_t src = enc.order[i];
    EXPECT_EQ(read_as<uint32_t>(out.attributes[0], i), uint32_t(u32[src]));
    EXPECT_EQ(read_as<int16_t>(out.attributes[1], 2 * i), -32768);
    EXPECT_EQ(read_as<int16_t>(out.attributes[1], 2 * i + 1), i16[2 * src + 1]);
    EXPECT_EQ(read_as<int8_t>(out.attributes[2], i), i8[src]);
    EXPECT_EQ(read_float(out.attributes[3], i), float(f[src]));
    EXPECT_EQ(read_as<uint16_t>(out.attributes[4], i), 65535);  // one weight: all quanta
  }
}

TEST(AttributeCoder, EmptyAndSingleVertex) {
  for (size_t n : {0u, 1u}) {
    std::vector<double> p(3 * n, 0.5), g(2 * n, 0.25), w(2 * n, 0.5), k(n, -7.0);
    MeshInput in;
    in.coords = p.data();
    in.vertex_count = n;
    in.attributes = {attribute(0, AttributeKind::Generic, 2, g, 12), attribute(1, AttributeKind::Normal, 3, p, 10),
                     attribute(2, AttributeKind::Weights, 2, w, 8),
                     attribute(3, AttributeKind::Integer, 1, k, 0, ComponentType::Int8)};
    EncodeResult enc;
    Status st = encode(in, EncodeOptions{10}, enc);
    ASSERT_TRUE(st) << st.message;
    DecodedMesh out;
    st = decode(enc.stream.data(), enc.stream.size(), out);
    ASSERT_TRUE(st) << st.message;
    ASSERT_EQ(out.attributes.size(), 4u);
    if (n == 1) {
      EXPECT_EQ(read_float(out.attributes[0], 0), 0.25f);
      EXPECT_NEAR(read_float(out.attributes[1], 0), std::sqrt(1.0 / 3), 2e-3);
      EXPECT_NEAR(read_float(out.attributes[2], 0) + read_float(out.attributes[2], 1), 1.0, 1e-6);
      EXPECT_EQ(read_as<int8_t>(out.attributes[3], 0), -7);
    }
  }
}

TEST(AttributeCoder, EncoderRefusesBadInput) {
  const auto p = testing::sphere_points(50, 1);
  std::vector<double> big(50, 256.0), frac(50, 0.5), nan(100, 0.0), zeros(100, 0.0), neg(50, -0.5);
  nan[17] = std::nan("");
  const std::vector<std::pair<AttributeInput, const char*>> bad = {
      {attribute(1, AttributeKind::Integer, 1, big, 0, ComponentType::UInt8), "range"},
      {attribute(1, AttributeKind::Integer, 1, frac, 0, ComponentType::Int16), "non-integer"},
      // Named in input order (value 17: vertex 8, its second component), before any reordering.
      {attribute(1, AttributeKind::Generic, 2, nan, 12), "vertex 8 has a NaN value (component 1)"},
      {attribute(1, AttributeKind::Weights, 1, neg, 8), "negative"},
      {attribute(1, AttributeKind::Normal, 2, zeros, 8), "3 components"},
      {attribute(1, AttributeKind::Generic, 1, big, 0), "bits"},
      {attribute(1, AttributeKind::Normal, 3, p, 8, ComponentType::UInt8), "normalized"},
  };
  for (const auto& [a, why] : bad) {
    MeshInput in;
    in.coords = p.data();
    in.vertex_count = 50;
    in.attributes = {a};
    EncodeResult enc;
    Status st = encode(in, EncodeOptions{10}, enc);
    EXPECT_FALSE(st) << why;
    EXPECT_NE(st.message.find(why), std::string::npos) << st.message;
  }
  MeshInput twice;
  twice.coords = p.data();
  twice.vertex_count = 50;
  twice.attributes = {attribute(4, AttributeKind::Generic, 1, big, 8), attribute(4, AttributeKind::Generic, 1, big, 8)};
  EncodeResult enc;
  EXPECT_FALSE(encode(twice, EncodeOptions{10}, enc));
}

TEST(AttributeCoder, TruncatedAndCorruptSectionsAreRefusedCleanly) {
  Coded c;
  encode_sphere(c, 6, 8, 10, false);  // no checksum: the attribute decoder itself must refuse
  const auto& s = c.enc.stream;
  StreamInfo info;
  ASSERT_TRUE(read_stream_info(s.data(), s.size(), info));
  for (size_t len = 0; len < s.size(); ++len) {
    DecodedMesh out;
    Status st = decode(s.data(), len, out);
    EXPECT_FALSE(st) << "prefix " << len;
    EXPECT_FALSE(st.message.empty());
  }
  // Truncate one attribute section at a time (the table rewritten to match) and flip bytes.
  const size_t first = info.sections[info.attributes[0].section].offset;
  size_t refused = 0, decoded = 0;
  for (size_t i = first; i < s.size(); ++i)
    for (uint8_t mask : {0x01, 0x10, 0xFF}) {
      auto t = s;
      t[i] ^= mask;
      DecodedMesh out;
      Status st = decode(t.data(), t.size(), out);
      if (st) {
        ++decoded;
        for (size_t k = 0; k < out.attributes.size(); ++k)
          EXPECT_EQ(out.attributes[k].size(), out.info.attributes[k].output_bytes);
      } else {
        ++refused;
        EXPECT_FALSE(st.message.empty());
      }
    }
  EXPECT_GT(refused, 0u);
  // Each attribute section truncated inside the container: rebuild the stream with a shorter
  // section and a matching table.
  for (const AttributeInfo& a : info.attributes) {
    const SectionInfo& sec = info.sections[a.section];
    for (uint64_t cut = 0; cut < sec.size; ++cut) {
      std::vector<SectionPayload> parts;
      for (const SectionInfo& x : info.sections) {
        parts.push_back({x.type, std::vector<uint8_t>(s.begin() + x.offset, s.begin() + x.offset + x.size)});
        if (&x == &sec) parts.back().bytes.resize(cut);
      }
      std::vector<uint8_t> t;
      write_stream(info.grid, info.vertex_count, parts, t);
      DecodedMesh out;
      Status st = decode(t.data(), t.size(), out);
      EXPECT_FALSE(st) << "attribute " << a.id << " cut at " << cut;
    }
  }
}

TEST(AttributeCoder, OutputLimitIsEnforcedBeforeDecoding) {
  Coded c;
  encode_sphere(c, 6, 8);
  StreamInfo info;
  ASSERT_TRUE(read_stream_info(c.enc.stream.data(), c.enc.stream.size(), info));
  uint64_t total = 0;
  for (const AttributeInfo& a : info.attributes) total += a.output_bytes;
  Limits limits;
  limits.max_attribute_bytes = total - 1;
  DecodedMesh out;
  Status st = decode(c.enc.stream.data(), c.enc.stream.size(), out, limits);
  EXPECT_FALSE(st);
  EXPECT_NE(st.message.find("limit"), std::string::npos) << st.message;
  limits.max_attribute_bytes = total;
  EXPECT_TRUE(decode(c.enc.stream.data(), c.enc.stream.size(), out, limits));
}

TEST(AttributeCoder, GeometricNormalsAndShapeTexcoordsPayOff) {
  Coded c;
  encode_sphere(c, 48, 64);
  // The encoder picked the smaller method; print what each attribute costs.
  StreamInfo info;
  ASSERT_TRUE(read_stream_info(c.enc.stream.data(), c.enc.stream.size(), info));
  for (size_t k = 0; k < info.attributes.size(); ++k) {
    const SectionInfo& sec = info.sections[info.attributes[k].section];
    printf("attribute %u kind %u: %zu bytes, %.3f bits per vertex, method %u\n", info.attributes[k].id,
           uint32_t(info.attributes[k].kind), c.enc.attribute_bytes[k],
           8.0 * c.enc.attribute_bytes[k] / info.vertex_count, c.enc.stream[sec.offset]);
  }
  EXPECT_NE(c.enc.stream[info.sections[info.attributes[0].section].offset], kPredictNeighbours);
  // Smooth analytic normals on a fine sphere: far below the 20 raw bits.
  EXPECT_LT(8.0 * c.enc.attribute_bytes[0] / info.vertex_count, 6.0);
}

}  // namespace
}  // namespace gencode
