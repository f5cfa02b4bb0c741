#include "connectivity/coder.h"
#include "range_coder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>

#include "gencode.h"
#include "kdtree_coder.h"

namespace gencode {
namespace {

struct Complex {
  uint32_t dimension = 3;
  std::vector<double> points;
  uint32_t cell_size = 3;
  std::vector<uint32_t> cells;
  size_t vertex_count() const { return points.size() / dimension; }
};

// The complex as the connectivity stage sees it: quantised, in kd order (the decoded vertex
// order), its cells renumbered to that order.
struct Prepared {
  Quantization grid;
  std::vector<uint32_t> decoded, cells, rank_of;
  size_t n = 0;
};
Prepared prepare(const Complex& x, uint32_t bits) {
  Prepared p;
  const uint32_t d = x.dimension;
  p.n = x.vertex_count();
  std::vector<uint32_t> q, order;
  std::vector<uint8_t> geometry;
  EXPECT_TRUE(quantize(x.points.data(), p.n, d, bits, p.grid, q));
  kdtree_encode(p.grid, q.data(), p.n, 0, order, geometry);
  p.decoded.resize(p.n * d);
  p.rank_of.resize(p.n);
  for (size_t i = 0; i < p.n; ++i) {
    p.rank_of[order[i]] = uint32_t(i);
    std::copy(q.begin() + order[i] * d, q.begin() + (order[i] + 1) * d, p.decoded.begin() + i * d);
  }
  p.cells.resize(x.cells.size());
  for (size_t i = 0; i < p.cells.size(); ++i) p.cells[i] = p.rank_of[x.cells[i]];
  return p;
}

// Quantises and kd-orders the points like the geometry stage, renumbers the cells to the decoded
// order, codes them, decodes them, and checks the multiset of oriented cells. Returns the bytes.
size_t check_round_trip_with(const Complex& x, uint32_t bits, const ConnectivityOptions& options);
size_t check_round_trip(const Complex& x, uint32_t bits = 12, uint32_t precision = 1,
                        Prior prior = Prior::Circumradius) {
  ConnectivityOptions options;
  options.prior = prior;
  options.range_precision = precision;
  return check_round_trip_with(x, bits, options);
}

size_t check_round_trip_with(const Complex& x, uint32_t bits, const ConnectivityOptions& options) {
  const Prepared p = prepare(x, bits);
  const Quantization& grid = p.grid;
  const std::vector<uint32_t>& decoded = p.decoded;
  const std::vector<uint32_t>& cells = p.cells;
  const size_t n = p.n;
  std::vector<uint8_t> stream;
  std::vector<uint32_t> reported;  // what the encoder says the decoder will output
  connectivity_encode(grid, decoded.data(), n, x.cell_size, cells.data(), cells.size() / x.cell_size, options, stream,
                      &reported);
  uint32_t cell_size = 0;
  std::vector<uint32_t> back;
  Status st = connectivity_decode(grid, decoded.data(), n, stream.data(), stream.size(), Limits{}, cell_size, back);
  EXPECT_TRUE(st) << st.message;
  EXPECT_EQ(cell_size, x.cell_size);
  EXPECT_EQ(back.size(), cells.size());
  EXPECT_TRUE(back.size() == cells.size() &&
              same_oriented_cells(back.data(), cells.data(), cells.size() / x.cell_size, x.cell_size))
      << "cells differ";
  EXPECT_EQ(reported, back) << "the encoder's decoded order differs from the decoder's";
  // Into a caller's buffer (decode_into's path): the same cells at the header's size; a buffer
  // one index short is refused before decoding.
  std::vector<uint32_t> buffer(cells.size() + 1, 0xDEADBEEF);
  uint32_t buffer_cell_size = 0;
  st = connectivity_decode(grid, decoded.data(), n, stream.data(), stream.size(), Limits{}, buffer_cell_size,
                           buffer.data(), cells.size());
  EXPECT_TRUE(st) << st.message;
  EXPECT_EQ(buffer_cell_size, x.cell_size);
  EXPECT_TRUE(std::equal(back.begin(), back.end(), buffer.begin()));
  EXPECT_EQ(buffer.back(), 0xDEADBEEFu) << "wrote past the header's cells";
  if (!cells.empty()) {
    st = connectivity_decode(grid, decoded.data(), n, stream.data(), stream.size(), Limits{}, buffer_cell_size,
                             buffer.data(), cells.size() - 1);
    EXPECT_FALSE(st);
    EXPECT_NE(st.message.find("exceed the output"), std::string::npos) << st.message;
  }
  // Every prefix of the section decodes in bounded work without a crash, to a clear error or to
  // well-formed cells: a method 1 decoder reads up to kVirtualZeros zeros past the end, and a
  // garbled tail may take a path that needs no more bytes (the stream container's section size
  // is what catches a truncated file). Most prefixes are refused.
  size_t tried = 0, refused = 0;
  for (size_t len = 0; len < stream.size(); len += 1 + stream.size() / 40) {
    std::vector<uint32_t> junk;
    uint32_t cs;
    const Status cut = connectivity_decode(grid, decoded.data(), n, stream.data(), len, Limits{}, cs, junk);
    ++tried;
    if (!cut) {
      ++refused;
      continue;
    }
    EXPECT_EQ(junk.size(), cells.size()) << len;
    EXPECT_TRUE(std::all_of(junk.begin(), junk.end(), [&](uint32_t v) { return v < n; })) << len;
  }
  EXPECT_GE(2 * refused, tried);
  for (size_t cut = 1; cut <= kVirtualZeros && cut <= stream.size(); ++cut) {
    std::vector<uint32_t> junk;
    uint32_t cs;
    const Status st =
        connectivity_decode(grid, decoded.data(), n, stream.data(), stream.size() - cut, Limits{}, cs, junk);
    if (st) {
      EXPECT_EQ(junk.size(), cells.size()) << cut;
    }
  }
  // Bytes after the coded part: refused, or (when the garbled path happens to read them all)
  // well-formed.
  {
    std::vector<uint8_t> longer = stream;
    longer.insert(longer.end(), kVirtualZeros + 1, 0x5A);
    std::vector<uint32_t> junk;
    uint32_t cs;
    if (connectivity_decode(grid, decoded.data(), n, longer.data(), longer.size(), Limits{}, cs, junk)) {
      EXPECT_EQ(junk.size(), cells.size());
    }
  }
  return stream.size();
}

// A section whose decoding path reads a bounded number of bytes (one cell: the seed) refuses
// bytes it does not read: "unused bytes after the coded part".
TEST(ConnectivityCoder, RefusesUnusedBytes) {
  const std::vector<double> points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
  Quantization grid;
  std::vector<uint32_t> raw, order;
  ASSERT_TRUE(quantize(points.data(), 4, 3, 12, grid, raw));
  std::vector<uint8_t> geometry;
  kdtree_encode(grid, raw.data(), 4, 0, order, geometry);
  std::vector<uint32_t> q(12), rank_of(4);
  for (uint32_t i = 0; i < 4; ++i) {
    rank_of[order[i]] = i;
    std::copy(raw.begin() + order[i] * 3, raw.begin() + (order[i] + 1) * 3, q.begin() + i * 3);
  }
  const std::vector<uint32_t> cell = {rank_of[0], rank_of[1], rank_of[2]};
  std::vector<uint8_t> stream;
  connectivity_encode(grid, q.data(), 4, 3, cell.data(), 1, ConnectivityOptions{}, stream);
  std::vector<uint32_t> back;
  uint32_t cs = 0;
  ASSERT_TRUE(connectivity_decode(grid, q.data(), 4, stream.data(), stream.size(), Limits{}, cs, back));
  stream.insert(stream.end(), 64, 0xA5);
  const Status st = connectivity_decode(grid, q.data(), 4, stream.data(), stream.size(), Limits{}, cs, back);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message.find("unused bytes"), std::string::npos) << st.message;
}

// A triangulated (nx+1) x (ny+1) grid on a smooth height field: a disc with boundary.
Complex grid_surface(uint32_t nx, uint32_t ny) {
  Complex c;
  for (uint32_t y = 0; y <= ny; ++y)
    for (uint32_t x = 0; x <= nx; ++x)
      c.points.insert(c.points.end(), {double(x), double(y), 0.3 * std::sin(x * 0.4) * std::cos(y * 0.3)});
  auto id = [&](uint32_t x, uint32_t y) { return y * (nx + 1) + x; };
  for (uint32_t y = 0; y < ny; ++y)
    for (uint32_t x = 0; x < nx; ++x) {
      c.cells.insert(c.cells.end(), {id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      c.cells.insert(c.cells.end(), {id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }
  return c;
}

// The octahedron subdivided `levels` times and projected on the sphere: closed, consistent.
Complex icosphere(int levels) {
  Complex c;
  c.points = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  c.cells = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      double p[3], r = 0;
      for (int i = 0; i < 3; ++i) {
        p[i] = c.points[a * 3 + i] + c.points[b * 3 + i];
        r += p[i] * p[i];
      }
      for (int i = 0; i < 3; ++i) c.points.push_back(p[i] / std::sqrt(r));
      return mid[key] = uint32_t(c.points.size() / 3 - 1);
    };
    std::vector<uint32_t> next;
    for (size_t t = 0; t < c.cells.size(); t += 3) {
      const uint32_t a = c.cells[t], b = c.cells[t + 1], d = c.cells[t + 2];
      const uint32_t ab = midpoint(a, b), bd = midpoint(b, d), da = midpoint(d, a);
      next.insert(next.end(), {a, ab, da, ab, b, bd, da, bd, d, ab, bd, da});
    }
    c.cells = next;
  }
  return c;
}

// Kuhn triangulation of a grid of cubes in dimension d: d! simplices per cube, positively
// oriented, a pure d-manifold with boundary.
Complex kuhn_grid(uint32_t d, uint32_t side) {
  Complex c;
  c.dimension = d;
  c.cell_size = d + 1;
  std::vector<uint32_t> stride(d, 1);
  for (uint32_t a = 1; a < d; ++a) stride[a] = stride[a - 1] * (side + 1);
  uint32_t total = 1;
  for (uint32_t a = 0; a < d; ++a) total *= side + 1;
  std::mt19937 rng(d);
  for (uint32_t i = 0; i < total; ++i)
    for (uint32_t a = 0, r = i; a < d; ++a, r /= side + 1)
      c.points.push_back((r % (side + 1)) + 0.01 * (rng() % 7));  // perturbed: general position
  std::vector<uint32_t> perm(d);
  for (uint32_t i = 0; i < total; ++i) {
    bool inside = true;
    for (uint32_t a = 0, r = i; a < d; ++a, r /= side + 1) inside &= (r % (side + 1)) < side;
    if (!inside) continue;
    std::iota(perm.begin(), perm.end(), 0);
    do {
      uint32_t v = i;
      std::vector<uint32_t> s{v};
      for (uint32_t j = 0; j < d; ++j) s.push_back(v += stride[perm[j]]);
      // Orientation of this Kuhn simplex is the sign of the permutation; make it positive.
      uint32_t inv = 0;
      for (uint32_t x = 0; x < d; ++x)
        for (uint32_t y = x + 1; y < d; ++y) inv += perm[x] > perm[y];
      if (inv & 1) std::swap(s[0], s[1]);
      c.cells.insert(c.cells.end(), s.begin(), s.end());
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
  return c;
}

TEST(SameOrientedCells, EvenPermutationsOnlyAndMultisets) {
  const uint32_t a[] = {0, 1, 2, 2, 3, 4};
  const uint32_t rotated[] = {3, 4, 2, 1, 2, 0};  // both cells rotated: same orientation
  const uint32_t flipped[] = {1, 0, 2, 2, 3, 4};  // first cell reversed
  EXPECT_TRUE(same_oriented_cells(a, rotated, 2, 3));
  EXPECT_FALSE(same_oriented_cells(a, flipped, 2, 3));
  const uint32_t twice[] = {0, 1, 2, 0, 1, 2}, once_each[] = {0, 1, 2, 2, 3, 4};
  EXPECT_FALSE(same_oriented_cells(twice, once_each, 2, 3));
  const uint32_t tet[] = {0, 1, 2, 3}, tet_even[] = {1, 0, 3, 2}, tet_odd[] = {1, 0, 2, 3};
  EXPECT_TRUE(same_oriented_cells(tet, tet_even, 1, 4));
  EXPECT_FALSE(same_oriented_cells(tet, tet_odd, 1, 4));
  const uint32_t edges[] = {0, 1, 2, 3}, edges_moved[] = {2, 3, 0, 1}, edge_reversed[] = {1, 0, 2, 3};
  EXPECT_TRUE(same_oriented_cells(edges, edges_moved, 2, 2));
  EXPECT_FALSE(same_oriented_cells(edges, edge_reversed, 2, 2));
  const uint32_t degenerate[] = {3, 3, 4}, degenerate_moved[] = {3, 4, 3};
  EXPECT_TRUE(same_oriented_cells(degenerate, degenerate, 1, 3));
  EXPECT_FALSE(same_oriented_cells(degenerate, degenerate_moved, 1, 3)) << "tuples, compared as they are";
}

TEST(ConnectivityCoder, TriangleSurfaces) {
  const size_t disc = check_round_trip(grid_surface(30, 20));
  EXPECT_LT(disc * 8.0 / (31 * 21), 4.0) << "a regular triangulation costs a few bits per vertex at most";
  const Complex sphere = icosphere(4);
  const size_t closed = check_round_trip(sphere);
  EXPECT_LT(closed * 8.0 / sphere.vertex_count(), 4.0);
  for (uint32_t precision : {0u, 2u}) check_round_trip(sphere, 12, precision);
  check_round_trip(sphere, 6);
  check_round_trip(sphere, 20);
}

// Every prior orders the near list its own way; every one must round-trip every kind of complex,
// and the mesh-quality ones must actually reorder (otherwise they would equal the distance).
TEST(ConnectivityCoder, EveryPriorRoundTrips) {
  Complex sphere = grid_surface(16, 12);
  std::vector<size_t> sizes;
  for (Prior prior : {Prior::Distance, Prior::Circumradius, Prior::AspectRatio, Prior::Volume, Prior::Delaunay}) {
    SCOPED_TRACE(uint32_t(prior));
    sizes.push_back(check_round_trip(sphere, 12, 0, prior));
    check_round_trip(kuhn_grid(3, 3), 12, 0, prior);
    check_round_trip(kuhn_grid(4, 2), 10, 0, prior);
    check_round_trip(kuhn_grid(3, 3), 30, 0, prior);  // the wide (WideInt) key paths
    check_round_trip(kuhn_grid(5, 1), 8, 0, prior);   // 5-simplices: the adjugate's largest faces
  }
  EXPECT_NE(sizes[2], sizes[0]);
  EXPECT_NE(sizes[3], sizes[0]);
}

TEST(ConnectivityCoder, VolumesAndHigherDimensions) {
  check_round_trip(kuhn_grid(3, 4));
  check_round_trip(kuhn_grid(2, 6));
  check_round_trip(kuhn_grid(4, 2));
  Complex in4 = icosphere(2);  // a surface in R^4 (codimension 2)
  std::vector<double> p;
  for (size_t i = 0; i < in4.vertex_count(); ++i)
    p.insert(p.end(), {in4.points[i * 3], in4.points[i * 3 + 1], in4.points[i * 3 + 2],
                       in4.points[i * 3] * in4.points[i * 3 + 1]});
  in4.points = p;
  in4.dimension = 4;
  check_round_trip(in4);
}

TEST(ConnectivityCoder, CurvesAndGraphs) {
  Complex curve;
  curve.cell_size = 2;
  for (int i = 0; i < 200; ++i)
    curve.points.insert(curve.points.end(), {std::cos(i * 0.1), std::sin(i * 0.1), i * 0.01});
  for (uint32_t i = 0; i + 1 < 200; ++i) curve.cells.insert(curve.cells.end(), {i, i + 1});
  curve.cells.insert(curve.cells.end(), {199, 0});
  curve.cells.insert(curve.cells.end(), {50, 150});  // a chord: vertices of degree 3
  curve.cells.insert(curve.cells.end(), {7, 6});     // a reversed, repeated edge
  check_round_trip(curve);
  Complex line1d;  // a 1-D complex in R^1
  line1d.dimension = 1;
  line1d.cell_size = 2;
  for (int i = 0; i < 50; ++i) line1d.points.push_back(i * i * 0.1);
  for (uint32_t i = 0; i + 1 < 50; ++i) line1d.cells.insert(line1d.cells.end(), {i, i + 1});
  check_round_trip(line1d);
}

TEST(ConnectivityCoder, AnyTopology) {
  // Book: three triangles on one edge; plus a pinched pair of spheres sharing a vertex.
  Complex book;
  book.points = {0, 0, 0, 0, 0, 1, 1, 0, 0, -1, 0, 0, 0, 1, 0};
  book.cells = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  check_round_trip(book);
  Complex pinched = icosphere(2);
  const uint32_t offset = uint32_t(pinched.vertex_count());
  const size_t cells = pinched.cells.size();
  for (size_t i = 0; i < offset; ++i)
    pinched.points.insert(pinched.points.end(),
                          {pinched.points[i * 3] + 2, pinched.points[i * 3 + 1], pinched.points[i * 3 + 2]});
  for (size_t i = 0; i < cells; ++i) pinched.cells.push_back(pinched.cells[i] + offset);
  // Glue: the second sphere's vertex (-1,0,0)+2 = (1,0,0) is the first sphere's vertex 0.
  for (size_t i = cells; i < pinched.cells.size(); ++i)
    if (pinched.cells[i] == offset + 1) pinched.cells[i] = 0;
  check_round_trip(pinched);
  // Moebius strip: non-orientable.
  Complex mobius;
  const uint32_t segments = 40;
  for (uint32_t i = 0; i < segments; ++i)
    for (int s = -1; s <= 1; s += 2) {
      const double t = 2 * M_PI * i / segments, w = 0.3 * s;
      mobius.points.insert(mobius.points.end(), {(1 + w * std::cos(t / 2)) * std::cos(t),
                                                 (1 + w * std::cos(t / 2)) * std::sin(t), w * std::sin(t / 2)});
    }
  for (uint32_t i = 0; i < segments; ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1;
    uint32_t c = 2 * ((i + 1) % segments), d = c + 1;
    if (i + 1 == segments) std::swap(c, d);  // the half twist
    mobius.cells.insert(mobius.cells.end(), {a, c, b, b, c, d});
  }
  check_round_trip(mobius);
  // Inconsistent orientation, repeated cells, cells with a repeated vertex, unused and
  // coincident vertices, several components.
  Complex messy = grid_surface(8, 8);
  std::mt19937 rng(5);
  for (size_t t = 0; t < messy.cells.size(); t += 3)
    if (rng() % 3 == 0) std::swap(messy.cells[t], messy.cells[t + 1]);
  messy.cells.insert(messy.cells.end(), {0, 1, 10, 0, 1, 10, 1, 0, 10});
  messy.cells.insert(messy.cells.end(), {3, 3, 4, 5, 5, 5});
  for (int i = 0; i < 10; ++i) messy.points.insert(messy.points.end(), {50.0 + i, 0.0, 0.0});  // unused
  const uint32_t base = uint32_t(messy.vertex_count());
  messy.points.insert(messy.points.end(), {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0});  // coincident copies
  messy.cells.insert(messy.cells.end(), {base, base + 1, base + 2, base + 3, base + 2, base + 1});
  check_round_trip(messy);
  Complex single;
  single.points = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  single.cells = {0, 1, 2};
  check_round_trip(single);
  Complex none;
  none.points = {0, 0, 0, 1, 1, 1};
  check_round_trip(none);
}

TEST(ConnectivityCoder, CrowdedRangesNameTheApexRaw) {
  // Edge (0,1) with a near triangle, and a far triangle whose apex sits among 6000 vertices at
  // the same distance: its range would list more than 4096 candidates, so it is coded raw.
  Complex c;
  c.points = {0, 0, 0, 1, 0, 0, 0.5, 0.8, 0};
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < 6000; ++i) {
    double v[3] = {g(rng), g(rng), g(rng)};
    const double r = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    c.points.insert(c.points.end(), {0.5 + 10.5 * v[0] / r, 10.5 * v[1] / r, 10.5 * v[2] / r});
  }
  c.cells = {0, 1, 2, 1, 0, 1000};
  check_round_trip(c);
  c.cells.insert(c.cells.end(), {1, 0, 2000});  // a non-manifold third cell: the general path
  check_round_trip(c);
}

TEST(ConnectivityCoder, ConsistentOrientationCostsAlmostNothing) {
  const Complex sphere = icosphere(4);
  Complex flipped = sphere;
  std::mt19937 rng(9);
  for (size_t t = 0; t < flipped.cells.size(); t += 3)
    if (rng() % 2) std::swap(flipped.cells[t], flipped.cells[t + 1]);
  const size_t consistent = check_round_trip(sphere), random = check_round_trip(flipped);
  // Random orientations cost about a bit per cell; consistent ones nearly nothing.
  EXPECT_GT(random * 8.0 - consistent * 8.0, 0.8 * (sphere.cells.size() / 3));
}

TEST(ConnectivityCoder, CorruptSectionsFailCleanly) {
  const Prepared p = prepare(icosphere(3), 12);
  const Quantization& grid = p.grid;
  const std::vector<uint32_t>& decoded = p.decoded;
  std::vector<uint8_t> stream;
  connectivity_encode(grid, decoded.data(), p.n, 3, p.cells.data(), p.cells.size() / 3, {}, stream);
  size_t refused = 0;
  for (size_t i = 0; i < stream.size(); ++i)
    for (uint8_t mask : {0x01, 0x10, 0xFF}) {
      auto bad = stream;
      bad[i] ^= mask;
      uint32_t cs;
      std::vector<uint32_t> out;
      Status st = connectivity_decode(grid, decoded.data(), p.n, bad.data(), bad.size(), Limits{}, cs, out);
      if (!st) {
        ++refused;
        EXPECT_FALSE(st.message.empty());
      } else {
        for (uint32_t v : out) ASSERT_LT(v, p.n);
      }
    }
  EXPECT_GT(refused, stream.size());
}

}  // namespace
}  // namespace gencode

namespace gencode {
namespace {

using u128 = unsigned __int128;

// The complexes the range tests run on: every kind (curves, surfaces with and without boundary,
// volumes, 4-simplices, non-manifold and messy ones), and one whose apexes are mostly far.
std::vector<std::pair<const char*, Complex>> range_test_complexes() {
  std::vector<std::pair<const char*, Complex>> all;
  all.push_back({"grid", grid_surface(12, 9)});
  all.push_back({"icosphere", icosphere(2)});
  all.push_back({"kuhn3", kuhn_grid(3, 3)});
  all.push_back({"kuhn4", kuhn_grid(4, 2)});
  all.push_back({"kuhn2", kuhn_grid(2, 5)});
  Complex curve;
  curve.cell_size = 2;
  for (int i = 0; i < 80; ++i)
    curve.points.insert(curve.points.end(), {std::cos(i * 0.3), std::sin(i * 0.3), i * 0.05});
  for (uint32_t i = 0; i + 1 < 80; ++i) curve.cells.insert(curve.cells.end(), {i, i + 1});
  curve.cells.insert(curve.cells.end(), {10, 70, 3, 3});     // a chord; a repeated-vertex cell
  curve.points.insert(curve.points.end(), {0.5, 0.5, 0.5});  // unused
  all.push_back({"curve", curve});
  Complex messy = grid_surface(6, 6);
  messy.cells.insert(messy.cells.end(), {0, 1, 8, 1, 0, 8, 0, 1, 20, 4, 4, 5});  // repeated, non-manifold, irregular
  all.push_back({"messy", messy});
  // Far apexes: long thin triangles fanning out from a hub, each reaching across many vertices.
  Complex fan;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 300; ++i) fan.points.insert(fan.points.end(), {10 * u(rng), 10 * u(rng), u(rng)});
  for (uint32_t i = 1; i + 1 < 300; i += 2) fan.cells.insert(fan.cells.end(), {0, i, i + 1});
  all.push_back({"fan", fan});
  return all;
}

TEST(RangeKinds, EveryComplexRoundTripsWithEveryRangeKindAndStep) {
  // Steps: rough, regular, detailed (the m fraction bits), ratios 1.5, 1.05 and 3 in distance,
  // the finest (1) and the coarsest (2^20) steps.
  const uint32_t steps[] = {
      0, 32768, 16384, range_step_for_base(1.5), range_step_for_base(1.05), range_step_for_base(3.0), 1, 1u << 20};
  for (const auto& [name, complex] : range_test_complexes())
    for (RangeKind kind : {RangeKind::Distance, RangeKind::Circumradius})
      for (uint32_t step : steps)
        for (Prior prior : {Prior::Distance, Prior::Delaunay}) {
          SCOPED_TRACE(std::string(name) + " kind " + std::to_string(uint32_t(kind)) + " step " + std::to_string(step) +
                       " prior " + std::to_string(uint32_t(prior)));
          ConnectivityOptions options{prior, kind, 0, step};
          check_round_trip_with(complex, 12, options);
        }
  // The wide key paths (30 bits: no triangle fast path, WideInt circumsphere keys).
  for (const char* name : {"grid", "kuhn3", "fan"})
    for (const auto& [n, complex] : range_test_complexes())
      if (std::string(n) == name) {
        SCOPED_TRACE(name);
        check_round_trip_with(complex, 30, ConnectivityOptions{Prior::Circumradius, RangeKind::Circumradius, 0, 0});
        check_round_trip_with(complex, 30, ConnectivityOptions{Prior::Distance, RangeKind::Circumradius, 2, 0});
        check_round_trip_with(complex, 30,
                              ConnectivityOptions{Prior::Distance, RangeKind::Distance, 0, range_step_for_base(1.5)});
      }
  check_round_trip_with(kuhn_grid(5, 1), 8,
                        ConnectivityOptions{Prior::Circumradius, RangeKind::Circumradius, 0, 0});  // 5-simplices
}

TEST(RangeKinds, LegacyStepsWriteTheLegacyStream) {
  // range_step 2^(16 - m) is range_precision m: the same bytes (the header's short form).
  const Prepared p = prepare(grid_surface(10, 8), 12);
  for (uint32_t m = 0; m <= 2; ++m) {
    std::vector<uint8_t> a, b;
    connectivity_encode(p.grid, p.decoded.data(), p.n, 3, p.cells.data(), p.cells.size() / 3,
                        ConnectivityOptions{Prior::Distance, RangeKind::Distance, m, 0}, a);
    connectivity_encode(p.grid, p.decoded.data(), p.n, 3, p.cells.data(), p.cells.size() / 3,
                        ConnectivityOptions{Prior::Distance, RangeKind::Distance, 0, 65536u >> m}, b);
    EXPECT_EQ(a, b) << m;
    // method, cell size, cell count (2 bytes here), then the flags: bits 4-5 the precision m, and
    // no explicit step.
    EXPECT_EQ((a[4] >> 4) & 3, m);
    EXPECT_EQ(a[4] & 0x40, 0);
  }
}

// The shell enumeration (a ball walk in (G, v) order filtered by the exact shell test) against
// a brute-force filter over all vertices of the encoder's per-vertex range (binary64 estimate
// corrected by exact comparisons, or bisection), and the ranges against an independent
// long-double circumradius.
TEST(RangeKinds, CircumradiusShellsEqualBruteForce) {
  struct Case {
    const char* name;
    Complex complex;
    uint32_t bits;
  };
  std::vector<Case> cases;
  for (auto& [name, c] : range_test_complexes()) cases.push_back({name, c, 12});
  cases.push_back({"kuhn3_30", kuhn_grid(3, 3), 30});
  cases.push_back({"grid_30", grid_surface(8, 8), 30});
  size_t compared = 0, nonempty = 0;
  for (const Case& test : cases) {
    const Complex& c = test.complex;
    const uint32_t d = c.dimension, n = uint32_t(c.vertex_count()), k = c.cell_size - 1;
    const Prepared prepared = prepare(c, test.bits);
    const Quantization& grid = prepared.grid;
    const std::vector<uint32_t>& decoded = prepared.decoded;
    const std::vector<uint32_t>& rank_of = prepared.rank_of;
    auto point = [&](uint32_t v) { return decoded.data() + size_t(v) * d; };
    for (uint32_t step : {65536u, 16384u, range_step_for_base(1.5), 5000u})
      for (size_t cell = 0; cell < std::min<size_t>(c.cells.size() / c.cell_size, 6); ++cell) {
        uint32_t tuple[17];
        bool distinct = true;
        for (uint32_t j = 0; j <= k; ++j) tuple[j] = rank_of[c.cells[cell * c.cell_size + j]];
        for (uint32_t i = 0; i <= k; ++i)
          for (uint32_t j = i + 1; j <= k; ++j) distinct &= tuple[i] != tuple[j];
        if (!distinct) continue;
        const ConnectivityOptions options{Prior::Delaunay, RangeKind::Circumradius, 0, step};
        std::vector<uint32_t> face;
        for (uint32_t j = 1; j <= k; ++j) face.push_back(tuple[j]);
        std::sort(face.begin(), face.end());
        // G and the long-double X = 4 k^2 R^2 of every vertex.
        std::vector<long double> x(n, -1);
        std::vector<u128> g(n, 0);
        for (uint32_t v = 0; v < n; ++v) {
          for (uint32_t a = 0; a < d; ++a) {
            int64_t t = int64_t(k) * point(v)[a];
            for (uint32_t f : face) t -= point(f)[a];
            g[v] += u128(uint64_t(t < 0 ? -t : t)) * uint64_t(t < 0 ? -t : t);
          }
          // R^2 of the simplex face + v: the circumcentre c = p0 + sum_i l_i e_i solves
          // (e_i . e_j) l = |e_i|^2 / 2 (e_i = p_i - p0); R^2 = |sum l_i e_i|^2.
          std::vector<std::vector<long double>> e;
          for (uint32_t f : face)
            if (f != face[0]) {
              std::vector<long double> row(d);
              for (uint32_t a = 0; a < d; ++a) row[a] = (long double)point(f)[a] - point(face[0])[a];
              e.push_back(row);
            }
          std::vector<long double> row(d);
          for (uint32_t a = 0; a < d; ++a) row[a] = (long double)point(v)[a] - point(face[0])[a];
          e.push_back(row);
          const size_t m = e.size();
          std::vector<std::vector<long double>> A(m, std::vector<long double>(m + 1));
          for (size_t i = 0; i < m; ++i) {
            for (size_t j = 0; j < m; ++j)
              for (uint32_t a = 0; a < d; ++a) A[i][j] += e[i][a] * e[j][a];
            A[i][m] = A[i][i] / 2;
          }
          bool singular = false;
          for (size_t p = 0; p < m && !singular; ++p) {
            size_t best = p;
            for (size_t r = p + 1; r < m; ++r)
              if (std::fabs(A[r][p]) > std::fabs(A[best][p])) best = r;
            std::swap(A[p], A[best]);
            if (std::fabs(A[p][p]) < 1e-9L) singular = true;
            for (size_t r = 0; r < m && !singular; ++r)
              if (r != p) {
                const long double f = A[r][p] / A[p][p];
                for (size_t j = p; j <= m; ++j) A[r][j] -= f * A[p][j];
              }
          }
          if (singular) continue;
          long double r2 = 0;
          for (uint32_t a = 0; a < d; ++a) {
            long double s = 0;
            for (size_t i = 0; i < m; ++i) s += A[i][m] / A[i][i] * e[i][a];
            r2 += s * s;
          }
          x[v] = 4.0L * k * k * r2;
        }
        std::vector<uint32_t> candidates;
        std::vector<int64_t> ranges;
        connectivity_range_probe(grid, decoded.data(), n, c.cell_size, options, tuple, 0, 0, candidates, ranges);
        int64_t top = 0;
        for (uint32_t v = 0; v < n; ++v) {
          if (ranges[v] == INT64_MIN) continue;
          top = std::max(top, ranges[v]);
          ASSERT_GE(x[v], 0) << test.name << ": a vertex with a range has a degenerate cell";
          // The range from the long-double X: floor(L16(X) / s) - floor(L16(N) / s) - ceil(2^16 / s).
          u128 longest = 0;
          for (uint32_t i : face)
            for (uint32_t j : face) {
              u128 l = 0;
              for (uint32_t a = 0; a < d; ++a) {
                const int64_t t = int64_t(point(i)[a]) - point(j)[a];
                l += u128(uint64_t(t < 0 ? -t : t)) * uint64_t(t < 0 ? -t : t);
              }
              longest = std::max(longest, l);
            }
          const long double norm = k == 1 ? 1.0L : (long double)(k * k) * (long double)(longest ? longest : 1);
          auto l16 = [](long double y) {
            int e;
            const long double mant = std::frexp(y, &e);
            return std::floor(((e - 1) + (2 * mant - 1)) * 65536.0L);
          };
          const long double expect =
              std::max(0.0L, std::floor(l16(x[v]) / step) - std::floor(l16(norm) / step) - std::ceil(65536.0L / step));
          EXPECT_NEAR(double(ranges[v]), double(expect), 1.0) << test.name << " v " << v;
        }
        for (int64_t r = 0; r <= top + 1; ++r) {
          connectivity_range_probe(grid, decoded.data(), n, c.cell_size, options, tuple, 0, r, candidates, ranges);
          std::vector<std::pair<u128, uint32_t>> brute;
          for (uint32_t v = 0; v < n; ++v)
            if (ranges[v] == r) brute.push_back({g[v], v});
          std::sort(brute.begin(), brute.end());
          ASSERT_LT(n, 4096u);  // below the visit bound: the walk sees every vertex of the ball
          std::vector<uint32_t> expected;
          for (const auto& b : brute) expected.push_back(b.second);
          EXPECT_EQ(candidates, expected) << test.name << " step " << step << " cell " << cell << " range " << r;
          ++compared;
          nonempty += !expected.empty();
        }
      }
  }
  EXPECT_GT(nonempty, 100u);
  EXPECT_GT(compared, nonempty);
}

TEST(RangeKinds, BadRangeHeadersAreRefused) {
  const Prepared p = prepare(grid_surface(6, 5), 12);
  std::vector<uint8_t> stream;
  connectivity_encode(p.grid, p.decoded.data(), p.n, 3, p.cells.data(), p.cells.size() / 3,
                      ConnectivityOptions{Prior::Delaunay, RangeKind::Circumradius, 0, range_step_for_base(1.5)},
                      stream);
  // The flags: manifold, prior 4, explicit step (3 in bits 4-5), circumradius (bit 7).
  ASSERT_EQ(stream[3], 0x01 | (4 << 1) | (3 << 4) | 0x80);
  auto decode = [&](const std::vector<uint8_t>& s) {
    uint32_t cs;
    std::vector<uint32_t> out;
    return connectivity_decode(p.grid, p.decoded.data(), p.n, s.data(), s.size(), Limits{}, cs, out);
  };
  EXPECT_TRUE(decode(stream));
  // Bit 6 of the flags must be zero; priors above 4 are unknown.
  for (uint8_t byte : {0x41, 0xC9, 0x7F, 0xFF, 0x49}) {
    auto bad = stream;
    bad[3] = byte;
    const Status st = decode(bad);
    EXPECT_FALSE(st) << int(byte);
    EXPECT_NE(st.message.find("range precision"), std::string::npos) << st.message;
  }
  for (uint32_t prior : {5u, 6u, 7u}) {
    auto bad = stream;
    bad[3] = uint8_t((bad[3] & 0xF1) | (prior << 1));
    const Status st = decode(bad);
    EXPECT_FALSE(st) << prior;
    EXPECT_NE(st.message.find("unknown prior " + std::to_string(prior)), std::string::npos) << st.message;
  }
  // The step: 0 and 2^20 + 1 are refused, 1 and 2^20 accepted (whatever the cells then decode to).
  auto with_step = [&](uint64_t step) {
    std::vector<uint8_t> s(stream.begin(), stream.begin() + 4);
    size_t old = 4;
    while (stream[old] & 0x80) ++old;
    ++old;
    do {
      s.push_back(uint8_t((step & 0x7F) | (step > 0x7F ? 0x80 : 0)));
      step >>= 7;
    } while (step);
    s.insert(s.end(), stream.begin() + old, stream.end());
    return s;
  };
  for (uint64_t step : {0ull, (1ull << 20) + 1, 1ull << 40}) {
    const Status st = decode(with_step(step));
    EXPECT_FALSE(st);
    EXPECT_NE(st.message.find("range step"), std::string::npos) << st.message;
  }
  for (uint64_t step : {1ull, 1ull << 20}) {
    const Status st = decode(with_step(step));
    EXPECT_TRUE(st.ok || st.message.find("range step") == std::string::npos) << st.message;
  }
  EXPECT_FALSE(decode(std::vector<uint8_t>(stream.begin(), stream.begin() + 4)));  // the step cut off
}

}  // namespace
}  // namespace gencode
