// Tests of the mesh file formats: hand-written fixtures in testdata/formats/, round trips through
// every writer, hostile inputs, and (when it is present) the whole shared corpus.
#include "mesh_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using gencode::io::Mesh;

namespace {

std::string fixture(const std::string& name) { return std::string(GENCODE_TESTDATA_DIR) + "/formats/" + name; }

Mesh read_ok(const std::string& path, std::vector<std::string>* warnings = nullptr) {
  Mesh m;
  std::string error;
  bool ok = gencode::io::read_mesh(path, m, error, warnings);
  EXPECT_TRUE(ok) << error;
  EXPECT_TRUE(ok || !error.empty());
  return m;
}

std::string read_error(std::string_view data, std::string_view format) {
  Mesh m;
  std::string error;
  bool ok = gencode::io::read_mesh_from_memory(data, format, "input", m, error);
  EXPECT_FALSE(ok) << "accepted:\n" << data;
  EXPECT_FALSE(error.empty());
  return error;
}

uint64_t bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Exact equality, -0.0 and 0.0 told apart.
void expect_same(const Mesh& a, const Mesh& b) {
  EXPECT_EQ(a.dimension, b.dimension);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t i = 0; i < a.positions.size(); ++i)
    ASSERT_EQ(bits(a.positions[i]), bits(b.positions[i]))
        << "coordinate " << i << ": " << a.positions[i] << " vs " << b.positions[i];
  EXPECT_EQ(a.polygon_offsets, b.polygon_offsets);
  EXPECT_EQ(a.polygon_vertices, b.polygon_vertices);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.simplex_size, b.simplex_size);
  EXPECT_EQ(a.simplices, b.simplices);
}

void expect_positions(const Mesh& m, const std::vector<double>& expected) {
  ASSERT_EQ(m.positions.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(bits(m.positions[i]), bits(expected[i])) << "coordinate " << i << ": " << m.positions[i];
}

bool has_warning(const std::vector<std::string>& warnings, const std::string& part) {
  for (const std::string& w : warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Values whose shortest decimal forms are long, tiny, huge, negative zero and subnormal.
const std::vector<double> kAwkward = {
    0.1,   1.0 / 3.0, -2.0 / 3.0, 3.141592653589793, 1e-300, 5e-324, -0.0, 1.7976931348623157e308, 123456789.123456789,
    -1e22, 2.5e-8,    0};

// Builds binary PLY bodies byte by byte, independently of the writer.
struct Bytes {
  std::string data;
  bool big = false;
  template <typename T>
  void put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bool host_big = false;
    const uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    host_big = first == 0;
    if (big != host_big)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    data.append(reinterpret_cast<const char*>(b), sizeof(T));
  }
};

class MeshIoFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("mesh_io_" + std::string(info->name()) + "_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string put(const std::string& name, const std::string& content) const {
    std::ofstream(path(name), std::ios::binary) << content;
    return path(name);
  }
  Mesh round_trip(const Mesh& m, const std::string& name, bool double_precision = false) const {
    std::string error;
    EXPECT_TRUE(gencode::io::write_mesh(path(name), m, error, double_precision)) << error;
    Mesh back;
    EXPECT_TRUE(gencode::io::read_mesh(path(name), back, error)) << error;
    return back;
  }
  fs::path dir_;
};

// A mesh with every kind of content, to be trimmed to what each format holds.
Mesh awkward_mesh(uint32_t dimension) {
  Mesh m;
  m.dimension = dimension;
  for (size_t i = 0; i < 6 * dimension; ++i)
    m.positions.push_back(kAwkward[i % kAwkward.size()] * (i % 3 == 1 ? -1 : 1));
  m.polygon_offsets = {0, 3, 7, 12};
  m.polygon_vertices = {0, 1, 2, 2, 1, 3, 4, 0, 1, 2, 3, 5};
  return m;
}

// ---------------------------------------------------------------------------------------------
// Fixtures

TEST(MeshIoRead, ObjFixture) {
  std::vector<std::string> warnings;
  Mesh m = read_ok(fixture("cube.obj"), &warnings);
  EXPECT_EQ(m.dimension, 3u);
  EXPECT_EQ(m.vertex_count(), 9u);
  expect_positions(m, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 0.5, -1e-3, 250});
  EXPECT_EQ(m.polygon_offsets, (std::vector<uint32_t>{0, 4, 8, 12, 16, 19, 22}));
  EXPECT_EQ(m.polygon_vertices,
            (std::vector<uint32_t>{0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 2, 7, 6}));
  EXPECT_EQ(m.edges, (std::vector<uint32_t>{0, 1, 1, 2, 6, 7}));
  EXPECT_EQ(m.simplex_size, 0u);
  EXPECT_TRUE(m.simplices.empty());
  EXPECT_TRUE(has_warning(warnings, ":25: ignored statement 'p'")) << (warnings.empty() ? "" : warnings[0]);
}

TEST(MeshIoRead, ObjCrlfAndForwardReferences) {
  Mesh m;
  std::string error;
  ASSERT_TRUE(
      gencode::io::read_mesh_from_memory("f 1 2 3\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\n", "obj", "crlf", m, error))
      << error;
  EXPECT_EQ(m.vertex_count(), 3u);
  EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{0, 1, 2}));
  // No trailing newline, tabs, a comment right after a number.
  ASSERT_TRUE(gencode::io::read_mesh_from_memory("v\t1 2 3#c\nv 4 5 6\nv 7 8 9\nf 1 2 3", "obj", "x", m, error))
      << error;
  expect_positions(m, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  EXPECT_EQ(m.polygon_count(), 1u);
}

TEST(MeshIoRead, OffHeaderOnCountLine) {
  Mesh m = read_ok(fixture("square.off"));
  EXPECT_EQ(m.dimension, 3u);
  expect_positions(m, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  EXPECT_EQ(m.polygon_offsets, (std::vector<uint32_t>{0, 3, 6}));
  EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(MeshIoRead, OffColours) {
  Mesh m = read_ok(fixture("coloured.off"));
  expect_positions(m, {0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 1, 1, -0.25});
  EXPECT_EQ(m.polygon_offsets, (std::vector<uint32_t>{0, 4, 7}));
  EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{0, 1, 2, 3, 0, 1, 4}));
}

TEST(MeshIoRead, NOff) {
  Mesh m = read_ok(fixture("simplex4d.off"));
  EXPECT_EQ(m.dimension, 4u);
  expect_positions(m, {0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 4}));
}

