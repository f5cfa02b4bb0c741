// The mixed method (positions and triangles by one front): exact round trips on every topology
// the method must take, seams, leftover vertices, and hostile sections.
#include "mixed/mixed_coder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "mixed/local_frame.h"
#include "mixed/position_coder.h"
#include "test_points.h"

namespace gencode {
namespace {

struct Mesh {
  std::vector<double> coords;
  std::vector<uint32_t> cells;
  size_t vertices() const { return coords.size() / 3; }
};

// A height field of (n + 1)^2 vertices and 2 n^2 triangles, consistently oriented.
Mesh grid_mesh(uint32_t n, double bend = 0.3) {
  Mesh m;
  for (uint32_t j = 0; j <= n; ++j)
    for (uint32_t i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      m.coords.insert(m.coords.end(), {x, y, bend * std::sin(3 * x) * std::cos(2 * y)});
    }
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t v = j * (n + 1) + i;
      m.cells.insert(m.cells.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
    }
  return m;
}

// A closed surface: a UV sphere with poles.
Mesh sphere_mesh(uint32_t rings, uint32_t segments) {
  Mesh m;
  m.coords.insert(m.coords.end(), {0, 0, 1});
  for (uint32_t r = 1; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      const double t = M_PI * r / rings, p = 2 * M_PI * s / segments;
      m.coords.insert(m.coords.end(), {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    }
  m.coords.insert(m.coords.end(), {0, 0, -1});
  const uint32_t south = 1 + (rings - 1) * segments;
  auto at = [&](uint32_t r, uint32_t s) { return 1 + (r - 1) * segments + s % segments; };
  for (uint32_t s = 0; s < segments; ++s) m.cells.insert(m.cells.end(), {0, at(1, s), at(1, s + 1)});
  for (uint32_t r = 1; r + 1 < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s)
      m.cells.insert(m.cells.end(),
                     {at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s), at(r + 1, s + 1), at(r, s + 1)});
  for (uint32_t s = 0; s < segments; ++s)
    m.cells.insert(m.cells.end(), {south, at(rings - 1, s + 1), at(rings - 1, s)});
  return m;
}

void append(Mesh& into, const Mesh& part, double dx) {
  const uint32_t base = uint32_t(into.vertices());
  for (size_t i = 0; i < part.vertices(); ++i)
    into.coords.insert(into.coords.end(), {part.coords[i * 3] + dx, part.coords[i * 3 + 1], part.coords[i * 3 + 2]});
  for (uint32_t c : part.cells) into.cells.push_back(c + base);
}

std::array<uint32_t, 3> rotation_canonical(uint32_t a, uint32_t b, uint32_t c) {
  const std::array<uint32_t, 3> t{a, b, c};
  const size_t r = size_t(std::min_element(t.begin(), t.end()) - t.begin());
  return {t[r], t[(r + 1) % 3], t[(r + 2) % 3]};
}

// Encodes, decodes, and checks: every vertex kept at its grid position, the same cells with the
// same orientation (as a multiset), and the decoder's cells equal to what the encoder reported.
size_t round_trip(const Mesh& m, uint32_t bits = 12) {
  const size_t n = m.vertices(), cells = m.cells.size() / 3;
  Quantization grid;
  std::vector<uint32_t> q;
  EXPECT_TRUE(quantize(m.coords.data(), n, 3, bits, grid, q));
  std::vector<uint8_t> stream;
  std::vector<uint32_t> order, reported;
  uint32_t minor = 0;
  mixed_encode(grid, q.data(), n, m.cells.data(), cells, {}, stream, order, reported, minor);
  MixedHeader header;
  EXPECT_TRUE(mixed_read_header(stream.data(), stream.size(), n, Limits{}, header));
  EXPECT_EQ(header.cell_count, cells);
  std::vector<uint32_t> decoded_q(n * 3), decoded_cells(cells * 3);
  const Status st =
      mixed_decode(grid, n, stream.data(), stream.size(), Limits{}, decoded_q.data(), decoded_cells.data());
  EXPECT_TRUE(st) << st.message;
  EXPECT_EQ(decoded_cells, reported);
  std::vector<uint32_t> seen(n, 0);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_LT(order[i], n);
    if (order[i] >= n) return stream.size();
    ++seen[order[i]];
    for (int a = 0; a < 3; ++a) EXPECT_EQ(decoded_q[i * 3 + a], q[size_t(order[i]) * 3 + a]) << "vertex " << i;
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1u), std::ptrdiff_t(n)) << "order is not a permutation";
  std::vector<std::array<uint32_t, 3>> in, out;
  for (size_t c = 0; c < cells; ++c) {
    in.push_back(rotation_canonical(m.cells[c * 3], m.cells[c * 3 + 1], m.cells[c * 3 + 2]));
    out.push_back(rotation_canonical(order[decoded_cells[c * 3]], order[decoded_cells[c * 3 + 1]],
                                     order[decoded_cells[c * 3 + 2]]));
  }
  std::sort(in.begin(), in.end());
  std::sort(out.begin(), out.end());
  EXPECT_EQ(in, out);
  return stream.size();
}

// The mean of three candidates is specified as floor(double(s) / 3.0 + 0.5); the coder computes
// it in integers (third_rounded): the same value for every sum a decoder can meet.
TEST(PositionCoder, IntegerThirdMatchesTheSpecsBinary64Form) {
  const auto spec = [](int64_t s) { return int64_t(std::floor(double(s) / 3.0 + 0.5)); };
  for (int64_t s = -100000; s <= 100000; ++s) ASSERT_EQ(gencode::mixed::third_rounded(s), spec(s)) << s;
  std::mt19937_64 rng(11);
  const int64_t limit = int64_t(1) << 35;
  std::uniform_int_distribution<int64_t> any(-limit, limit);
  for (int trial = 0; trial < 1000000; ++trial) {
    const int64_t s = any(rng);
    ASSERT_EQ(gencode::mixed::third_rounded(s), spec(s)) << s;
  }
  for (const int64_t edge : {limit, -limit, limit - 1, 1 - limit, limit - 2, 2 - limit})
    EXPECT_EQ(gencode::mixed::third_rounded(edge), spec(edge)) << edge;
}

TEST(LocalFrame, LiftingIsABijectionAndCloseToTheRotation) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> coord(0, 4095), small(-300, 300);
  for (int trial = 0; trial < 2000; ++trial) {
    int64_t a[3], b[3], c[3], w[3], back[3];
    for (int i = 0; i < 3; ++i) a[i] = coord(rng), b[i] = coord(rng), c[i] = coord(rng), w[i] = small(rng);
    const LocalFrame f = local_frame(a, b, c);
    std::copy(w, w + 3, back);
    to_frame(f, back);
    // The frame's axis 1 is along b - a: the along component is close to the projection.
    double u[3], len = 0, along = 0, norm2 = 0, framed2 = 0;
    for (int i = 0; i < 3; ++i) u[i] = double(b[i] - a[i]), len += u[i] * u[i];
    len = std::sqrt(len);
    for (int i = 0; i < 3; ++i)
      along += u[i] / len * double(w[i]), norm2 += double(w[i] * w[i]), framed2 += double(back[i] * back[i]);
    if (len > 0) {
      EXPECT_NEAR(double(back[1]), along, 3.0);
    }
    EXPECT_NEAR(std::sqrt(framed2), std::sqrt(norm2), 4.0);
    from_frame(f, back);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(back[i], w[i]);
  }
}

