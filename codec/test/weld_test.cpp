// The opt-in weld (EncodeOptions::weld): vertices on one grid point with identical attributes
// merge, unused vertices go, and every kept vertex decodes exactly as without the weld.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <vector>

#include "gencode.h"

namespace gencode {
namespace {

// A UV sphere as a triangle soup (three vertices of its own per triangle) with a colour per
// vertex, plus two vertices no triangle uses.
struct Soup {
  std::vector<double> coords, colours;
  std::vector<uint32_t> cells;
  size_t distinct = 0;  // distinct positions the triangles use
};

Soup sphere_soup(uint32_t rings, uint32_t segments) {
  std::vector<double> grid;
  for (uint32_t r = 0; r <= rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      const double t = M_PI * (0.1 + 0.8 * r / rings), p = 2 * M_PI * s / segments;
      grid.insert(grid.end(), {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    }
  Soup soup;
  soup.distinct = grid.size() / 3;
  auto at = [&](uint32_t r, uint32_t s) { return r * segments + s % segments; };
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s)
      for (uint32_t v : {at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s), at(r + 1, s + 1), at(r, s + 1)}) {
        soup.cells.push_back(uint32_t(soup.coords.size() / 3));
        soup.coords.insert(soup.coords.end(), grid.begin() + 3 * v, grid.begin() + 3 * v + 3);
        soup.colours.push_back(0.25 + 0.5 * (v % 2));  // a function of the position: welds
      }
  for (double x : {5.0, -5.0}) soup.coords.insert(soup.coords.end(), {x, 0.0, 0.0}), soup.colours.push_back(0.5);
  return soup;
}

MeshInput input_of(const Soup& s, bool with_colour) {
  MeshInput m;
  m.coords = s.coords.data();
  m.vertex_count = s.coords.size() / 3;
  m.cell_size = 3;
  m.cells = s.cells.data();
  m.cell_count = s.cells.size() / 3;
  if (with_colour) {
    AttributeInput a;
    a.id = 1;
    a.values = s.colours.data();
    m.attributes.push_back(a);
  }
  return m;
}

TEST(Weld, SoupBecomesItsMeshAndDecodesAsUnwelded) {
  const Soup soup = sphere_soup(8, 12);
  for (Method method : {Method::Classic, Method::Mixed}) {
    SCOPED_TRACE(int(method));
    const MeshInput mesh = input_of(soup, true);
    EncodeOptions options;
    options.method = method;
    EncodeResult plain, welded;
    ASSERT_TRUE(encode(mesh, options, plain));
    options.weld = true;
    ASSERT_TRUE(encode(mesh, options, welded));
    EXPECT_TRUE(plain.vertex_map.empty());
    ASSERT_EQ(welded.vertex_map.size(), mesh.vertex_count);
    ASSERT_EQ(welded.order.size(), soup.distinct);
    // A soup costs more: far more by the classic method, where coincident vertices cost
    // connectivity bits; the mixed method codes them as cheap copies of one position.
    EXPECT_LT(welded.stream.size() * (method == Method::Classic ? 2 : 1), plain.stream.size());

    DecodedMesh a, b;
    ASSERT_TRUE(decode(plain.stream.data(), plain.stream.size(), a));
    ASSERT_TRUE(decode(welded.stream.data(), welded.stream.size(), b));
    ASSERT_EQ(b.info.vertex_count, soup.distinct);
    // Plain decoded vertex of input v, against the welded decoded vertex v became.
    std::vector<uint32_t> plain_index(mesh.vertex_count);
    for (size_t i = 0; i < plain.order.size(); ++i) plain_index[plain.order[i]] = uint32_t(i);
    for (size_t v = 0; v < mesh.vertex_count; ++v) {
      const uint32_t w = welded.vertex_map[v];
      if (v + 2 >= mesh.vertex_count) {
        EXPECT_EQ(w, kDroppedVertex) << "vertex " << v << " is in no triangle";
        continue;
      }
      ASSERT_LT(w, b.info.vertex_count);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(b.positions[w * 3 + k], a.positions[plain_index[v] * 3 + k]);
      EXPECT_EQ(b.attributes[0].size(), b.info.vertex_count * sizeof(float));
      float x, y;
      std::memcpy(&x, &b.attributes[0][w * sizeof(float)], sizeof x);
      std::memcpy(&y, &a.attributes[0][plain_index[v] * sizeof(float)], sizeof y);
      EXPECT_EQ(x, y);
    }
    // The triangles, through order: the soup's triangles on their representatives.
    std::vector<uint32_t> back(b.cells.size());
    for (size_t i = 0; i < back.size(); ++i) back[i] = welded.order[b.cells[i]];
    EXPECT_TRUE(same_oriented_cells(cells_as_coded(soup.cells.data(), soup.cells.size(), welded).data(), back.data(),
                                    soup.cells.size() / 3, 3));
  }
}

TEST(Weld, DifferentAttributesStayApart) {
  Soup soup = sphere_soup(6, 8);
  for (size_t i = 0; i < soup.colours.size(); ++i) soup.colours[i] = double(i % 3) / 2;  // seams everywhere
  const MeshInput mesh = input_of(soup, true);
  EncodeOptions options;
  options.weld = true;
  EncodeResult welded;
  ASSERT_TRUE(encode(mesh, options, welded));
  std::map<std::pair<uint32_t, double>, uint32_t> expected;  // (position class, colour) -> first vertex
  std::map<std::vector<double>, uint32_t> position_class;
  for (size_t v = 0; v + 2 < mesh.vertex_count; ++v) {
    const std::vector<double> p(soup.coords.begin() + 3 * v, soup.coords.begin() + 3 * v + 3);
    const uint32_t c = position_class.emplace(p, uint32_t(position_class.size())).first->second;
    expected.emplace(std::make_pair(c, soup.colours[v]), uint32_t(v));
  }
  EXPECT_EQ(welded.order.size(), expected.size());
  // Without attributes the same soup welds to its positions.
  EncodeResult positions_only;
  ASSERT_TRUE(encode(input_of(soup, false), options, positions_only));
  EXPECT_EQ(positions_only.order.size(), soup.distinct);
}

TEST(Weld, PointSetsMergeCoincidentPointsAndDropNothing) {
  std::vector<double> coords;
  for (int i = 0; i < 300; ++i) coords.insert(coords.end(), {double(i % 100), double(i % 7), 0.5});
  EncodeOptions options;
  options.weld = true;
  EncodeResult r;
  ASSERT_TRUE(encode_points(coords.data(), 300, 3, options, r));
  EXPECT_EQ(r.order.size(), 300u);  // (i % 100, i % 7) repeats with period 700: all distinct
  for (uint32_t m : r.vertex_map) EXPECT_NE(m, kDroppedVertex);
  coords.insert(coords.end(), coords.begin(), coords.end());  // every point twice
  ASSERT_TRUE(encode_points(coords.data(), 600, 3, options, r));
  EXPECT_EQ(r.order.size(), 300u);
  for (size_t v = 0; v < 300; ++v) EXPECT_EQ(r.vertex_map[v], r.vertex_map[v + 300]);
}

}  // namespace
}  // namespace gencode