TEST(MeshIoRead, FourOff) {
  Mesh m = read_ok(fixture("homogeneous.off"));
  EXPECT_EQ(m.dimension, 4u);
  expect_positions(m, {0, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0, 2});
  EXPECT_EQ(m.polygon_count(), 1u);
  Mesh n;
  std::string error;
  ASSERT_TRUE(gencode::io::read_mesh_from_memory("4nOFF 2\n1 0 0\n1 2 3\n", "off", "x", n, error)) << error;
  EXPECT_EQ(n.dimension, 3u);
  expect_positions(n, {1, 2, 3});
}

TEST(MeshIoRead, PlyAsciiSkipsProperties) {
  std::vector<std::string> warnings;
  Mesh m = read_ok(fixture("skip.ply"), &warnings);
  EXPECT_EQ(m.dimension, 3u);
  expect_positions(m, {0, 0, 0, 1, 0, 0, 1, 1, 0.5, 0, 1, -1.5});
  EXPECT_EQ(m.polygon_offsets, (std::vector<uint32_t>{0, 3, 7}));
  EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1}));
  EXPECT_TRUE(has_warning(warnings, "element 'material' ignored"));
}

TEST(MeshIoRead, PlyAsciiElementOrderAndTypes) {
  Mesh m = read_ok(fixture("order.ply"));
  expect_positions(m, {-3, 0.125, -128, 32767, 1e-3, 127, 0, 0, 0});
  EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{2, 1, 0}));
  EXPECT_EQ(m.edges, (std::vector<uint32_t>{0, 1, 1, 2}));
}

// Every scalar type, a list on the vertex, a skipped element with a list, in both byte orders.
std::string binary_ply(bool big) {
  std::string header = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\n"
                       "element vertex 3\n"
                       "property char a\nproperty double x\nproperty ushort b\nproperty float y\n"
                       "property list uchar short n\nproperty int z\nproperty uint c\nproperty uchar d\n"
                       "element face 2\n"
                       "property list ushort uint vertex_indices\nproperty int16 e\n"
                       "element strip 1\nproperty list int int index\n"
                       "end_header\n";
  Bytes b;
  b.big = big;
  for (int i = 0; i < 3; ++i) {
    b.put<int8_t>(-1);
    b.put<double>(0.1 * i);
    b.put<uint16_t>(65535);
    b.put<float>(-0.5f * float(i));
    b.put<uint8_t>(uint8_t(i));
    for (int k = 0; k < i; ++k) b.put<int16_t>(-7);
    b.put<int32_t>(-100000 * i);
    b.put<uint32_t>(4000000000u);
    b.put<uint8_t>(9);
  }
  b.put<uint16_t>(3);
  for (uint32_t v : {0u, 1u, 2u}) b.put<uint32_t>(v);
  b.put<int16_t>(1);
  b.put<uint16_t>(4);
  for (uint32_t v : {2u, 1u, 0u, 1u}) b.put<uint32_t>(v);
  b.put<int16_t>(2);
  b.put<int32_t>(2);
  b.put<int32_t>(5);
  b.put<int32_t>(6);
  return header + b.data;
}

TEST_F(MeshIoFiles, PlyBinaryBothByteOrders) {
  for (bool big : {false, true}) {
    std::vector<std::string> warnings;
    Mesh m = read_ok(put(big ? "be.ply" : "le.ply", binary_ply(big)), &warnings);
    expect_positions(m, {0, -0.0, 0, 0.1, -0.5, -100000, 0.2, -1.0, -200000});
    EXPECT_EQ(m.polygon_offsets, (std::vector<uint32_t>{0, 3, 7}));
    EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 0, 1}));
    EXPECT_TRUE(has_warning(warnings, "element 'strip' ignored"));
  }
}

TEST(MeshIoRead, PlyPointCloud) {
  Mesh m;
  std::string error;
  Bytes b;
  for (float x : {1.5f, -2.0f, 3.25f, 0.0f, 1e-30f, -1e30f}) b.put<float>(x);
  std::string data =
      "ply\r\nformat binary_little_endian 1.0\r\ncomment crlf header\r\nelement vertex 2\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\nend_header\r\n" +
      b.data;
  ASSERT_TRUE(gencode::io::read_mesh_from_memory(data, "ply", "cloud", m, error)) << error;
  expect_positions(m, {1.5, -2.0, 3.25, 0.0, double(1e-30f), double(-1e30f)});
  EXPECT_TRUE(m.polygon_offsets.empty());
}

TEST(MeshIoRead, TetgenNodeWithEle) {
  Mesh m = read_ok(fixture("tet.node"));
  EXPECT_EQ(m.dimension, 3u);
  expect_positions(m, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1});
  EXPECT_EQ(m.simplex_size, 4u);
  EXPECT_EQ(m.simplices, (std::vector<uint32_t>{0, 1, 2, 3, 1, 2, 3, 4}));
  EXPECT_TRUE(m.polygon_offsets.empty());
  expect_same(read_ok(fixture("tet.ele")), m);
}

TEST(MeshIoRead, TetgenOneBased) {
  Mesh m = read_ok(fixture("square1.ele"));
  EXPECT_EQ(m.dimension, 2u);
  expect_positions(m, {0, 0, 1, 0, 1, 1, 0, 1});
  EXPECT_EQ(m.simplex_size, 3u);
  EXPECT_EQ(m.simplices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(MeshIoRead, TetgenPointsOnly) {
  Mesh m = read_ok(fixture("points4d.node"));
  EXPECT_EQ(m.dimension, 4u);
  expect_positions(m, {0.1, 0.2, 0.3, 0.4, -1, -2, -3, -4, 1e-300, 5e-324, -0.0, 1.7976931348623157e308});
  EXPECT_EQ(m.simplex_size, 0u);
  EXPECT_TRUE(m.simplices.empty());
}

TEST(MeshIoRead, MeditTetrahedra) {
  std::vector<std::string> warnings;
  Mesh m = read_ok(fixture("tet.mesh"), &warnings);
  EXPECT_EQ(m.dimension, 3u);
  expect_positions(m, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1});
  EXPECT_EQ(m.simplex_size, 4u);
  EXPECT_EQ(m.simplices, (std::vector<uint32_t>{0, 1, 2, 3, 1, 2, 3, 4}));
  EXPECT_TRUE(m.polygon_offsets.empty());
  EXPECT_TRUE(has_warning(warnings, "ignored section 'Corners'"));
  EXPECT_TRUE(has_warning(warnings, "ignored 1 triangles (kept the 2 tetrahedra)"));
}

TEST(MeshIoRead, MeditTwoDimensionalQuads) {
  Mesh m = read_ok(fixture("quads2d.mesh"));
  EXPECT_EQ(m.dimension, 2u);
  expect_positions(m, {0, 0, 1, 0, 2, 0, 0, 1, 1, 1, 2, 1});
  EXPECT_EQ(m.polygon_offsets, (std::vector<uint32_t>{0, 4, 8}));
  EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{0, 1, 4, 3, 1, 2, 5, 4}));
  EXPECT_EQ(m.simplex_size, 2u);
  EXPECT_EQ(m.simplices, (std::vector<uint32_t>{0, 1, 1, 2, 2, 5}));
}