TEST(MixedCoder, ClosedAndOpenSurfaces) {
  round_trip(sphere_mesh(12, 20));
  round_trip(grid_mesh(30));
  round_trip(grid_mesh(1));
}

TEST(MixedCoder, SmoothSurfacesCostLessThanTheirCoordinates) {
  const Mesh m = grid_mesh(60, 0.05);
  const size_t bytes = round_trip(m, 12);
  // Raw coordinates would cost 36 bits a vertex; the front predicts them to a few bits.
  EXPECT_LT(double(bytes) * 8 / double(m.vertices()), 10.0);
}

TEST(MixedCoder, ManyComponentsAndLeftoverVertices) {
  Mesh m = sphere_mesh(6, 8);
  append(m, grid_mesh(5), 3.0);
  append(m, sphere_mesh(4, 5), -3.0);
  // Isolated vertices (in no cell), two of them on a mesh vertex's position.
  m.coords.insert(m.coords.end(), {5, 5, 5, 0, 0, 1, 0, 0, 1});
  round_trip(m);
}

TEST(MixedCoder, AnyTopology) {
  // Non-manifold edge: three triangles on edge 0-1.
  round_trip(Mesh{{0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1}, {0, 1, 2, 1, 0, 3, 0, 1, 4}});
  // Bowtie: two fans sharing only vertex 0.
  round_trip(Mesh{{0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0}, {0, 1, 2, 0, 3, 4}});
  // Inconsistent orientation, a repeated triangle, a doubly covered triangle (both sides).
  round_trip(Mesh{{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0.2}, {0, 1, 2, 1, 3, 2, 0, 1, 2, 0, 2, 1, 1, 2, 3}});
  // Moebius strip (non-orientable).
  Mesh strip;
  const uint32_t k = 24;
  for (uint32_t i = 0; i < k; ++i) {
    const double t = 2 * M_PI * i / k;
    for (int s = -1; s <= 1; s += 2) {
      const double r = 1 + 0.3 * s * std::cos(t / 2);
      strip.coords.insert(strip.coords.end(), {r * std::cos(t), r * std::sin(t), 0.3 * s * std::sin(t / 2)});
    }
  }
  for (uint32_t i = 0; i < k; ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1;
    const uint32_t c = i + 1 < k ? 2 * (i + 1) : 1, d = i + 1 < k ? 2 * (i + 1) + 1 : 0;
    strip.cells.insert(strip.cells.end(), {a, b, d, a, d, c});
  }
  round_trip(strip);
  // Degenerate triangles: a repeated vertex, and distinct vertices at one position.
  round_trip(Mesh{{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 2, 2, 2}, {0, 1, 2, 0, 0, 1, 1, 3, 2, 4, 4, 4}});
  // Only degenerate triangles.
  round_trip(Mesh{{0, 0, 0, 1, 0, 0, 1, 0, 0}, {0, 1, 2, 1, 1, 0}});
}

