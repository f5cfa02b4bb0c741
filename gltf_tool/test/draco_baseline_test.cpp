// Tests for the Draco baseline (gltf_tool/draco_baseline.h).
//
// Two kinds of coordinates are used. "Exact" data sits on a 1/256 lattice inside a box whose
// largest side is exactly 4095: at 12 bits the quantisation step is then 1 and every float32
// operation in Draco's quantise/dequantise is exact, so the error bound is the strict 0.5 steps.
// "Generic" doubles additionally carry Draco's float32 rounding (input conversion, (p - min) *
// 1/step, q * step + min), a few 1e-4 steps at 12 bits, so those tests allow 1e-3.
#include "draco_baseline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using gencode::baseline::draco_mesh;
using gencode::baseline::draco_points;
using gencode::baseline::DracoResult;

namespace {

constexpr double kExactTol = 0.5 + 1e-6;
constexpr double kGenericTol = 0.5 + 1e-3;

// n random points on a 1/256 lattice in [0, 4095]^3, with two corners pinned so the bbox is exact.
std::vector<double> exact_cloud(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 4095 * 256);
  std::vector<double> v(3 * n);
  for (double& x : v) x = u(rng) / 256.0;
  for (int c = 0; c < 3; ++c) {
    v[c] = 0;
    v[3 + c] = 4095;
  }
  return v;
}

std::vector<double> generic_cloud(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(3 * n);
  for (size_t i = 0; i < n; ++i) {
    v[3 * i + 0] = 3.0 + 2.0 * u(rng);
    v[3 * i + 1] = -1.0 + 0.5 * u(rng);
    v[3 * i + 2] = u(rng);
  }
  return v;
}

struct TestMesh {
  std::vector<double> xyz;
  std::vector<uint32_t> tris;
  size_t n() const { return xyz.size() / 3; }
  size_t nt() const { return tris.size() / 3; }
};

// A (k+1) x (k+1) height-field grid with spacing 4095 / k (k divides 4095) and random lattice
// heights: "exact" coordinates, 2 k^2 triangles.
TestMesh exact_grid(int k, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 2000 * 256);
  const int s = 4095 / k;
  TestMesh m;
  for (int j = 0; j <= k; ++j)
    for (int i = 0; i <= k; ++i) {
      m.xyz.push_back(i * s);
      m.xyz.push_back(j * s);
      m.xyz.push_back(u(rng) / 256.0);
    }
  const auto id = [k](int i, int j) { return static_cast<uint32_t>(j * (k + 1) + i); };
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      m.tris.insert(m.tris.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.tris.insert(m.tris.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// A closed UV sphere (single pole vertices, so no duplicate positions): generic coordinates.
TestMesh uv_sphere(int rings, int segments, double radius) {
  const double pi = std::acos(-1.0);
  TestMesh m;
  m.xyz.insert(m.xyz.end(), {0, 0, radius});
  for (int r = 1; r < rings; ++r) {
    const double th = pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double ph = 2 * pi * s / segments;
      m.xyz.insert(m.xyz.end(),
                   {radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph), radius * std::cos(th)});
    }
  }
  m.xyz.insert(m.xyz.end(), {0, 0, -radius});
  const uint32_t south = static_cast<uint32_t>(m.n() - 1);
  const auto id = [segments](int r, int s) { return static_cast<uint32_t>(1 + (r - 1) * segments + s % segments); };
  for (int s = 0; s < segments; ++s) m.tris.insert(m.tris.end(), {0, id(1, s), id(1, s + 1)});
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < segments; ++s) {
      m.tris.insert(m.tris.end(), {id(r, s), id(r + 1, s), id(r + 1, s + 1)});
      m.tris.insert(m.tris.end(), {id(r, s), id(r + 1, s + 1), id(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) m.tris.insert(m.tris.end(), {id(rings - 1, s), south, id(rings - 1, s + 1)});
  return m;
}

void expect_ok(const DracoResult& r) {
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_GT(r.bytes, 0u);
  EXPECT_GE(r.encode_ms, 0.0);
  EXPECT_GE(r.decode_ms, 0.0);
}

void expect_failed(const DracoResult& r) {
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.error.empty());
}

}  // namespace