TEST(MeshIoRead, ExtensionIsCaseInsensitive) {
  Mesh m;
  std::string error;
  EXPECT_FALSE(gencode::io::read_mesh(fixture("nothing.OBJ"), m, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  EXPECT_FALSE(gencode::io::read_mesh(fixture("cube.stl"), m, error));
  EXPECT_NE(error.find("unknown mesh format"), std::string::npos) << error;
}

TEST_F(MeshIoFiles, UppercaseExtensionsAndCompanions) {
  std::string node = put("TET.NODE", slurp(fixture("tet.node")));
  put("TET.ELE", slurp(fixture("tet.ele")));
  Mesh m = read_ok(node);
  EXPECT_EQ(m.simplex_count(), 2u);
  Mesh obj = read_ok(put("Cube.Obj", slurp(fixture("cube.obj"))));
  EXPECT_EQ(obj.polygon_count(), 6u);
}

TEST_F(MeshIoFiles, FailureLeavesMeshAndNamesFileAndLine) {
  Mesh m = read_ok(fixture("square.off"));
  Mesh before = m;
  std::string bad = put("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 x\n");
  std::string error;
  EXPECT_FALSE(gencode::io::read_mesh(bad, m, error));
  EXPECT_EQ(error.rfind(bad + ":3: ", 0), 0u) << error;
  expect_same(m, before);
}

// ---------------------------------------------------------------------------------------------
// Round trips

TEST_F(MeshIoFiles, RoundTripObj) {
  Mesh m = read_ok(fixture("cube.obj"));
  for (size_t i = 0; i < m.positions.size(); ++i) m.positions[i] += kAwkward[i % kAwkward.size()];
  m.positions[5] = -0.0;
  m.positions[6] = 5e-324;
  m.edges = {0, 1, 1, 2, 2, 3, 5, 4, 4, 5, 4, 5, 8, 0};  // chains, a break, a repeated edge
  expect_same(round_trip(m, "a.obj"), m);
  // Simplices become what OBJ holds: triangles are faces, edges are lines.
  Mesh tri;
  tri.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  tri.simplex_size = 3;
  tri.simplices = {0, 1, 2};
  Mesh back = round_trip(tri, "t.obj");
  EXPECT_EQ(back.polygon_vertices, tri.simplices);
  EXPECT_TRUE(back.simplices.empty());
}

TEST_F(MeshIoFiles, RoundTripOff) {
  Mesh m = awkward_mesh(3);
  expect_same(round_trip(m, "a.off"), m);
  for (uint32_t d : {1u, 2u, 4u, 16u}) {
    Mesh n = awkward_mesh(d);
    expect_same(round_trip(n, "n" + std::to_string(d) + ".off"), n);
  }
  Mesh points;
  points.positions = {1, 2, 3};
  expect_same(round_trip(points, "p.off"), points);
}

TEST_F(MeshIoFiles, RoundTripPly) {
  Mesh m = awkward_mesh(3);
  m.edges = {0, 5, 5, 3};
  Mesh doubles = round_trip(m, "d.ply", true);
  expect_same(doubles, m);
  // float32: exact for values a float holds; a 300-gon needs a 32-bit list count.
  Mesh f;
  for (int i = 0; i < 300; ++i) {
    f.positions.push_back(double(std::cos(i * 0.021f)));
    f.positions.push_back(double(float(i) * 0.1f));
    f.positions.push_back(i % 2 ? -0.0 : double(1e-40f));
    f.polygon_vertices.push_back(uint32_t(i));
  }
  f.polygon_offsets = {0, 300, 303};
  f.polygon_vertices.insert(f.polygon_vertices.end(), {7, 8, 9});
  f.edges = {299, 0};
  expect_same(round_trip(f, "f.ply"), f);
  // Writing float32 is lossy for doubles, but must not be worse than rounding.
  m.positions[7] = 1e38;  // the one value out of float32 range
  Mesh lossy = round_trip(m, "l.ply");
  for (size_t i = 0; i < m.positions.size(); ++i)
    EXPECT_EQ(bits(lossy.positions[i]), bits(double(float(m.positions[i])))) << i;
}

TEST_F(MeshIoFiles, RoundTripTetgen) {
  Mesh m;
  m.dimension = 4;
  for (size_t i = 0; i < 7 * 4; ++i) m.positions.push_back(kAwkward[(i * 5) % kAwkward.size()]);
  m.simplex_size = 5;
  m.simplices = {0, 1, 2, 3, 4, 6, 5, 4, 3, 2};
  expect_same(round_trip(m, "four.node"), m);
  expect_same(read_ok(path("four.ele")), m);
  EXPECT_EQ(slurp(path("four.node")).substr(0, 9), "7 4 0 0\n0");

  Mesh curve;
  curve.dimension = 1;
  curve.positions = {0.5, -0.25, 1e10};
  curve.simplex_size = 2;
  curve.simplices = {0, 1, 1, 2};
  expect_same(round_trip(curve, "curve.ele"), curve);

  // Quads become a .ele of 4 nodes, edges one of 2: both read back as simplices.
  Mesh quads = read_ok(fixture("cube.obj"));
  quads.polygon_offsets.resize(5);
  quads.polygon_vertices.resize(16);
  quads.edges.clear();
  Mesh back = round_trip(quads, "quads.node");
  EXPECT_EQ(back.simplex_size, 4u);
  EXPECT_EQ(back.simplices, quads.polygon_vertices);
  Mesh lines;
  lines.positions = {0, 0, 0, 1, 1, 1};
  lines.edges = {0, 1};
  back = round_trip(lines, "lines.node");
  EXPECT_EQ(back.simplex_size, 2u);
  EXPECT_EQ(back.simplices, lines.edges);

  // Points only: the .ele left from the quads must not come back with them.
  Mesh points = awkward_mesh(5);
  points.polygon_offsets.clear();
  points.polygon_vertices.clear();
  expect_same(round_trip(points, "quads.node"), points);
  EXPECT_FALSE(fs::exists(path("quads.ele")));
}

TEST_F(MeshIoFiles, RoundTripMedit) {
  Mesh m = read_ok(fixture("tet.mesh"));
  for (size_t i = 0; i < m.positions.size(); ++i) m.positions[i] = kAwkward[i % kAwkward.size()];
  m.polygon_offsets = {0, 4};
  m.polygon_vertices = {0, 1, 4, 3};
  expect_same(round_trip(m, "t.mesh"), m);
  Mesh surface = read_ok(fixture("square.off"));
  surface.simplex_size = 3;
  surface.simplices = surface.polygon_vertices;
  surface.polygon_offsets.clear();
  surface.polygon_vertices.clear();
  expect_same(round_trip(surface, "s.mesh"), surface);
  Mesh edges;
  edges.positions = {0, 0, 0, 1, 2, 3};
  edges.simplex_size = 2;
  edges.simplices = {0, 1, 1, 0};
  expect_same(round_trip(edges, "e.MESH"), edges);
}

// Outputs far larger than the writers' 256 KiB chunk (each is passed to the file in pieces):
// every format reads back the same mesh, and a writer's file is complete when it returns.
TEST_F(MeshIoFiles, LargeOutputsRoundTripInChunks) {
  constexpr uint32_t kSide = 160;  // 25921 vertices, 51200 triangles: 0.9 MB of binary PLY
  Mesh m;
  for (uint32_t y = 0; y <= kSide; ++y)
    for (uint32_t x = 0; x <= kSide; ++x)
      m.positions.insert(m.positions.end(), {double(x) * 0.25, double(y) * -0.5, double((x * 7 + y * 3) % 11)});
  m.polygon_offsets.push_back(0);
  for (uint32_t y = 0; y < kSide; ++y)
    for (uint32_t x = 0; x < kSide; ++x) {
      const uint32_t a = y * (kSide + 1) + x;
      m.polygon_vertices.insert(m.polygon_vertices.end(), {a, a + 1, a + kSide + 2, a, a + kSide + 2, a + kSide + 1});
      m.polygon_offsets.push_back(uint32_t(m.polygon_vertices.size()) - 3);
      m.polygon_offsets.push_back(uint32_t(m.polygon_vertices.size()));
    }
  const size_t chunk = size_t(1) << 18;
  for (const char* name : {"big.obj", "big.off", "big.ply"}) {
    expect_same(round_trip(m, name), m);
    EXPECT_GT(fs::file_size(path(name)), 3 * chunk) << name;
  }
  expect_same(round_trip(m, "big_double.ply", true), m);
  Mesh tri = m;  // Medit and .node/.ele give triangles back as simplices
  tri.simplex_size = 3;
  tri.simplices = tri.polygon_vertices;
  tri.polygon_offsets.clear();
  tri.polygon_vertices.clear();
  for (const char* name : {"big.mesh", "big.ele"}) expect_same(round_trip(tri, name), tri);
  for (const char* name : {"big.mesh", "big.ele", "big.node"}) EXPECT_GT(fs::file_size(path(name)), chunk) << name;
  // One polygon of 70000 vertices (its record alone is larger than a chunk) among triangles.
  Mesh polygon;
  polygon.polygon_offsets = {0};
  for (uint32_t i = 0; i < 70000; ++i) {
    polygon.positions.insert(polygon.positions.end(), {double(i % 977), double(i / 977), 0.5});
    polygon.polygon_vertices.push_back(i);
  }
  polygon.polygon_offsets.push_back(70000);
  for (uint32_t i = 0; i + 2 < 3000; i += 3) {
    polygon.polygon_vertices.insert(polygon.polygon_vertices.end(), {i, i + 1, i + 2});
    polygon.polygon_offsets.push_back(uint32_t(polygon.polygon_vertices.size()));
  }
  expect_same(round_trip(polygon, "polygon.ply"), polygon);
  expect_same(round_trip(polygon, "polygon.obj"), polygon);
}

TEST_F(MeshIoFiles, WritersRefuseWhatTheFormatCannotHold) {
  std::string error;
  auto refuses = [&](const Mesh& m, const std::string& name, const char* why, bool dp = false) {
    EXPECT_FALSE(gencode::io::write_mesh(path(name), m, error, dp)) << name;
    EXPECT_NE(error.find(why), std::string::npos) << name << ": " << error;
    EXPECT_FALSE(fs::exists(path(name))) << name << ": a refused mesh leaves no file";
  };
  Mesh flat = awkward_mesh(2);
  refuses(flat, "a.obj", "3-D");
  refuses(flat, "a.ply", "3-D");
  refuses(flat, "a.mesh", "3-D");
  Mesh tets = read_ok(fixture("tet.node"));
  refuses(tets, "t.obj", "simplices of size 4");
  refuses(tets, "t.off", "faces only");
  refuses(tets, "t.ply", "simplices of size 4");
  Mesh cube = read_ok(fixture("cube.obj"));
  refuses(cube, "c.off", "faces only");
  refuses(cube, "c.node", "one kind of cell");
  cube.edges.clear();
  refuses(cube, "c.node", "one size");
  EXPECT_TRUE(gencode::io::write_mesh(path("c.mesh"), cube, error)) << error;
  Mesh penta = awkward_mesh(3);
  refuses(penta, "p.mesh", "triangles and quadrilaterals only");
  Mesh points;
  points.positions = {0, 0, 0};
  refuses(points, "p.ele", "no cells");
  Mesh big;
  big.positions = {1e300, 0, 0};
  refuses(big, "b.ply", "float32");
  EXPECT_TRUE(gencode::io::write_mesh(path("b.ply"), big, error, true)) << error;
  refuses(points, "p.stl", "unknown mesh format");
  refuses(points, "missing_dir/p.obj", "cannot create");
}

TEST_F(MeshIoFiles, WritersValidate) {
  std::string error;
  auto invalid = [&](const Mesh& m, const char* why) {
    EXPECT_FALSE(gencode::io::validate_mesh(m, error));
    EXPECT_NE(error.find(why), std::string::npos) << error;
    EXPECT_FALSE(gencode::io::write_mesh(path("v.node"), m, error));
    EXPECT_NE(error.find(why), std::string::npos) << error;
  };
  Mesh m = awkward_mesh(3);
  ASSERT_TRUE(gencode::io::validate_mesh(m, error)) << error;
  Mesh bad = m;
  bad.positions[4] = std::numeric_limits<double>::quiet_NaN();
  invalid(bad, "not finite");
  bad = m;
  bad.polygon_vertices[2] = 6;
  invalid(bad, "polygon 0 refers to vertex 6 of 6");
  bad = m;
  bad.polygon_offsets.back() = 11;
  invalid(bad, "last polygon offset");
  bad = m;
  bad.polygon_offsets = {0, 2, 12};
  invalid(bad, "fewer than 3");
  bad = m;
  bad.edges = {1};
  invalid(bad, "odd number");
  bad = m;
  bad.simplex_size = 0;
  bad.simplices = {1, 2};
  invalid(bad, "simplex size 0");
  bad = m;
  bad.simplex_size = 2;
  bad.simplices = {1, 7};
  invalid(bad, "simplex 0 refers to vertex 7");
  bad = m;
  bad.dimension = 17;
  invalid(bad, "dimension 17");
  bad = m;
  bad.positions.pop_back();
  invalid(bad, "multiple of the dimension");
}

TEST(MeshIoTriangulate, FansInPlace) {
  Mesh m = awkward_mesh(3);  // a triangle, a quad, a pentagon
  EXPECT_EQ(gencode::io::triangulate_polygons(m), 2u);
  EXPECT_EQ(m.polygon_offsets, (std::vector<uint32_t>{0, 3, 6, 9, 12, 15, 18}));
  EXPECT_EQ(m.polygon_vertices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4, 0, 1, 2, 0, 2, 3, 0, 3, 5}));
  EXPECT_EQ(gencode::io::triangulate_polygons(m), 0u);
  Mesh empty;
  EXPECT_EQ(gencode::io::triangulate_polygons(empty), 0u);
  EXPECT_TRUE(empty.polygon_offsets.empty());
}