TEST(MixedCoder, SeamsKeepEveryVertexAndCostLittle) {
  // The same sphere, welded and with every vertex split per triangle (a flat-shaded soup):
  // positions are coded once; the split costs a few bits a corner at most.
  const Mesh welded = sphere_mesh(10, 16);
  Mesh soup;
  for (uint32_t c : welded.cells) {
    soup.coords.insert(soup.coords.end(), welded.coords.begin() + c * 3, welded.coords.begin() + c * 3 + 3);
    soup.cells.push_back(uint32_t(soup.cells.size()));
  }
  const size_t welded_bytes = round_trip(welded), soup_bytes = round_trip(soup);
  EXPECT_LT(double(soup_bytes - welded_bytes) * 8 / double(soup.cells.size()), 3.0);
  // A texture seam: the grid cut along a column, the vertices there duplicated.
  Mesh seam = grid_mesh(12);
  const uint32_t n = 12;
  std::vector<uint32_t> copy_of(seam.vertices(), 0xFFFFFFFFu);
  for (uint32_t j = 0; j <= n; ++j) {
    const uint32_t v = j * (n + 1) + 6;
    copy_of[v] = uint32_t(seam.vertices());
    seam.coords.insert(seam.coords.end(), seam.coords.begin() + v * 3, seam.coords.begin() + v * 3 + 3);
  }
  for (size_t t = 0; t < seam.cells.size() / 3; ++t) {
    bool right = false;
    for (int k = 0; k < 3; ++k) right = right || seam.cells[t * 3 + k] % (n + 1) > 6;
    if (right)
      for (int k = 0; k < 3; ++k)
        if (copy_of[seam.cells[t * 3 + k]] != 0xFFFFFFFFu) seam.cells[t * 3 + k] = copy_of[seam.cells[t * 3 + k]];
  }
  round_trip(seam);
}

TEST(MixedCoder, ScannedSurface) {
  // A random sampling of a sphere triangulated as a fan of strips is far from Delaunay: the
  // front must still take every triangle.
  const std::vector<double> p = testing::sphere_points(400, 3);
  Mesh m{p, {}};
  for (uint32_t i = 0; i + 2 < 400; ++i) m.cells.insert(m.cells.end(), {i, i + 1, i + 2});
  round_trip(m);
}

