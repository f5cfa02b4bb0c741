// Attributes on real meshes: the shipped surface (testdata/surfaces) and every triangle surface of
// the shared corpus (when ../shared/corpus is there), with their area-weighted vertex normals, a
// planar texture mapping and 8-bit colours, coded and checked against their error bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "gencode.h"
#include "mesh_io.h"

namespace {

namespace fs = std::filesystem;

TEST(AttributeCorpus, SurfacesWithNormalsTexcoordsColours) {
  std::vector<fs::path> paths;
  std::error_code ec;
  for (const fs::path& root : {fs::path(GENCODE_TESTDATA_DIR) / "surfaces", fs::path(GENCODE_CORPUS_DIR) / "surfaces"})
    if (fs::is_directory(root, ec))
      for (const auto& entry : fs::directory_iterator(root)) paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());
  size_t files = 0, vertices = 0, normal_bytes = 0;
  double worst_angle = 0;
  for (const fs::path& path : paths) {
    gencode::io::Mesh mesh;
    std::string error;
    if (!gencode::io::read_mesh(path.string(), mesh, error) || mesh.dimension != 3) continue;
    uint32_t cell_size = 0;
    std::vector<uint32_t> cells;
    std::vector<std::string> notes;
    gencode::io::simplicial_cells(mesh, cell_size, cells, notes);
    if (cell_size != 3) continue;
    SCOPED_TRACE(path.string());
    const size_t n = mesh.vertex_count();
    const double* p = mesh.positions.data();
    std::vector<double> normals(3 * n, 0.0), uvs(2 * n), colours(3 * n);
    for (size_t c = 0; c < cells.size(); c += 3) {
      const double* a = p + 3 * cells[c];
      const double* b = p + 3 * cells[c + 1];
      const double* d = p + 3 * cells[c + 2];
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
      const double x[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) normals[3 * cells[c + k] + j] += x[j];
    }
    for (size_t i = 0; i < n; ++i) {
      double* m = &normals[3 * i];
      const double len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
      if (len > 0)
        for (int j = 0; j < 3; ++j) m[j] /= len;
      else m[0] = m[1] = 0, m[2] = 1;
      uvs[2 * i] = p[3 * i];
      uvs[2 * i + 1] = p[3 * i + 2];
      for (int j = 0; j < 3; ++j) colours[3 * i + j] = std::floor((m[j] + 1) * 127.5) / 255.0;
    }
    gencode::MeshInput in;
    in.coords = p;
    in.vertex_count = n;
    in.cell_size = 3;
    in.cells = cells.data();
    in.cell_count = cells.size() / 3;
    gencode::AttributeInput a;
    a.kind = gencode::AttributeKind::Normal, a.components = 3, a.bits = 10, a.values = normals.data();
    in.attributes.push_back(a);
    a.id = 1, a.kind = gencode::AttributeKind::Generic, a.components = 2, a.bits = 12, a.values = uvs.data();
    in.attributes.push_back(a);
    a.id = 2, a.components = 3, a.bits = 8, a.type = gencode::ComponentType::UInt8, a.normalized = true;
    a.values = colours.data();
    in.attributes.push_back(a);
    gencode::EncodeResult enc;
    gencode::Status st = gencode::encode(in, gencode::EncodeOptions{12}, enc);
    ASSERT_TRUE(st) << st.message;
    gencode::DecodedMesh out;
    st = gencode::decode(enc.stream.data(), enc.stream.size(), out);
    ASSERT_TRUE(st) << st.message;
    ASSERT_EQ(out.info.vertex_count, n);
    double uv_range = 0;
    for (int j = 0; j < 2; ++j) {
      double lo = INFINITY, hi = -INFINITY;
      for (size_t i = 0; i < n; ++i) lo = std::min(lo, uvs[2 * i + j]), hi = std::max(hi, uvs[2 * i + j]);
      uv_range = std::max(uv_range, hi - lo);
    }
    const double uv_step = uv_range / 4095;
    for (size_t i = 0; i < n; ++i) {
      const size_t src = enc.order[i];
      float f[3];
      std::memcpy(f, out.attributes[0].data() + 12 * i, 12);
      double dot = 0;
      for (int j = 0; j < 3; ++j) dot += f[j] * normals[3 * src + j];
      const double angle = std::acos(std::min(1.0, dot));
      worst_angle = std::max(worst_angle, angle);
      ASSERT_LT(angle, 1.5 / 511) << i;  // the octahedral bound, 1.5 / C
      float t[2];
      std::memcpy(t, out.attributes[1].data() + 8 * i, 8);
      for (int j = 0; j < 2; ++j) ASSERT_NEAR(t[j], uvs[2 * src + j], 0.5 * uv_step * (1 + 1e-6) + 1e-6 * uv_range);
      for (int j = 0; j < 3; ++j) ASSERT_EQ(out.attributes[2][3 * i + j], std::lround(colours[3 * src + j] * 255));
    }
    ++files;
    vertices += n;
    normal_bytes += enc.attribute_bytes[0];
  }
  EXPECT_GT(files, 0u);
  std::printf("%zu surfaces, %zu vertices: normals at 10 bits cost %.3f bits per vertex, worst error %.5f rad\n", files,
              vertices, 8.0 * normal_bytes / double(vertices), worst_angle);
}

}  // namespace