// ---------------------------------------------------------------------------------------------
// Hostile input

struct Bad {
  const char* format;
  std::string data;
  const char* message;  // part of the expected message
};

TEST(MeshIoHostile, TextInputsAreRefusedWithAReason) {
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  const std::string medit = "MeshVersionFormatted 1\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n";
  const std::string ply3 =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
      v3;
  const std::vector<Bad> cases = {
      {"obj", "v 1 2\n", ":1: missing vertex coordinate"},
      {"obj", "v 1 2 nan\n", "'nan' is not finite"},
      {"obj", "v 1 2 -inf\n", "not finite"},
      {"obj", "v 1 2 1e999\n", "'1e999' is not a valid vertex coordinate"},
      {"obj", "v 1 2 3x\n", "not a valid"},
      {"obj", "v 0 0 0\nf 1 1\n", ":2: face has 2 vertices"},
      {"obj", "v 0 0 0\nf 1 1 0\n", "vertex index 0"},
      {"obj", "v 0 0 0\nf 1 1 -2\n", "points before the first vertex"},
      {"obj", "v 0 0 0\nf 1 1 -9223372036854775808\n", "before the first vertex"},
      {"obj", "v 0 0 0\nf 1 1 5\nv 0 0 0\n", ":2: vertex index 5 is out of range: the file has 2 vertices"},
      {"obj", "v 0 0 0\nf 1 1 99999999999999999999\n", "not a valid vertex reference"},
      {"obj", "v 0 0 0\nf 1 1 4294967297\n", "too large"},
      {"obj", "v 0 0 0\nf 1 1 a\n", "'a' is not a valid vertex reference"},
      {"obj", "v 0 0 0\nl 1\n", "line has 1 vertices"},
      {"off", "", "empty file"},
      {"off", "OFF\n1000000000 1000000000 0\n0 0 0\n", "header declares 1000000000 vertices"},
      {"off", "OFF\n3 1000000000 0\n" + v3, "header declares 1000000000 faces"},
      {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n# the rest is missing\n", "file ends after 2 of 3 vertices"},
      {"off", "OFF\n3 1 0\n" + v3 + "3 0 1 3\n", ":6: vertex index 3 is out of range"},
      {"off", "OFF\n3 1 0\n" + v3 + "3 0 1 -1\n", "vertex index -1 is out of range"},
      {"off", "OFF\n3 1 0\n" + v3 + "4000000000 0 1 2\n", "missing vertex index"},
      {"off", "OFF\n3 1 0\n" + v3 + "99999999999 0 1 2\n", "face size 99999999999 is too large"},
      {"off", "OFF\n3 1 0\n" + v3 + "2 0 1\n", "face has 2 vertices"},
      {"off", "OFF\n3 2 0\n" + v3 + "3 0 1 2\n", "file ends after 1 of 2 faces"},
      {"off", "OFF\n-3 1 0\n", "vertex count -3 is negative"},
      {"off", "nOFF\n17\n1 0 0\n", "dimension 17"},
      {"off", "nOFF\n0\n1 0 0\n", "dimension 0"},
      {"off", "4nOFF 16\n1 0 0\n", "more than 16"},
      {"off", "OFF BINARY\n\1\2\3", "binary OFF is not supported"},
      {"off", "XOFF\n", "unknown OFF keyword"},
      {"off", "ply\n", "not an OFF file"},
      {"off", "OFF\n1 0 0\nnan 0 0\n", "not finite"},
      {"off", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ":3: missing vertex coordinate"},
      {"off", "OFF\n3 x 0\n", "'x' is not a valid face count"},
      {"ply", "", "not a PLY file"},
      {"ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no end_header"},
      {"ply", "ply\nelement vertex 0\nend_header\n", "no format"},
      {"ply",
       "ply\nformat ascii 1.0\nelement vertex 99999999\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n0 0 0\n",
       "header declares 99999999 vertex records"},
      {"ply",
       "ply\nformat ascii 1.0\nelement vertex 18446744073709551615\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n",
       "too many vertices"},
      {"ply", "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nend_header\n",
       "not a valid element count"},
      {"ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "unknown type 'float128'"},
      {"ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\nend_header\n",
       "not an integer type"},
      {"ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "property before any element"},
      {"ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
       "no scalar property 'z'"},
      {"ply", "ply\nformat utf8 1.0\nend_header\n", "unknown format"},
      {"ply", "ply\nformat ascii 1.0\nend_header\n", "no vertex element"},
      {"ply", ply, "header declares more data than the 18 bytes that follow"},
      {"ply", ply3 + "0 0 0\n1 0 0\n0 1          \n", "vertex 2 (line 11): data ends where coordinate"},
      {"ply", ply3 + "0 0 0\n1 0 0\n0 0 nan\n", "vertex 2 (line 10): coordinate is not finite"},
      {"ply", ply + "3 0 1 5\n", "face 0: vertex index 5 is out of range: the file has 3 vertices"},
      {"ply", ply + "3 0 1 -1\n", "vertex index -1 is out of range"},
      {"ply", ply + "2 0 1\n", "face has 2 vertices"},
      {"ply", ply + "-2 0 1\n", "list count -2 is negative"},
      {"ply", ply + "4 0 1 2\n", "data ends where vertex index was expected"},
      {"ply", ply + "3 0 1 x\n", "vertex index is not a number"},
      {"node", "", "empty file"},
      {"node", "99999999 3 0 0\n0 0 0 0\n", "header declares 99999999 points"},
      {"node", "2 3 0 0\n0 0 0 0\n2 1 1 1\n", ":3: point id 2; expected 1"},
      {"node", "1 3 0 0\n5 0 0 0\n", "first point id is 5"},
      {"node", "1 0 0 0\n0\n", "dimension 0 is not in 1..16"},
      {"node", "1 17 0 0\n", "dimension 17"},
      {"node", "2 3 0 0\n0 0 0 0\n# the rest is missing\n", "file ends after 1 of 2 points"},
      {"node", "1 3 0 0\n0 0 0\n", ":2: missing coordinate"},
      {"node", "1 3 -1 0\n0 0 0 0\n", "attribute count -1 is negative"},
      {"node", "1 3 0 0\n0 0 0 1e400\n", "not a valid coordinate"},
      {"mesh", "", "no Dimension"},
      {"mesh", "MeshVersionFormatted 1\nDimension 3\nVertices\n99999999\n0 0 0 0\n", "header declares 99999999"},
      {"mesh", "Vertices\n1\n0 0 0 0\n", "Vertices before Dimension"},
      {"mesh", medit + "Triangles\n1\n1 2 0 0\nEnd\n", "vertex index 0 is out of range 1..3"},
      {"mesh", medit + "Tetrahedra\n1\n1 2 3 4 0\nEnd\n", "vertex index 4 is out of range"},
      {"mesh", medit + "Edges\n2\n1 2 0\n# the rest is missing\n", "file ends where vertex index"},
      {"mesh", medit + "Vertices\n1\n0 0 0 0\n", "second Vertices"},
      {"mesh", "Dimension 4\n", "dimension 4 is not 2 or 3"},
      {"mesh", "Dimension 3\nTriangles\n1\n1 2 3 0\n", "Triangles before Vertices"},
      {"mesh", "Dimension 3\nVertices\n2\n0 0 0 0\n1 0 # the rest is missing",
       "file ends where coordinate of vertex 2"},
      {"mesh", "Dimension 3\nVertices\n1\n0 0 nan 0\n", "not finite"},
      {"mesh", "Dimension 3\n5 5 5\n", "number '5' outside any section"},
      {"mesh", medit + "Triangles\n1\n1 2 3 0 4\nEnd\n", "number '4' outside any section"},
      {"mesh", "Dimension 3\nVertices\n-1\n", "vertex count -1 is negative"},
      {"gltf", "{}", "unknown mesh format"},
  };
  for (const Bad& c : cases) {
    std::string error = read_error(c.data, c.format);
    EXPECT_NE(error.find(c.message), std::string::npos) << c.format << " input:\n" << c.data << "\ngave: " << error;
    EXPECT_EQ(error.rfind("input", 0), 0u) << error;  // names the input
  }
}

TEST(MeshIoHostile, BinaryPlyIsRefusedWithAReason) {
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\n";
  Bytes vertices;
  for (int i = 0; i < 9; ++i) vertices.put<float>(float(i));
  auto with_face = [&](const char* list, const Bytes& face) {
    return head + "element face 1\nproperty list " + list + " vertex_indices\nend_header\n" + vertices.data + face.data;
  };
  Bytes huge;
  huge.put<uint32_t>(0xFFFFFFFFu);
  huge.put<int32_t>(0);
  Bytes negative;
  negative.put<int8_t>(-3);
  Bytes out_of_range;
  out_of_range.put<uint8_t>(3);
  for (int32_t v : {0, 1, 3}) out_of_range.put<int32_t>(v);
  Bytes negative_index;
  negative_index.put<uint8_t>(3);
  for (int32_t v : {0, 1, -1}) negative_index.put<int32_t>(v);
  Bytes nan;
  nan.put<float>(std::numeric_limits<float>::quiet_NaN());
  Bytes big_index;
  big_index.big = true;
  big_index.put<uint8_t>(3);
  for (uint32_t v : {0u, 1u, 7u}) big_index.put<uint32_t>(v);
  std::string big_head = head;
  big_head.replace(big_head.find("little"), 6, "big");
  Bytes big_vertices;
  big_vertices.big = true;
  for (int i = 0; i < 9; ++i) big_vertices.put<float>(float(i));

  const std::vector<Bad> cases = {
      {"ply", head + "end_header\n" + vertices.data.substr(0, 30), "header declares"},
      {"ply", head + "end_header\n" + vertices.data.substr(0, 32) + nan.data, "coordinate is not finite"},
      {"ply", with_face("uint int", huge), "data ends where vertex index"},
      {"ply", with_face("char int", negative), "list count -3 is negative"},
      {"ply", with_face("uchar int", out_of_range), "face 0: vertex index 3 is out of range"},
      {"ply", with_face("uchar int", negative_index), "vertex index -1 is out of range"},
      {"ply",
       big_head + "element face 1\nproperty list uchar uint vertex_indices\nend_header\n" + big_vertices.data +
           big_index.data,
       "vertex index 7 is out of range"},
      {"ply", head + "element face 4294967295\nproperty list uchar int vertex_indices\nend_header\n" + vertices.data,
       "header declares 4294967295 face records"},
      {"ply", head + "element junk 4294967296\nproperty double j\nend_header\n" + vertices.data, "header declares"},
  };
  for (const Bad& c : cases) {
    std::string error = read_error(c.data, c.format);
    EXPECT_NE(error.find(c.message), std::string::npos) << "gave: " << error;
  }
  // An element without properties takes no bytes, whatever its count.
  Mesh m;
  std::string error;
  EXPECT_TRUE(gencode::io::read_mesh_from_memory(
      head + "element nothing 18446744073709551615\nend_header\n" + vertices.data, "ply", "x", m, error))
      << error;
  EXPECT_EQ(m.vertex_count(), 3u);
}

TEST_F(MeshIoFiles, EleIsCheckedAgainstItsNode) {
  const std::string node = "3 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n";
  const std::string node1 = "3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1 3 0\n0 0 1 3\n", ":2: vertex index 3 is out of range: the points have ids 0..2"},
      {"1 3 0\n0 0 1 -1\n", "vertex index -1 is out of range"},
      {"1 3 0\n0 0 1 -9223372036854775808\n", "out of range"},
      {"1 0 0\n", "nodes per cell 0"},
      {"1 18 0\n", "nodes per cell 18"},
      {"4000000000 3 0\n0 0 1 2\n", "header declares 4000000000 cells"},
      {"2 3 0\n0 0 1 2\n# the rest is missing\n", "file ends after 1 of 2 cells"},
      {"1 3 0\n0 0 1\n", ":2: missing vertex index"},
      {"", "empty file"},
  };
  put("m.node", node);
  for (const auto& [ele, message] : cases) {
    std::string path = put("m.ele", ele);
    for (const std::string& p : {path, this->path("m.node")}) {
      Mesh m;
      std::string error;
      EXPECT_FALSE(gencode::io::read_mesh(p, m, error)) << ele;
      EXPECT_NE(error.find(path + ":"), std::string::npos) << error;
      EXPECT_NE(error.find(message), std::string::npos) << ele << " gave: " << error;
    }
  }
  put("one.node", node1);
  put("one.ele", "1 3 0\n1 1 2 0\n");
  Mesh m;
  std::string error;
  EXPECT_FALSE(gencode::io::read_mesh(path("one.ele"), m, error));
  EXPECT_NE(error.find("vertex index 0 is out of range: the points have ids 1..3"), std::string::npos) << error;
  put("lonely.ele", "1 3 0\n0 0 1 2\n");
  EXPECT_FALSE(gencode::io::read_mesh(path("lonely.ele"), m, error));
  EXPECT_NE(error.find("lonely.node: cannot open"), std::string::npos) << error;
  EXPECT_FALSE(gencode::io::read_mesh(dir_.string() + "/.obj", m, error));  // a path that is a name only
  EXPECT_FALSE(gencode::io::read_mesh(dir_.string(), m, error));
  EXPECT_FALSE(error.empty());
}

// Every prefix and many random mutations of every fixture: each read either succeeds with a
// consistent mesh or fails with a message (the sanitizer build checks the "never a crash").
TEST(MeshIoHostile, TruncationsAndMutations) {
  std::vector<std::pair<std::string, std::string>> inputs;  // format, data
  for (const char* name : {"cube.obj", "square.off", "coloured.off", "simplex4d.off", "homogeneous.off", "skip.ply",
                           "order.ply", "tet.node", "square1.node", "points4d.node", "tet.mesh", "quads2d.mesh"}) {
    std::string n = name;
    inputs.emplace_back(n.substr(n.rfind('.') + 1), slurp(fixture(n)));
    ASSERT_FALSE(inputs.back().second.empty()) << name;
  }
  inputs.emplace_back("ply", binary_ply(false));
  inputs.emplace_back("ply", binary_ply(true));
  std::mt19937 rng(12345);
  const char alphabet[] = "0123456789 -+.e\n#/\r\tnOFFVvf";
  size_t accepted = 0, refused = 0;
  auto check = [&](const std::string& format, const std::string& data) {
    Mesh m;
    std::string error;
    std::vector<std::string> warnings;
    if (gencode::io::read_mesh_from_memory(data, format, "fuzz", m, error, &warnings)) {
      ++accepted;
      ASSERT_TRUE(gencode::io::validate_mesh(m, error)) << error << "\n" << data;
    } else {
      ++refused;
      ASSERT_FALSE(error.empty()) << data;
    }
  };
  for (const auto& [format, data] : inputs) {
    for (size_t n = 0; n < data.size(); ++n) check(format, data.substr(0, n));
    for (int trial = 0; trial < 2000; ++trial) {
      std::string mutated = data;
      int edits = 1 + int(rng() % 3);
      for (int e = 0; e < edits; ++e) {
        size_t at = rng() % mutated.size();
        switch (rng() % 4) {
          case 0: mutated[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
          case 1: mutated[at] = char(rng()); break;
          case 2: mutated.insert(at, 1 + rng() % 12, char('0' + rng() % 10)); break;
          default: mutated.erase(at, 1 + rng() % 4); break;
        }
        if (mutated.empty()) mutated = "9";
      }
      check(format, mutated);
    }
  }
  EXPECT_GT(accepted, 0u);
  EXPECT_GT(refused, 0u);
}

// ---------------------------------------------------------------------------------------------
// The shared corpus

struct ManifestRow {
  std::string vertices, cells, cell_dim, ambient_dim, topology;
};

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  for (;;) {
    size_t tab = line.find('\t', start);
    fields.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) return fields;
    start = tab + 1;
  }
}

