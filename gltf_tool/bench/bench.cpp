// gencode_bench: GEncode against Draco on the same inputs, the same quantisation, in one run.
//   gencode_bench [--bits N] [--context-levels K] [--repeats R] [--cl L] [--json] [--synthetic N]... FILE_OR_DIR...
// For every input's vertex set: GEncode's kd-tree geometry coder and Draco's kd-tree point-cloud
// coder (compression level L, default 10), both round trips checked, sizes in bits per vertex
// and their ratio, encode/decode milliseconds (CPU time, bench_clock.h) as medians of R in-process
// repeats. Times are for comparing the two coders side by side on one machine; quote ratios, not
// absolute times.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_clock.h"
#include "draco_baseline.h"
#include "gencode.h"
#include "mesh_io.h"
#include "options.h"

namespace {

namespace fs = std::filesystem;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

bool is_mesh_file(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e == ".obj" || e == ".off" || e == ".ply" || e == ".node" || e == ".mesh";
}

struct Row {
  std::string name;
  size_t vertices = 0;
  uint32_t dimension = 0;
  size_t gencode_bytes = 0, draco_bytes = 0;
  double gencode_encode_ms = 0, gencode_decode_ms = 0, draco_encode_ms = 0, draco_decode_ms = 0;
  bool draco_ok = false;
  std::string error;
};

bool run_gencode(const gencode::io::Mesh& mesh, const gencode::EncodeOptions& options, int repeats, Row& row) {
  std::vector<double> enc_ms, dec_ms;
  gencode::EncodeResult result;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = gencode::bench::cpu_ms();
    gencode::Status st =
        gencode::encode_points(mesh.positions.data(), mesh.vertex_count(), mesh.dimension, options, result);
    enc_ms.push_back(gencode::bench::cpu_ms() - t0);
    if (!st) return row.error = "gencode: " + st.message, false;
  }
  gencode::StreamInfo info;
  if (!gencode::read_stream_info(result.stream.data(), result.stream.size(), info))
    return row.error = "gencode: bad stream", false;
  std::vector<uint32_t> q(info.vertex_count * mesh.dimension);
  std::vector<float> pos(q.size());
  for (int r = 0; r < repeats; ++r) {
    const double t0 = gencode::bench::cpu_ms();
    gencode::Status st = gencode::decode_points(result.stream.data(), result.stream.size(), q.data(), pos.data());
    dec_ms.push_back(gencode::bench::cpu_ms() - t0);
    if (!st) return row.error = "gencode decode: " + st.message, false;
  }
  // Round trip: every decoded vertex within half a step of the input vertex it stands for.
  const uint32_t d = mesh.dimension;
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    for (uint32_t a = 0; a < d; ++a) {
      const double e =
          std::abs(gencode::dequantize(info.grid, a, q[i * d + a]) - mesh.positions[size_t(result.order[i]) * d + a]);
      if (e > 0.5 * info.grid.step * (1 + 1e-9))
        return row.error = "gencode round trip off by " + std::to_string(e), false;
    }
  row.gencode_bytes = result.stream.size();
  row.gencode_encode_ms = median(enc_ms);
  row.gencode_decode_ms = median(dec_ms);
  return true;
}

// n points on the unit sphere, a scan-like surface sample of any size, reproducible.
gencode::io::Mesh sphere_sample(size_t n) {
  gencode::io::Mesh m;
  m.positions.resize(n * 3);
  std::mt19937_64 rng(n);
  std::normal_distribution<double> g(0, 1);
  for (size_t i = 0; i < n; ++i) {
    double v[3] = {g(rng), g(rng), g(rng)};
    const double r = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 1e-300;
    for (int a = 0; a < 3; ++a) m.positions[i * 3 + a] = v[a] / r;
  }
  return m;
}

// --mesh: whole meshes, geometry and connectivity, against Draco's mesh coder (edgebreaker) at
// compression levels 10 and 7, for triangle meshes in 3-D; other complexes show GEncode alone.
struct MeshRow {
  std::string name, error;
  size_t vertices = 0, cells = 0;
  uint32_t cell_size = 0, dimension = 0;
  size_t geometry_bytes = 0, connectivity_bytes = 0, total_bytes = 0;
  double encode_ms = 0, decode_ms = 0;
  gencode::baseline::DracoResult draco10, draco7;
};

gencode::io::Mesh grid_mesh(size_t triangles);