TEST(DracoPoints, ExactRandomCloudRoundTrips) {
  const size_t n = 5000;
  const std::vector<double> v = exact_cloud(n, 1);
  for (int cl : {0, 5, 10}) {
    SCOPED_TRACE(cl);
    const DracoResult r = draco_points(v.data(), n, 12, cl, 3);
    expect_ok(r);
    EXPECT_LE(r.max_error_steps, kExactTol);
    EXPECT_EQ(r.decoded_points, n);
    EXPECT_EQ(r.decoded_faces, 0u);
  }
}

TEST(DracoPoints, GenericRandomCloudRoundTrips) {
  const size_t n = 20000;
  const std::vector<double> v = generic_cloud(n, 2);
  for (int bits : {8, 12, 16}) {
    SCOPED_TRACE(bits);
    const DracoResult r = draco_points(v.data(), n, bits, 10);
    expect_ok(r);
    // The float32 slack grows like 2^bits: ~1e-2 steps at 16 bits for coordinates up to 5.
    EXPECT_LE(r.max_error_steps, bits <= 12 ? kGenericTol : 0.52);
    EXPECT_GT(r.max_error_steps, 0.3);  // a random cloud does hit close to half a step somewhere
    EXPECT_EQ(r.decoded_points, n);
  }
}

TEST(DracoPoints, MoreBitsGiveBiggerStreams) {
  const std::vector<double> v = generic_cloud(5000, 3);
  const DracoResult a = draco_points(v.data(), 5000, 8, 10, 1);
  const DracoResult b = draco_points(v.data(), 5000, 14, 10, 1);
  expect_ok(a);
  expect_ok(b);
  EXPECT_LT(a.bytes, b.bytes);
}

TEST(DracoPoints, DuplicatePointsAreKept) {
  std::vector<double> v = exact_cloud(1000, 4);
  const std::vector<double> copy(v.begin(), v.begin() + 300);  // first 100 points again
  v.insert(v.end(), copy.begin(), copy.end());
  const DracoResult r = draco_points(v.data(), 1100, 12, 10, 1);
  expect_ok(r);
  EXPECT_EQ(r.decoded_points, 1100u);
  EXPECT_LE(r.max_error_steps, kExactTol);
}

TEST(DracoPoints, DegenerateCloudsWork) {
  const double one[3] = {1.5, -2.0, 7.25};
  DracoResult r = draco_points(one, 1, 12, 10, 1);
  expect_ok(r);
  EXPECT_EQ(r.decoded_points, 1u);
  EXPECT_LE(r.max_error_steps, kExactTol);

  const std::vector<double> same = {1, 2, 3, 1, 2, 3, 1, 2, 3};  // zero extent: Draco uses range 1
  r = draco_points(same.data(), 3, 10, 7, 1);
  expect_ok(r);
  EXPECT_EQ(r.decoded_points, 3u);
  EXPECT_LE(r.max_error_steps, kExactTol);
}

TEST(DracoPoints, BadInputIsReportedNotFatal) {
  std::vector<double> v = generic_cloud(100, 5);
  expect_failed(draco_points(v.data(), 0, 12, 10));
  expect_failed(draco_points(nullptr, 100, 12, 10));
  expect_failed(draco_points(v.data(), 100, 0, 10));
  expect_failed(draco_points(v.data(), 100, 31, 10));
  expect_failed(draco_points(v.data(), 100, 12, -1));
  expect_failed(draco_points(v.data(), 100, 12, 11));
  expect_failed(draco_points(v.data(), 100, 12, 10, 0));
  v[37] = std::numeric_limits<double>::quiet_NaN();
  expect_failed(draco_points(v.data(), 100, 12, 10));
  v[37] = std::numeric_limits<double>::infinity();
  expect_failed(draco_points(v.data(), 100, 12, 10));
  v[37] = 1e300;  // finite but not representable in float32
  expect_failed(draco_points(v.data(), 100, 12, 10));
}