TEST(MixedCoder, PositionsOnlyInDegenerateCellsAmongTheFront) {
  // A front that needs near-vertex searches in a crowded spot (strips over a sparse sampling of
  // a sphere and a dense cap, so that the searches there hit the 256-visit cap), and many
  // positions that only degenerate cells use: those are leftovers, not front vertices, and must
  // not change the decoder's search grid (its bucket count comes from the front's vertices).
  std::vector<double> p = testing::sphere_points(300, 5);
  const std::vector<double> cap = testing::uniform_points(700, 3, 6, 0.05);
  for (size_t i = 0; i < 700; ++i) p.insert(p.end(), {cap[i * 3], cap[i * 3 + 1], 1.0 + cap[i * 3 + 2]});
  Mesh m{p, {}};
  for (uint32_t i = 0; i + 2 < 1000; ++i) m.cells.insert(m.cells.end(), {i, i + 1, i + 2});
  const std::vector<double> crowd = testing::sphere_points(3000, 9);
  for (uint32_t i = 0; i < 3000; i += 2) {
    const uint32_t v = uint32_t(m.vertices());
    m.coords.insert(m.coords.end(), crowd.begin() + i * 3, crowd.begin() + i * 3 + 6);
    m.cells.insert(m.cells.end(), {v, v, v + 1});
  }
  round_trip(m, 16);
}

TEST(MixedCoder, HostileSectionsFailCleanly) {
  const Mesh m = sphere_mesh(8, 12);
  const size_t n = m.vertices(), cells = m.cells.size() / 3;
  Quantization grid;
  std::vector<uint32_t> q;
  ASSERT_TRUE(quantize(m.coords.data(), n, 3, 12, grid, q));
  std::vector<uint8_t> stream;
  std::vector<uint32_t> order, reported;
  uint32_t minor = 0;
  mixed_encode(grid, q.data(), n, m.cells.data(), cells, {}, stream, order, reported, minor);
  std::vector<uint32_t> out_q(n * 3), out_c(cells * 3);
  // Every truncation fails with a message.
  for (size_t len = 0; len < stream.size(); ++len) {
    const Status st = mixed_decode(grid, n, stream.data(), len, Limits{}, out_q.data(), out_c.data());
    EXPECT_FALSE(st) << "truncated to " << len;
    EXPECT_FALSE(st.message.empty());
  }
  // Flipped bits either fail or decode to something of the announced size; never crash.
  std::mt19937 rng(1);
  size_t failed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> bad = stream;
    bad[rng() % bad.size()] ^= uint8_t(1u << (rng() % 8));
    if (!mixed_decode(grid, n, bad.data(), bad.size(), Limits{}, out_q.data(), out_c.data())) ++failed;
  }
  EXPECT_GT(failed, 0u);
  // A header that announces more vertices than the stream's vertex count is refused.
  MixedHeader h;
  EXPECT_FALSE(mixed_read_header(stream.data(), stream.size(), 3, Limits{}, h));
}

