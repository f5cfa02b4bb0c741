// Round trips of real files: the sample in testdata always, and every mesh and point cloud of
// the shared corpus when ../shared/corpus is there.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>

#include "gencode.h"
#include "mesh_io.h"

namespace {

namespace fs = std::filesystem;

// Encodes a mesh and checks the round trip: decoded vertex i is input vertex order[i] within half
// a step, order a permutation, and the decoded cells the input's cells with their orientations.
gencode::EncodeResult check_mesh(const gencode::io::Mesh& mesh, const gencode::EncodeOptions& options) {
  const size_t n = mesh.vertex_count();
  const uint32_t d = mesh.dimension;
  uint32_t cell_size = 0;
  std::vector<uint32_t> cells;
  std::vector<std::string> notes;
  gencode::io::simplicial_cells(mesh, cell_size, cells, notes);
  const size_t cell_count = cell_size ? cells.size() / cell_size : 0;
  gencode::EncodeResult enc;
  gencode::Status st =
      gencode::encode_mesh(mesh.positions.data(), n, d, cell_size, cells.data(), cell_count, options, enc);
  EXPECT_TRUE(st) << st.message;
  if (!st) return enc;
  [&] {
    gencode::DecodedMesh out;
    st = gencode::decode(enc.stream.data(), enc.stream.size(), out);
    ASSERT_TRUE(st) << st.message;
    ASSERT_EQ(out.info.vertex_count, n);
    std::vector<bool> seen(n, false);
    double worst = 0;
    for (size_t i = 0; i < n; ++i) {
      const uint32_t src = enc.order[i];
      ASSERT_LT(src, n);
      ASSERT_FALSE(seen[src]);
      seen[src] = true;
      for (uint32_t a = 0; a < d; ++a)
        worst = std::max(worst, std::abs(gencode::dequantize(out.info.grid, a, out.grid_coords[i * d + a]) -
                                         mesh.positions[size_t(src) * d + a]));
    }
    EXPECT_LE(worst, 0.5 * out.info.grid.step * (1 + 1e-9));
    // The cells, renumbered to input vertices: the same oriented cells.
    ASSERT_EQ(out.cell_count(), cell_count);
    std::vector<uint32_t> back(out.cells.size());
    for (size_t i = 0; i < back.size(); ++i) back[i] = enc.order[out.cells[i]];
    EXPECT_TRUE(gencode::same_oriented_cells(cells.data(), back.data(), cell_count, cell_size)) << "cells differ";
      }();
  if (options.method == gencode::Method::Mixed) {
    EXPECT_TRUE(cell_size != 3 || d != 3 || enc.method == gencode::Method::Mixed);
  }
  return enc;
}

// The round trip of a file (check_mesh). Returns the connectivity section's bits per vertex
// (classic), or the whole stream's (other methods); stream_bytes, when given, receives the
// stream's size.
double check_file(const fs::path& path, uint32_t bits, gencode::Prior prior = gencode::ConnectivityOptions{}.prior,
                  gencode::Method method = gencode::Method::Classic, size_t* stream_bytes = nullptr) {
  SCOPED_TRACE(path.string() + " at " + std::to_string(bits) + " bits, method " + std::to_string(int(method)));
  gencode::io::Mesh mesh;
  std::string error;
  EXPECT_TRUE(gencode::io::read_mesh(path.string(), mesh, error)) << error;
  if (!error.empty()) return 0;
  gencode::EncodeOptions options{bits};
  options.connectivity.prior = prior;
  options.method = method;
  const gencode::EncodeResult enc = check_mesh(mesh, options);
  if (stream_bytes != nullptr) *stream_bytes = enc.stream.size();
  const size_t n = mesh.vertex_count();
  return 8.0 * double(method == gencode::Method::Classic ? enc.connectivity_bytes : enc.stream.size()) / double(n);
}

std::vector<fs::path> corpus_files() {
  const fs::path root = GENCODE_CORPUS_DIR;
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return files;
  for (const char* dir : {"surfaces", "polygons", "synthetic", "points", "volumes", "higher"})
    for (const auto& e : fs::directory_iterator(root / dir, ec)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".obj" || ext == ".ply" || ext == ".node") files.push_back(e.path());
    }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(CorpusRoundTrip, ShippedSample) {
  check_file(fs::path(GENCODE_TESTDATA_DIR) / "samples" / "fandisk_points.ply", 12);
  check_file(fs::path(GENCODE_TESTDATA_DIR) / "samples" / "fandisk_points.ply", 20);
}

// Meshes whose connectivity is a function of the positions (qhull Delaunay triangulations, copied
// from the corpus): the default prior's Delaunay search rebuilds nearly every cell, where the
// circumradius order over the 8 nearest alone cannot (the apex is often not among them). At 12
// bits quantisation breaks a few near-cocircular cells; those are what the streams still pay.
TEST(CorpusRoundTrip, ReconstructableMeshesCostLittle) {
  const fs::path dir = fs::path(GENCODE_TESTDATA_DIR) / "reconstructable";
  const double plane = check_file(dir / "delaunay_plane2000.obj", 12);
  const double plane_near_only = check_file(dir / "delaunay_plane2000.obj", 12, gencode::Prior::Circumradius);
  const double simplices = check_file(dir / "delaunay4d_300.node", 12);
  const double simplices_near_only = check_file(dir / "delaunay4d_300.node", 12, gencode::Prior::Circumradius);
  EXPECT_LT(plane, 0.35);
  EXPECT_GT(plane_near_only, 2 * plane);
  EXPECT_LT(simplices, 1.5);
  EXPECT_GT(simplices_near_only, 10 * simplices);
  // At 20 bits the quantisation keeps almost every cell Delaunay.
  EXPECT_LT(check_file(dir / "delaunay_plane2000.obj", 20), plane);
}

TEST(CorpusRoundTrip, SharedCorpus) {
  const auto files = corpus_files();
  if (files.empty()) {
    std::printf("note: %s is absent; only the shipped sample was round-tripped\n", GENCODE_CORPUS_DIR);
    return;
  }
  EXPECT_GE(files.size(), 30u);
  for (const fs::path& f : files) check_file(f, 12);
  // Geometry alone at another depth (the connectivity is independent of it).
  for (const fs::path& f : files)
    if (f.extension() == ".ply") check_file(f, 16);
}

// The mixed method on every corpus file (it takes the triangle meshes in 3-D, classic the rest),
// at two depths; the automatic choice is the smaller stream, so never larger than classic, and
// on the corpus surfaces it is the mixed method that wins overall.
TEST(CorpusRoundTrip, SharedCorpusMixedAndAuto) {
  const auto files = corpus_files();
  if (files.empty()) return;
  size_t classic_total = 0, auto_total = 0, surfaces_classic = 0, surfaces_mixed = 0;
  for (const fs::path& f : files) {
    size_t classic = 0, automatic = 0, mixed = 0;
    check_file(f, 12, gencode::ConnectivityOptions{}.prior, gencode::Method::Classic, &classic);
    check_file(f, 12, gencode::ConnectivityOptions{}.prior, gencode::Method::Auto, &automatic);
    check_file(f, 12, gencode::ConnectivityOptions{}.prior, gencode::Method::Mixed, &mixed);
    EXPECT_LE(automatic, classic) << f;
    classic_total += classic;
    auto_total += automatic;
    if (f.parent_path().filename() == "surfaces") surfaces_classic += classic, surfaces_mixed += mixed;
  }
  for (const fs::path& f : files)
    if (f.parent_path().filename() == "surfaces")
      check_file(f, 16, gencode::ConnectivityOptions{}.prior, gencode::Method::Mixed);
  EXPECT_LT(auto_total, classic_total);
  EXPECT_LT(double(surfaces_mixed), 0.8 * double(surfaces_classic));
}

// --weld on real meshes: the mesh, and the same mesh as a triangle soup (three vertices of its
// own per triangle), both weld to the grid points that triangles use, and the round trip is
// exact on the representatives.
void check_weld(const fs::path& path) {
  SCOPED_TRACE(path.string() + " welded");
  gencode::io::Mesh mesh;
  std::string error;
  ASSERT_TRUE(gencode::io::read_mesh(path.string(), mesh, error)) << error;
  uint32_t cell_size = 0;
  std::vector<uint32_t> cells;
  std::vector<std::string> notes;
  gencode::io::simplicial_cells(mesh, cell_size, cells, notes);
  if (cell_size != 3 || mesh.dimension != 3) return;
  const size_t n = mesh.vertex_count();
  gencode::Quantization grid;
  std::vector<uint32_t> q;
  ASSERT_TRUE(gencode::quantize(mesh.positions.data(), n, 3, 12, grid, q));
  std::vector<std::array<uint32_t, 3>> used;
  for (uint32_t v : cells) used.push_back({q[v * 3], q[v * 3 + 1], q[v * 3 + 2]});
  std::sort(used.begin(), used.end());
  const size_t distinct = size_t(std::unique(used.begin(), used.end()) - used.begin());
  std::vector<double> soup;
  std::vector<uint32_t> soup_cells;
  for (uint32_t v : cells) {
    soup_cells.push_back(uint32_t(soup.size() / 3));
    soup.insert(soup.end(), mesh.positions.begin() + v * 3, mesh.positions.begin() + v * 3 + 3);
  }
  gencode::EncodeOptions options{12};
  options.weld = true;
  options.grid_origin = grid.origin, options.grid_step = grid.step;  // the mesh's grid for the soup too
  for (int as_soup = 0; as_soup < 2; ++as_soup) {
    const std::vector<double>& coords = as_soup ? soup : mesh.positions;
    const std::vector<uint32_t>& in_cells = as_soup ? soup_cells : cells;
    gencode::EncodeResult enc;
    ASSERT_TRUE(gencode::encode_mesh(coords.data(), coords.size() / 3, 3, 3, in_cells.data(), in_cells.size() / 3,
                                     options, enc));
    gencode::DecodedMesh out;
    ASSERT_TRUE(gencode::decode(enc.stream.data(), enc.stream.size(), out));
    EXPECT_EQ(out.info.vertex_count, distinct);
    double worst = 0;
    for (size_t i = 0; i < out.info.vertex_count; ++i)
      for (uint32_t a = 0; a < 3; ++a)
        worst = std::max(worst, std::abs(gencode::dequantize(out.info.grid, a, out.grid_coords[i * 3 + a]) -
                                         coords[size_t(enc.order[i]) * 3 + a]));
    EXPECT_LE(worst, 0.5 * out.info.grid.step * (1 + 1e-9));
    std::vector<uint32_t> back(out.cells.size());
    for (size_t i = 0; i < back.size(); ++i) back[i] = enc.order[out.cells[i]];
    EXPECT_TRUE(gencode::same_oriented_cells(gencode::cells_as_coded(in_cells.data(), in_cells.size(), enc).data(),
                                             back.data(), in_cells.size() / 3, 3));
  }
}

TEST(CorpusRoundTrip, WeldRealMeshesAndTheirSoups) {
  check_weld(fs::path(GENCODE_TESTDATA_DIR) / "surfaces" / "beetle.obj");
  for (const fs::path& f : corpus_files())
    if (f.parent_path().filename() == "surfaces") check_weld(f);
}

// Surface points (format 0.9): a dense mesh decimated by half-edge collapses that keep the vertex
// they remove, as cleaning tools do (each removed vertex is then on the surface, in no triangle).
// The mixed method codes those points from the triangles near them, smaller than by the kd-tree,
// and the round trip stays exact. The beetle, made dense by two midpoint subdivisions (which
// keep its faces flat), always; stanford-bunny (1,113 such vertices) as it is, when the shared
// corpus is there.
std::vector<uint32_t> triangles_of(const gencode::io::Mesh& mesh) {
  uint32_t cell_size = 0;
  std::vector<uint32_t> cells;
  std::vector<std::string> notes;
  gencode::io::simplicial_cells(mesh, cell_size, cells, notes);
  EXPECT_EQ(cell_size, 3u);
  return cells;
}

gencode::io::Mesh with_triangles(gencode::io::Mesh mesh, const std::vector<uint32_t>& cells) {
  mesh.polygon_vertices = cells;
  mesh.polygon_offsets.clear();
  for (size_t i = 0; i <= cells.size(); i += 3) mesh.polygon_offsets.push_back(uint32_t(i));
  return mesh;
}

// Each triangle into four, by its edges' midpoints (shared by the two triangles of an edge).
gencode::io::Mesh subdivided(gencode::io::Mesh mesh) {
  const std::vector<uint32_t> cells = triangles_of(mesh);
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoint;
  const auto mid = [&](uint32_t a, uint32_t b) {
    const auto key = std::minmax(a, b);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    const uint32_t m = uint32_t(mesh.vertex_count());
    for (int k = 0; k < 3; ++k) mesh.positions.push_back(0.5 * (mesh.positions[a * 3 + k] + mesh.positions[b * 3 + k]));
    return midpoint[key] = m;
  };
  std::vector<uint32_t> out;
  for (size_t c = 0; c < cells.size(); c += 3) {
    const uint32_t a = cells[c], b = cells[c + 1], d = cells[c + 2];
    const uint32_t ab = mid(a, b), bd = mid(b, d), da = mid(d, a);
    out.insert(out.end(), {a, ab, da, ab, b, bd, da, bd, d, ab, bd, da});
  }
  return with_triangles(mesh, out);
}

gencode::io::Mesh decimated(const gencode::io::Mesh& mesh, uint32_t every) {
  const size_t n = mesh.vertex_count();
  std::vector<uint32_t> cells = triangles_of(mesh);
  std::vector<bool> touched(n, false);
  for (uint32_t v = 0; v < n; v += every) {
    // Collapse v onto its first neighbour w unless a triangle around v was changed already.
    uint32_t w = UINT32_MAX;
    bool clean = true;
    for (size_t c = 0; c + 2 < cells.size(); c += 3)
      for (int k = 0; k < 3; ++k)
        if (cells[c + k] == v) {
          for (int j = 0; j < 3; ++j) clean = clean && !touched[cells[c + j]];
          if (w == UINT32_MAX) w = cells[c + (k + 1) % 3];
        }
    if (w == UINT32_MAX || !clean) continue;
    std::vector<uint32_t> kept;
    for (size_t c = 0; c + 2 < cells.size(); c += 3) {
      const uint32_t t[3] = {cells[c], cells[c + 1], cells[c + 2]};
      const bool has_v = t[0] == v || t[1] == v || t[2] == v, has_w = t[0] == w || t[1] == w || t[2] == w;
      if (has_v && has_w) continue;
      for (uint32_t x : t) {
        if (has_v) touched[x] = true;
        kept.push_back(x == v ? w : x);
      }
    }
    touched[w] = true;
    cells.swap(kept);
  }
  return with_triangles(mesh, cells);
}

void check_surface_points(const gencode::io::Mesh& mesh) {
  gencode::EncodeOptions with{12}, without{12};
  with.method = without.method = gencode::Method::Mixed;
  without.surface_points = false;
  const gencode::EncodeResult a = check_mesh(mesh, with), b = check_mesh(mesh, without);
  gencode::StreamInfo info_a, info_b;
  ASSERT_TRUE(gencode::read_stream_info(a.stream.data(), a.stream.size(), info_a));
  ASSERT_TRUE(gencode::read_stream_info(b.stream.data(), b.stream.size(), info_b));
  EXPECT_EQ(info_a.version_minor, gencode::kVersionMinorSurfacePoints);
  EXPECT_LT(info_b.version_minor, gencode::kVersionMinorSurfacePoints);
  EXPECT_LT(a.stream.size(), b.stream.size());
}

TEST(CorpusRoundTrip, LeftoverVerticesOnTheSurface) {
  gencode::io::Mesh beetle;
  std::string error;
  ASSERT_TRUE(
      gencode::io::read_mesh((fs::path(GENCODE_TESTDATA_DIR) / "surfaces" / "beetle.obj").string(), beetle, error))
      << error;
  const gencode::io::Mesh m = decimated(subdivided(subdivided(beetle)), 9);
  std::vector<bool> used(m.vertex_count(), false);
  for (uint32_t v : m.polygon_vertices) used[v] = true;
  EXPECT_GT(std::count(used.begin(), used.end(), false), 60) << "the decimation left too few vertices out";
  check_surface_points(m);
  const fs::path bunny = fs::path(GENCODE_CORPUS_DIR) / "surfaces" / "stanford-bunny.obj";
  std::error_code ec;
  if (!fs::exists(bunny, ec)) return;
  gencode::io::Mesh scan;
  ASSERT_TRUE(gencode::io::read_mesh(bunny.string(), scan, error)) << error;
  check_surface_points(scan);
}

}  // namespace