// with_draco false (--no-draco): GEncode alone, for the scaling runs up to 10^7 triangles.
int run_mesh_bench(const std::vector<fs::path>& files, const std::vector<size_t>& synthetic,
                   const gencode::EncodeOptions& options, int repeats, bool json, bool with_draco) {
  const uint32_t bits = options.bits;
  std::vector<MeshRow> rows;
  int failures = 0;
  for (size_t input = 0; input < files.size() + synthetic.size(); ++input) {
    MeshRow row;
    gencode::io::Mesh mesh;
    std::vector<uint32_t> cells;
    std::vector<std::string> notes;
    if (input < files.size()) {
      row.name = files[input].filename().string();
      if (!gencode::io::read_mesh(files[input].string(), mesh, row.error)) {
        ++failures;
        rows.push_back(row);
        continue;
      }
    } else {
      row.name = "grid_" + std::to_string(synthetic[input - files.size()]);
      mesh = grid_mesh(synthetic[input - files.size()]);
    }
    gencode::io::simplicial_cells(mesh, row.cell_size, cells, notes);
    row.vertices = mesh.vertex_count();
    row.dimension = mesh.dimension;
    row.cells = row.cell_size ? cells.size() / row.cell_size : 0;
    // The mesh's faces are in `cells` now: released, so that the bench's own memory (at 10^7
    // triangles its copies and its check were as large as the codec's tables) stays out of the
    // way of what is measured.
    std::vector<uint32_t>().swap(mesh.polygon_offsets);
    std::vector<uint32_t>().swap(mesh.polygon_vertices);
    std::vector<uint32_t>().swap(mesh.simplices);
    std::vector<double> enc_ms, dec_ms;
    gencode::EncodeResult result;
    gencode::DecodedMesh decoded;
    bool ok = true;
    for (int r = 0; r < repeats && ok; ++r) {
      double t0 = gencode::bench::cpu_ms();
      gencode::Status st = gencode::encode_mesh(mesh.positions.data(), row.vertices, mesh.dimension, row.cell_size,
                                                cells.data(), row.cells, options, result);
      enc_ms.push_back(gencode::bench::cpu_ms() - t0);
      t0 = gencode::bench::cpu_ms();
      if (st) st = gencode::decode(result.stream.data(), result.stream.size(), decoded);
      dec_ms.push_back(gencode::bench::cpu_ms() - t0);
      if (!st) row.error = st.message, ok = false;
    }
    if (ok) {
      // (Only the cells are checked: the decoded positions are released first.)
      std::vector<uint32_t>().swap(decoded.grid_coords);
      std::vector<float>().swap(decoded.positions);
      std::vector<uint32_t> back(decoded.cells.size());
      for (size_t i = 0; i < back.size(); ++i) back[i] = result.order[decoded.cells[i]];
      if (back.size() != cells.size() ||
          !gencode::same_oriented_cells(gencode::cells_as_coded(cells.data(), cells.size(), result).data(), back.data(),
                                        row.cells, row.cell_size))
        row.error = "decoded cells differ", ok = false;
    }
    if (!ok) {
      ++failures;
      rows.push_back(row);
      continue;
    }
    row.geometry_bytes = result.geometry_bytes;
    row.connectivity_bytes = result.connectivity_bytes;
    row.total_bytes = result.stream.size();
    row.encode_ms = median(enc_ms);
    row.decode_ms = median(dec_ms);
    if (with_draco && row.cell_size == 3 && mesh.dimension == 3) {
      row.draco10 = gencode::baseline::draco_mesh(mesh.positions.data(), row.vertices, cells.data(), row.cells,
                                                  int(bits), 10, repeats);
      row.draco7 = gencode::baseline::draco_mesh(mesh.positions.data(), row.vertices, cells.data(), row.cells,
                                                 int(bits), 7, repeats);
    }
    rows.push_back(row);
  }
  if (json) {
    nlohmann::ordered_json j;
    j["bits"] = bits;
    j["repeats"] = repeats;
    j["files"] = nlohmann::ordered_json::array();
    for (const MeshRow& r : rows) {
      nlohmann::ordered_json f{{"file", r.name},
                               {"vertices", r.vertices},
                               {"cells", r.cells},
                               {"cell_dimension", r.cell_size ? r.cell_size - 1 : 0}};
      if (r.error.empty()) {
        const double per = r.vertices ? 8.0 / r.vertices : 0;
        f["geometry_bpv"] = r.geometry_bytes * per;
        f["connectivity_bpv"] = r.connectivity_bytes * per;
        f["total_bpv"] = r.total_bytes * per;
        f["encode_ms"] = r.encode_ms;
        f["decode_ms"] = r.decode_ms;
        for (const auto* d : {&r.draco10, &r.draco7})
          if (d->ok)
            f[d == &r.draco10 ? "draco_cl10" : "draco_cl7"] = {
                {"total_bpv", d->bytes * per}, {"encode_ms", d->encode_ms}, {"decode_ms", d->decode_ms}};
      } else {
        f["error"] = r.error;
      }
      j["files"].push_back(f);
    }
    j["failures"] = failures;
    std::printf("%s\n", j.dump(2).c_str());
    return failures ? 1 : 0;
  }
  std::printf("GEncode meshes vs Draco edgebreaker (cl 10 and 7, positions only), %u bits, median of %d runs\n", bits,
              repeats);
  std::printf("%-26s %7s %7s %2s | %6s %6s %6s | %6s %6s %5s | %8s %8s %8s %8s\n", "file", "verts", "cells", "k", "geo",
              "conn", "total", "drc10", "drc7", "ratio", "gnc enc", "drc enc", "gnc dec", "drc dec");
  size_t sv = 0, sg = 0, sd = 0;
  // Time against Draco cl 10: of the sums over the meshes, and the range over meshes of 10^4
  // vertices or more (below that both take well under a millisecond and fixed costs decide).
  double enc_sum = 0, dec_sum = 0, drc_enc_sum = 0, drc_dec_sum = 0;
  double enc_lo = 1e300, enc_hi = 0, dec_lo = 1e300, dec_hi = 0;
  for (const MeshRow& r : rows) {
    if (!r.error.empty()) {
      std::printf("%-26s FAILED: %s\n", r.name.c_str(), r.error.c_str());
      continue;
    }
    const double per = r.vertices ? 8.0 / r.vertices : 0;
    std::printf("%-26s %7zu %7zu %2u | %6.2f %6.3f %6.2f |", r.name.c_str(), r.vertices, r.cells,
                r.cell_size ? r.cell_size - 1 : 0, r.geometry_bytes * per, r.connectivity_bytes * per,
                r.total_bytes * per);
    if (r.draco10.ok) {
      std::printf(" %6.2f %6.2f %5.3f | %7.1fms %7.1fms %7.1fms %7.1fms\n", r.draco10.bytes * per,
                  r.draco7.ok ? r.draco7.bytes * per : 0.0, double(r.total_bytes) / r.draco10.bytes, r.encode_ms,
                  r.draco10.encode_ms, r.decode_ms, r.draco10.decode_ms);
      sv += r.vertices;
      sg += r.total_bytes;
      sd += r.draco10.bytes;
      enc_sum += r.encode_ms, dec_sum += r.decode_ms;
      drc_enc_sum += r.draco10.encode_ms, drc_dec_sum += r.draco10.decode_ms;
      if (r.vertices >= 10000 && r.draco10.encode_ms > 0 && r.draco10.decode_ms > 0) {
        const double e = r.encode_ms / r.draco10.encode_ms, d = r.decode_ms / r.draco10.decode_ms;
        enc_lo = std::min(enc_lo, e), enc_hi = std::max(enc_hi, e);
        dec_lo = std::min(dec_lo, d), dec_hi = std::max(dec_hi, d);
      }
    } else {
      std::printf(" %6s %6s %5s | %7.1fms %8s %7.1fms %8s\n", "-", "-", "-", r.encode_ms, "-", r.decode_ms, "-");
    }
  }
  if (sd)
    std::printf("%-26s %7zu %7s %2s | %6s %6s %6.2f | %6.2f %6s %5.3f |\n", "TOTAL (triangle meshes)", sv, "", "", "",
                "", sg * 8.0 / sv, sd * 8.0 / sv, "", double(sg) / sd);
  if (drc_enc_sum > 0 && drc_dec_sum > 0) {
    std::printf("time against Draco cl 10, of the sums: encode %.2fx, decode %.2fx", enc_sum / drc_enc_sum,
                dec_sum / drc_dec_sum);
    if (enc_hi > 0)
      std::printf("; meshes of 10^4+ vertices: encode %.2f-%.2fx, decode %.2f-%.2fx", enc_lo, enc_hi, dec_lo, dec_hi);
    std::printf("\n");
  }
  return failures ? 1 : 0;
}