TEST(MixedMethod, ThroughThePublicApiWithAttributes) {
  const Mesh m = sphere_mesh(16, 24);
  const size_t n = m.vertices(), cells = m.cells.size() / 3;
  std::vector<double> normals(m.coords);  // a unit sphere: the normal is the position
  MeshInput in;
  in.coords = m.coords.data();
  in.vertex_count = n;
  in.cell_size = 3;
  in.cells = m.cells.data();
  in.cell_count = cells;
  AttributeInput normal;
  normal.id = 7;
  normal.kind = AttributeKind::Normal;
  normal.components = 3;
  normal.bits = 10;
  normal.values = normals.data();
  in.attributes.push_back(normal);
  for (const Method method : {Method::Mixed, Method::Auto, Method::Classic}) {
    EncodeOptions options;
    options.method = method;
    // The labels below: without 0.7, 0.8 and 0.9 features (see HeightFieldTakesAxisResiduals).
    options.axis_residuals = options.magnitude_contexts = options.surface_points = false;
    EncodeResult enc;
    ASSERT_TRUE(encode(in, options, enc));
    if (method != Method::Auto) {
      EXPECT_EQ(enc.method, method);
    }
    StreamInfo info;
    ASSERT_TRUE(read_stream_info(enc.stream.data(), enc.stream.size(), info));
    EXPECT_EQ(info.method, enc.method);
    EXPECT_EQ(info.version_minor, 6u);  // binary32 grids, a 0.6 feature
    {
      EncodeOptions wide = options;  // binary64 grids: the label of the method alone
      wide.binary32_grids = false;
      EncodeResult e64;
      ASSERT_TRUE(encode(in, wide, e64));
      StreamInfo i64;
      ASSERT_TRUE(read_stream_info(e64.stream.data(), e64.stream.size(), i64));
      EXPECT_EQ(i64.version_minor, e64.method == Method::Mixed ? kVersionMinorMixed : kVersionMinorClassic);
    }
    EXPECT_EQ(info.cell_count, cells);
    DecodedMesh out;
    const Status st = decode(enc.stream.data(), enc.stream.size(), out);
    ASSERT_TRUE(st) << st.message;
    ASSERT_EQ(out.cell_count(), cells);
    std::vector<uint32_t> mapped(out.cells.size());
    for (size_t i = 0; i < mapped.size(); ++i) mapped[i] = enc.order[out.cells[i]];
    EXPECT_TRUE(same_oriented_cells(mapped.data(), m.cells.data(), cells, 3));
    const float* decoded_normals = reinterpret_cast<const float*>(out.attributes[0].data());
    for (size_t i = 0; i < n; ++i) {
      double dot = 0;
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(out.positions[i * 3 + a], m.coords[size_t(enc.order[i]) * 3 + a],
                    1.0 / 4095 + 1e-6);  // half a step of a 2-wide box
        dot += decoded_normals[i * 3 + a] * normals[size_t(enc.order[i]) * 3 + a];
      }
      EXPECT_GT(dot, 0.999);
    }
    // Into the caller's buffers, sized from the header.
    std::vector<float> positions(n * 3);
    std::vector<uint32_t> into_cells(cells * 3);
    std::vector<uint8_t> normal_bytes(size_t(info.attributes[0].output_bytes));
    DecodeTargets targets;
    targets.positions = positions.data();
    targets.cells = into_cells.data();
    targets.attribute_outputs.push_back(normal_bytes.data());
    ASSERT_TRUE(decode_into(enc.stream.data(), enc.stream.size(), targets));
    EXPECT_EQ(positions, out.positions);
    EXPECT_EQ(into_cells, out.cells);
    EXPECT_EQ(normal_bytes, out.attributes[0]);
    std::vector<float> only_positions(n * 3);
    ASSERT_TRUE(decode_points(enc.stream.data(), enc.stream.size(), nullptr, only_positions.data()));
    EXPECT_EQ(only_positions, out.positions);
  }
  // Point sets and non-triangle cells take the classic method whatever is asked.
  EncodeOptions mixed;
  mixed.method = Method::Mixed;
  EncodeResult points;
  ASSERT_TRUE(encode_points(m.coords.data(), n, 3, mixed, points));
  EXPECT_EQ(points.method, Method::Classic);
}

TEST(MixedMethod, AutoTakesTheSmallerStream) {
  const Mesh m = grid_mesh(40, 0.2);
  EncodeOptions classic, mixed, automatic;
  classic.method = Method::Classic;
  mixed.method = Method::Mixed;
  automatic.method = Method::Auto;
  EncodeResult c, x, a;
  const size_t cells = m.cells.size() / 3;
  ASSERT_TRUE(encode_mesh(m.coords.data(), m.vertices(), 3, 3, m.cells.data(), cells, classic, c));
  ASSERT_TRUE(encode_mesh(m.coords.data(), m.vertices(), 3, 3, m.cells.data(), cells, mixed, x));
  ASSERT_TRUE(encode_mesh(m.coords.data(), m.vertices(), 3, 3, m.cells.data(), cells, automatic, a));
  EXPECT_EQ(a.stream.size(), std::min(c.stream.size(), x.stream.size()));
  EXPECT_EQ(a.stream, x.stream.size() < c.stream.size() ? x.stream : c.stream);
}

// A height field's lattice is exact on x and y: residuals on the grid axes cost less than
// those in the rotated frame (a sixth less on this smooth one). The label says 0.7, the stream
// decodes exactly; with axis residuals off, the stream is a 0.6 one of the same content.
// A mesh coded by the mixed method with two option sets that change only how residuals are
// coded: both streams decode to the same content (the traversal does not depend on the
// prediction mode), within half a step of the input. Returns the streams' sizes and labels.
struct Twins {
  size_t size[2];
  uint32_t minor[2];
};
Twins mixed_twins(const Mesh& m, EncodeOptions first, EncodeOptions second) {
  const size_t n = m.vertices(), cells = m.cells.size() / 3;
  first.method = second.method = Method::Mixed;
  EncodeResult r[2];
  DecodedMesh d[2];
  Twins t{};
  for (int s = 0; s < 2; ++s) {
    EXPECT_TRUE(encode_mesh(m.coords.data(), n, 3, 3, m.cells.data(), cells, s == 0 ? first : second, r[s]));
    StreamInfo info;
    EXPECT_TRUE(read_stream_info(r[s].stream.data(), r[s].stream.size(), info));
    EXPECT_TRUE(decode(r[s].stream.data(), r[s].stream.size(), d[s]));
    t.size[s] = r[s].stream.size(), t.minor[s] = info.version_minor;
  }
  EXPECT_EQ(d[0].grid_coords, d[1].grid_coords);
  EXPECT_EQ(d[0].cells, d[1].cells);
  const double half_step = 0.5 * d[0].info.grid.step + 1e-6;
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_LE(std::abs(d[0].positions[i * 3 + k] - m.coords[r[0].order[i] * 3 + k]), half_step);
  return t;
}