// "faces by size 3:124,4:32228,5:10" in the topology column, as size -> count.
std::map<size_t, size_t> faces_by_size(const std::string& topology) {
  std::map<size_t, size_t> sizes;
  size_t at = topology.find("faces by size ");
  if (at == std::string::npos) return sizes;
  std::istringstream in(topology.substr(at + 14, topology.find(';', at) - at - 14));
  std::string item;
  while (std::getline(in, item, ','))
    sizes[std::stoul(item.substr(0, item.find(':')))] = std::stoul(item.substr(item.find(':') + 1));
  return sizes;
}

TEST(MeshIoCorpus, EveryMeshMatchesTheManifest) {
  const fs::path corpus = GENCODE_CORPUS_DIR;
  if (!fs::is_regular_file(corpus / "MANIFEST.tsv")) {
    // Without the corpus the fixture tests above cover every reader; this one has no manifest.
    std::printf("note: no corpus at %s: the manifest check has nothing to compare\n", corpus.string().c_str());
    return;
  }
  std::map<std::string, ManifestRow> manifest;
  std::ifstream in(corpus / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(split_tabs(line)[0], "path");
  ASSERT_EQ(split_tabs(line)[2], "vertices");
  ASSERT_EQ(split_tabs(line)[3], "cells");
  while (std::getline(in, line)) {
    std::vector<std::string> f = split_tabs(line);
    ASSERT_GE(f.size(), 7u) << line;
    manifest[f[0]] = {f[2], f[3], f[4], f[5], f[6]};
  }
  std::vector<std::string> files;
  for (const char* dir : {"surfaces", "polygons", "synthetic", "points", "volumes", "higher"}) {
    if (!fs::is_directory(corpus / dir)) continue;
    for (const auto& entry : fs::directory_iterator(corpus / dir)) {
      std::string ext = entry.path().extension().string();
      bool wanted = std::string(dir) == "volumes"  ? (ext == ".node" || ext == ".mesh")
                    : std::string(dir) == "higher" ? ext == ".node"
                                                   : true;
      if (wanted) files.push_back(std::string(dir) + "/" + entry.path().filename().string());
    }
  }
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 40u);
  for (const std::string& name : files) {
    SCOPED_TRACE(name);
    auto row = manifest.find(name);
    ASSERT_NE(row, manifest.end()) << "not in MANIFEST.tsv";
    Mesh m;
    std::string error;
    auto start = std::chrono::steady_clock::now();
    ASSERT_TRUE(gencode::io::read_mesh((corpus / name).string(), m, error)) << error;
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (name == "surfaces/horse.obj") std::printf("[ corpus   ] read %s in %.1f ms\n", name.c_str(), ms);
    ASSERT_TRUE(gencode::io::validate_mesh(m, error)) << error;
    EXPECT_EQ(std::to_string(m.vertex_count()), row->second.vertices);
    EXPECT_EQ(std::to_string(m.dimension), row->second.ambient_dim);
    std::string ext = name.substr(name.rfind('.'));
    if (ext == ".obj" || ext == ".ply") {
      EXPECT_EQ(std::to_string(m.polygon_count()), row->second.cells);
      EXPECT_TRUE(m.simplices.empty());
      EXPECT_TRUE(m.edges.empty());
      std::map<size_t, size_t> sizes;
      for (size_t i = 0; i < m.polygon_count(); ++i) ++sizes[m.polygon_offsets[i + 1] - m.polygon_offsets[i]];
      std::map<size_t, size_t> expected = faces_by_size(row->second.topology);
      if (expected.empty() && m.polygon_count()) expected[3] = m.polygon_count();  // surfaces are triangles
      EXPECT_EQ(sizes, expected);
    } else if (ext == ".node") {
      auto ele = manifest.find(name.substr(0, name.size() - 5) + ".ele");
      ASSERT_NE(ele, manifest.end());
      EXPECT_EQ(std::to_string(m.simplex_count()), ele->second.cells);
      EXPECT_EQ(std::to_string(m.simplex_size - 1), ele->second.cell_dim);
      EXPECT_TRUE(m.polygon_offsets.empty());
    } else if (ext == ".mesh") {
      // "59228 tets + 6502 boundary tris": the tetrahedra are kept, the boundary dropped.
      EXPECT_EQ(std::to_string(m.simplex_count()), row->second.cells.substr(0, row->second.cells.find(' ')));
      EXPECT_EQ(m.simplex_size, 4u);
      // The .mesh and the .node/.ele hold the same vertices and tetrahedra in the same order.
      Mesh tetgen;
      ASSERT_TRUE(
          gencode::io::read_mesh((corpus / (name.substr(0, name.size() - 5) + ".node")).string(), tetgen, error))
          << error;
      expect_same(m, tetgen);
    }
  }
}