TEST(DracoMesh, ExactGridRoundTrips) {
  const TestMesh m = exact_grid(45, 6);  // 46 x 46 vertices, spacing 91
  for (int cl : {0, 1, 5, 10}) {         // cl 0 is Draco's sequential mesh coder, the rest edgebreaker
    SCOPED_TRACE(cl);
    const DracoResult r = draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 12, cl, 3);
    expect_ok(r);
    EXPECT_LE(r.max_error_steps, kExactTol);
    EXPECT_EQ(r.decoded_points, m.n());
    EXPECT_EQ(r.decoded_faces, m.nt());
  }
}

TEST(DracoMesh, SphereRoundTrips) {
  const TestMesh m = uv_sphere(24, 48, 2.5);
  const DracoResult r = draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 12, 10);
  expect_ok(r);
  EXPECT_LE(r.max_error_steps, kGenericTol);
  EXPECT_EQ(r.decoded_points, m.n());
  EXPECT_EQ(r.decoded_faces, m.nt());
  // Higher compression level must not cost bytes on a clean manifold like this.
  const DracoResult fast = draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 12, 0, 1);
  expect_ok(fast);
  EXPECT_LT(r.bytes, fast.bytes);
}

TEST(DracoMesh, WeldsDuplicatesAndDropsUnreferencedVertices) {
  // Two 5 x 5 grids side by side sharing the seam positions but not the seam vertices, plus one
  // vertex no triangle uses. Draco (like its OBJ reader) welds the seam and drops the loose vertex.
  TestMesh m;
  const auto add_grid = [&m](int x0) {
    const uint32_t base = static_cast<uint32_t>(m.n());
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) m.xyz.insert(m.xyz.end(), {double(x0 + i), double(j), double(((x0 + i) * j) % 3)});
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const uint32_t a = base + j * 5 + i;
        m.tris.insert(m.tris.end(), {a, a + 1, a + 6});
        m.tris.insert(m.tris.end(), {a, a + 6, a + 5});
      }
  };
  add_grid(0);
  add_grid(4);                                 // its i = 0 column duplicates the first grid's i = 4 column
  m.xyz.insert(m.xyz.end(), {3.0, 2.0, 1.0});  // unreferenced
  ASSERT_EQ(m.n(), 51u);
  for (int cl : {0, 10}) {
    SCOPED_TRACE(cl);
    const DracoResult r = draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 12, cl, 1);
    expect_ok(r);
    EXPECT_EQ(r.decoded_points, 51u - 5u - 1u);
    EXPECT_EQ(r.decoded_faces, m.nt());
    EXPECT_LE(r.max_error_steps, kGenericTol);
  }
}

TEST(DracoMesh, DegenerateTrianglesAreTolerated) {
  // Edgebreaker drops a triangle with a repeated vertex, the sequential coder keeps it; either
  // way the rest must come back intact.
  TestMesh m = exact_grid(5, 8);
  const size_t clean = m.nt();
  m.tris.insert(m.tris.end(), {0, 0, 7});
  DracoResult r = draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 12, 10, 1);
  expect_ok(r);
  EXPECT_EQ(r.decoded_faces, clean);
  EXPECT_LE(r.max_error_steps, kExactTol);
  r = draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 12, 0, 1);
  expect_ok(r);
  EXPECT_EQ(r.decoded_faces, clean + 1);
  EXPECT_LE(r.max_error_steps, kExactTol);
}

TEST(DracoMesh, BadInputIsReportedNotFatal) {
  TestMesh m = exact_grid(5, 7);
  expect_failed(draco_mesh(m.xyz.data(), 0, m.tris.data(), m.nt(), 12, 10));
  expect_failed(draco_mesh(m.xyz.data(), m.n(), m.tris.data(), 0, 12, 10));
  expect_failed(draco_mesh(m.xyz.data(), m.n(), nullptr, m.nt(), 12, 10));
  expect_failed(draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 0, 10));
  expect_failed(draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 12, 11));
  std::vector<uint32_t> bad = m.tris;
  bad[4] = static_cast<uint32_t>(m.n());  // index out of range
  expect_failed(draco_mesh(m.xyz.data(), m.n(), bad.data(), m.nt(), 12, 10));
  m.xyz[10] = std::numeric_limits<double>::quiet_NaN();
  expect_failed(draco_mesh(m.xyz.data(), m.n(), m.tris.data(), m.nt(), 12, 10));
}