TEST(MixedMethod, HeightFieldTakesAxisResiduals) {
  EncodeOptions axes, frame;
  axes.magnitude_contexts = frame.magnitude_contexts = false;  // the labels: 0.7 and 0.6
  axes.surface_points = frame.surface_points = false;          // (0.9 drops the empty kd-tree part)
  frame.axis_residuals = false;
  const Twins t = mixed_twins(grid_mesh(48, 0.25), axes, frame);
  EXPECT_EQ(t.minor[0], kVersionMinorAxisResiduals);
  EXPECT_EQ(t.minor[1], 6u);  // binary32 grids, no axis residuals
  EXPECT_LT(t.size[0] * 10, t.size[1] * 9) << t.size[0] << " against " << t.size[1];
}

// Magnitude contexts (format 0.8): a height field sampled with a scan's noise (displacements in
// random directions whose size varies from calm to rough regions: large on every axis at once)
// takes them, and decodes to what its 0.7 twin decodes to.
TEST(MixedMethod, ScanNoiseTakesMagnitudeContexts) {
  Mesh m = grid_mesh(40, 0.05);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (size_t v = 0; v < m.vertices(); ++v) {
    double u[3], norm = 0;
    for (double& c : u) c = unit(rng) - 0.5, norm += c * c;
    const double x = m.coords[v * 3], y = m.coords[v * 3 + 1];
    const double region = 0.01 * (0.05 + std::pow(std::sin(12 * x + 8 * y), 8));
    const double length = -region * std::log(1.0 - unit(rng));
    for (int k = 0; k < 3; ++k) m.coords[v * 3 + k] += length * u[k] / std::sqrt(norm);
  }
  EncodeOptions with, without;
  with.surface_points = without.surface_points = false;  // the labels: 0.8 and 0.7 at most
  without.magnitude_contexts = false;
  const Twins t = mixed_twins(m, with, without);
  EXPECT_EQ(t.minor[0], kVersionMinorMagnitudeContexts);
  EXPECT_LE(t.minor[1], kVersionMinorAxisResiduals);
  EXPECT_LT(t.size[0], t.size[1]);
}

// The normal axis of a gate triangle: exact cross products, the lowest axis on ties, axis 0 for
// a degenerate triangle; coordinates at the 30-bit grid's corners must not overflow.
TEST(PositionCoder, NormalAxisIsExact) {
  const int64_t o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  EXPECT_EQ(mixed::normal_axis(o, x, y), 2u);
  EXPECT_EQ(mixed::normal_axis(o, y, z), 0u);
  EXPECT_EQ(mixed::normal_axis(o, z, x), 1u);
  EXPECT_EQ(mixed::normal_axis(x, y, z), 0u);  // (1, 1, 1): a tie on every axis
  const int64_t p[3] = {0, 5, 5}, q[3] = {0, 10, 10};
  EXPECT_EQ(mixed::normal_axis(o, p, q), 0u);  // collinear: N = 0
  const int64_t big = (int64_t(1) << 30) - 1;
  const int64_t a[3] = {0, big, 0}, b[3] = {big, 0, 1}, c[3] = {0, 0, big};
  // (b - a) x (c - a) = (big^2 - big, big^2, big^2): the y and z components tie above 2^59.
  EXPECT_EQ(mixed::normal_axis(a, b, c), 1u);
  const int64_t d[3] = {big, 0, 0}, e[3] = {0, big, 0}, f[3] = {0, 0, big - 1};
  EXPECT_EQ(mixed::normal_axis(d, e, f), 2u);  // (big (big - 1), big (big - 1), big^2)
}

}  // namespace
}  // namespace gencode