// A triangulated height field with about `triangles` triangles: a regular surface mesh of any
// size, for the scaling runs (--synthetic-mesh N).
gencode::io::Mesh grid_mesh(size_t triangles) {
  const uint32_t side = uint32_t(std::ceil(std::sqrt(double(triangles) / 2)));
  gencode::io::Mesh m;
  for (uint32_t y = 0; y <= side; ++y)
    for (uint32_t x = 0; x <= side; ++x)
      m.positions.insert(m.positions.end(), {double(x), double(y), 3.0 * std::sin(x * 0.05) * std::cos(y * 0.07)});
  m.polygon_offsets.push_back(0);
  for (uint32_t y = 0; y < side; ++y)
    for (uint32_t x = 0; x < side; ++x) {
      const uint32_t a = y * (side + 1) + x;
      for (uint32_t v : {a, a + 1, a + side + 2, a, a + side + 2, a + side + 1}) m.polygon_vertices.push_back(v);
      m.polygon_offsets.push_back(uint32_t(m.polygon_vertices.size() - 3));
      m.polygon_offsets.push_back(uint32_t(m.polygon_vertices.size()));
    }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Options parsed;
  std::string error;
  if (!cli::parse_options(argc, argv, 1, cli::Command::Bench, parsed, error)) {
    std::fprintf(stderr, "gencode_bench: %s\n", error.c_str());
    return 2;
  }
  if (parsed.help) {
    std::printf(
        "usage: gencode_bench [--mesh] [--bits N] [--context-levels K] [--repeats R] [--cl L] [--json] [--synthetic "
        "N]...\n"
        "                     [--synthetic-mesh N]... FILE_OR_DIR...\n"
        "  --mesh: code whole meshes (geometry + connectivity) and compare with Draco's edgebreaker\n"
        "  --synthetic-mesh N: also a generated grid surface of about N triangles (implies --mesh)\n"
        "  --no-draco: --mesh without Draco's side (GEncode's times alone, for the scaling runs)\n"
        "  --prior 0..4 (distance, circumradius, aspect, volume, delaunay), --range distance|circumradius,\n"
        "  --range-precision rough|regular|detailed|0|1|2|RATIO (as gencode encode): connectivity options\n");
    return 0;
  }
  if (!parsed.note.empty()) std::fprintf(stderr, "gencode_bench: %s\n", parsed.note.c_str());
  gencode::EncodeOptions& options = parsed.encode;  // --mesh: all of them; the point bench: bits and context levels
  const uint32_t bits = options.bits;
  const int repeats = parsed.repeats, cl = parsed.cl;
  const bool json = parsed.json, mesh_mode = parsed.mesh;
  const std::vector<size_t>& synthetic = parsed.synthetic;  // --synthetic N: a sphere sample of N points
  const std::vector<size_t>& synthetic_meshes =
      parsed.synthetic_meshes;  // --synthetic-mesh N: a grid surface of about N triangles
  std::vector<fs::path> inputs(parsed.positional.begin(), parsed.positional.end());
  std::vector<fs::path> files;
  for (const fs::path& p : inputs) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::recursive_directory_iterator(p, ec))
        if (e.is_regular_file() && is_mesh_file(e.path())) found.push_back(e.path());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(p);
    }
  }
  if (files.empty() && synthetic.empty() && synthetic_meshes.empty()) {
    std::fprintf(stderr, "gencode_bench: no input files\n");
    return 2;
  }
  if (mesh_mode) {
    return run_mesh_bench(files, synthetic_meshes, options, repeats, json, !parsed.no_draco);
  }

  std::vector<Row> rows;
  int failures = 0;
  const size_t inputs_count = files.size() + synthetic.size();
  for (size_t input = 0; input < inputs_count; ++input) {
    Row row;
    gencode::io::Mesh mesh;
    std::string error;
    if (input < files.size()) {
      row.name = files[input].filename().string();
      if (!gencode::io::read_mesh(files[input].string(), mesh, error)) {
        row.error = error;
        ++failures;
        rows.push_back(row);
        continue;
      }
    } else {
      row.name = "sphere_" + std::to_string(synthetic[input - files.size()]);
      mesh = sphere_sample(synthetic[input - files.size()]);
    }
    row.vertices = mesh.vertex_count();
    row.dimension = mesh.dimension;
    if (!run_gencode(mesh, gencode::EncodeOptions{bits, options.context_levels}, repeats, row)) {
      ++failures;
      rows.push_back(row);
      continue;
    }
    if (mesh.dimension == 3 && mesh.vertex_count() > 0) {
      const auto dr =
          gencode::baseline::draco_points(mesh.positions.data(), mesh.vertex_count(), int(bits), cl, repeats);
      row.draco_ok = dr.ok;
      if (dr.ok) {
        row.draco_bytes = dr.bytes;
        row.draco_encode_ms = dr.encode_ms;
        row.draco_decode_ms = dr.decode_ms;
      } else {
        row.error = "draco: " + dr.error;
        ++failures;
      }
    }
    rows.push_back(row);
  }

  size_t total_d = 0, total_vd = 0, total_gd = 0;  // *_d: rows with a Draco baseline
  double ge = 0, gd = 0, de = 0, dd = 0;
  for (const Row& r : rows) {
    if (!r.error.empty()) continue;
    if (r.draco_ok) {
      total_vd += r.vertices;
      total_d += r.draco_bytes;
      total_gd += r.gencode_bytes;
      ge += r.gencode_encode_ms;
      gd += r.gencode_decode_ms;
      de += r.draco_encode_ms;
      dd += r.draco_decode_ms;
    }
  }
  if (json) {
    nlohmann::ordered_json j;
    j["bits"] = bits;
    j["context_levels"] = options.context_levels;
    j["draco_compression_level"] = cl;
    j["repeats"] = repeats;
    j["files"] = nlohmann::ordered_json::array();
    for (const Row& r : rows) {
      nlohmann::ordered_json f;
      f["file"] = r.name;
      f["vertices"] = r.vertices;
      f["dimension"] = r.dimension;
      f["gencode_bytes"] = r.gencode_bytes;
      f["gencode_bpv"] = r.vertices ? r.gencode_bytes * 8.0 / r.vertices : 0.0;
      f["gencode_encode_ms"] = r.gencode_encode_ms;
      f["gencode_decode_ms"] = r.gencode_decode_ms;
      if (r.draco_ok) {
        f["draco_bytes"] = r.draco_bytes;
        f["draco_bpv"] = r.draco_bytes * 8.0 / r.vertices;
        f["draco_encode_ms"] = r.draco_encode_ms;
        f["draco_decode_ms"] = r.draco_decode_ms;
        f["size_ratio"] = double(r.gencode_bytes) / r.draco_bytes;
      }
      if (!r.error.empty()) f["error"] = r.error;
      j["files"].push_back(f);
    }
    j["total"] = {{"vertices", total_vd},
                  {"gencode_bytes", total_gd},
                  {"draco_bytes", total_d},
                  {"size_ratio", total_d ? double(total_gd) / total_d : 0.0},
                  {"encode_time_ratio", de > 0 ? ge / de : 0.0},
                  {"decode_time_ratio", dd > 0 ? gd / dd : 0.0}};
    j["failures"] = failures;
    std::printf("%s\n", j.dump(2).c_str());
    return failures ? 1 : 0;
  }
  std::printf("GEncode kd-tree vs Draco kd-tree point cloud (cl %d), %u bits, median of %d runs\n", cl, bits, repeats);
  std::printf("%-28s %9s | %8s %8s %6s | %8s %8s %8s %8s\n", "file", "vertices", "gnc bpv", "drc bpv", "ratio",
              "gnc enc", "drc enc", "gnc dec", "drc dec");
  for (const Row& r : rows) {
    if (!r.error.empty()) {
      std::printf("%-28s FAILED: %s\n", r.name.c_str(), r.error.c_str());
      continue;
    }
    const double g = r.vertices ? r.gencode_bytes * 8.0 / r.vertices : 0.0;
    if (r.draco_ok)
      std::printf("%-28s %9zu | %8.3f %8.3f %6.3f | %7.2fms %7.2fms %7.2fms %7.2fms\n", r.name.c_str(), r.vertices, g,
                  r.draco_bytes * 8.0 / r.vertices, double(r.gencode_bytes) / r.draco_bytes, r.gencode_encode_ms,
                  r.draco_encode_ms, r.gencode_decode_ms, r.draco_decode_ms);
    else
      std::printf("%-28s %9zu | %8.3f %8s %6s | %7.2fms %8s %7.2fms %8s  (%uD: no Draco baseline)\n", r.name.c_str(),
                  r.vertices, g, "-", "-", r.gencode_encode_ms, "-", r.gencode_decode_ms, "-", r.dimension);
  }
  if (total_vd > 0)
    std::printf("%-28s %9zu | %8.3f %8.3f %6.3f | time ratios gencode/draco: encode %.2f, decode %.2f\n", "TOTAL (3-D)",
                total_vd, total_gd * 8.0 / total_vd, total_d * 8.0 / total_vd, double(total_gd) / total_d,
                de > 0 ? ge / de : 0.0, dd > 0 ? gd / dd : 0.0);
  return failures ? 1 : 0;
}