// Real meshes of every kind through every writer that holds them exactly.
TEST_F(MeshIoFiles, CorpusRoundTrips) {
  // Real meshes from the shared corpus when it is there, else the repo's own real sample and
  // format fixtures.
  const bool have_corpus = fs::is_regular_file(fs::path(GENCODE_CORPUS_DIR) / "MANIFEST.tsv");
  const fs::path corpus = have_corpus ? fs::path(GENCODE_CORPUS_DIR) : fs::path(GENCODE_TESTDATA_DIR);
  const std::vector<const char*> names =
      have_corpus ? std::vector<const char*>{"surfaces/sphere642.obj",
                                             "polygons/suzanne.obj",
                                             "synthetic/degenerate.obj",
                                             "points/stanford-bunny_points.ply",
                                             "points/horse_points_binary.ply",
                                             "volumes/gear.mesh",
                                             "volumes/gear.node",
                                             "higher/delaunay4d_300.node",
                                             "higher/trefoil_knot.node",
                                             "higher/clifford_torus.node"}
                  : std::vector<const char*>{"samples/fandisk_points.ply", "formats/tet.mesh", "formats/tet.node",
                                             "formats/cube.obj", "formats/points4d.node"};
  size_t trips = 0;
  for (const char* name : names) {
    SCOPED_TRACE(name);
    if (!fs::exists(corpus / name)) continue;
    Mesh m = read_ok((corpus / name).string());
    bool flat = m.simplices.empty();
    bool quads_only = true;
    for (size_t i = 0; i < m.polygon_count(); ++i) quads_only &= m.polygon_offsets[i + 1] - m.polygon_offsets[i] == 4;
    std::vector<std::pair<std::string, bool>> targets;  // extension, double precision
    if (m.dimension == 3 && flat) targets.insert(targets.end(), {{"obj", false}, {"ply", true}});
    if (flat && m.edges.empty()) targets.push_back({"off", false});
    if (m.polygon_offsets.empty() && m.edges.empty()) targets.push_back({"node", false});
    if (m.dimension == 3 && quads_only && m.edges.empty() && m.simplex_size >= 2 && m.simplex_size <= 4)
      targets.push_back({"mesh", false});
    for (const auto& [ext, dp] : targets) {
      SCOPED_TRACE(ext);
      expect_same(round_trip(m, "trip." + ext, dp), m);
      ++trips;
    }
  }
  EXPECT_GE(trips, have_corpus ? 15u : 5u);
}

}  // namespace
