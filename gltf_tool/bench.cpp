// gencode_bench: GEncode against Draco on the same inputs, the same quantisation, in one run.
//   gencode_bench [--bits N] [--context-levels K] [--repeats R] [--cl L] [--json] FILE_OR_DIR...
// For every input's vertex set: GEncode's kd-tree geometry coder and Draco's kd-tree point-cloud
// coder (compression level L, default 10), both round trips checked, sizes in bits per vertex
// and their ratio, encode/decode milliseconds as medians of R in-process repeats. Times are for
// comparing the two coders side by side on one machine; quote ratios, not absolute times.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "draco_baseline.h"
#include "gencode.h"
#include "mesh_io.h"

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
    const auto t0 = std::chrono::steady_clock::now();
    gencode::Status st = gencode::encode_points(mesh.positions.data(), mesh.vertex_count(), mesh.dimension,
                                                options, result);
    enc_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!st) return row.error = "gencode: " + st.message, false;
  }
  gencode::StreamInfo info;
  if (!gencode::read_stream_info(result.stream.data(), result.stream.size(), info))
    return row.error = "gencode: bad stream", false;
  std::vector<uint32_t> q(info.vertex_count * mesh.dimension);
  std::vector<float> pos(q.size());
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    gencode::Status st = gencode::decode_points(result.stream.data(), result.stream.size(), q.data(), pos.data());
    dec_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!st) return row.error = "gencode decode: " + st.message, false;
  }
  // Round trip: every decoded vertex within half a step of the input vertex it stands for.
  const uint32_t d = mesh.dimension;
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    for (uint32_t a = 0; a < d; ++a) {
      const double e = std::abs(gencode::dequantize(info.grid, a, q[i * d + a]) -
                                mesh.positions[size_t(result.order[i]) * d + a]);
      if (e > 0.5 * info.grid.step * (1 + 1e-9)) return row.error = "gencode round trip off by " + std::to_string(e), false;
    }
  row.gencode_bytes = result.stream.size();
  row.gencode_encode_ms = median(enc_ms);
  row.gencode_decode_ms = median(dec_ms);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t bits = 12, context_levels = 0;
  int repeats = 5, cl = 10;
  bool json = false;
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](int lo, int hi) {
      if (i + 1 >= argc) { std::fprintf(stderr, "gencode_bench: %s needs a value\n", a.c_str()); std::exit(2); }
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end || v < lo || v > hi) { std::fprintf(stderr, "gencode_bench: %s wants %d..%d\n", a.c_str(), lo, hi); std::exit(2); }
      return int(v);
    };
    if (a == "--bits") bits = uint32_t(value(1, 30));
    else if (a == "--repeats") repeats = value(1, 1000);
    else if (a == "--context-levels") context_levels = uint32_t(value(0, 255));
    else if (a == "--cl") cl = value(0, 10);
    else if (a == "--json") json = true;
    else if (a == "--help" || a == "-h") {
      std::printf("usage: gencode_bench [--bits N] [--context-levels K] [--repeats R] [--cl L] [--json] FILE_OR_DIR...\n");
      return 0;
    } else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "gencode_bench: unknown option %s\n", a.c_str()); return 2; }
    else inputs.push_back(a);
  }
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
  if (files.empty()) { std::fprintf(stderr, "gencode_bench: no input files\n"); return 2; }

  std::vector<Row> rows;
  int failures = 0;
  for (const fs::path& f : files) {
    Row row;
    row.name = f.filename().string();
    gencode::io::Mesh mesh;
    std::string error;
    if (!gencode::io::read_mesh(f.string(), mesh, error)) { row.error = error; ++failures; rows.push_back(row); continue; }
    row.vertices = mesh.vertex_count();
    row.dimension = mesh.dimension;
    if (!run_gencode(mesh, gencode::EncodeOptions{bits, context_levels}, repeats, row)) { ++failures; rows.push_back(row); continue; }
    if (mesh.dimension == 3 && mesh.vertex_count() > 0) {
      const auto dr = gencode::baseline::draco_points(mesh.positions.data(), mesh.vertex_count(), int(bits), cl, repeats);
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
      ge += r.gencode_encode_ms; gd += r.gencode_decode_ms; de += r.draco_encode_ms; dd += r.draco_decode_ms;
    }
  }
  if (json) {
    std::printf("{\"bits\": %u, \"draco_compression_level\": %d, \"repeats\": %d, \"files\": [\n", bits, cl, repeats);
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      std::printf("  {\"file\": \"%s\", \"vertices\": %zu, \"dimension\": %u, \"gencode_bytes\": %zu, "
                  "\"gencode_bpv\": %.4f, \"gencode_encode_ms\": %.3f, \"gencode_decode_ms\": %.3f",
                  r.name.c_str(), r.vertices, r.dimension, r.gencode_bytes,
                  r.vertices ? r.gencode_bytes * 8.0 / r.vertices : 0.0, r.gencode_encode_ms, r.gencode_decode_ms);
      if (r.draco_ok)
        std::printf(", \"draco_bytes\": %zu, \"draco_bpv\": %.4f, \"draco_encode_ms\": %.3f, \"draco_decode_ms\": %.3f, "
                    "\"size_ratio\": %.4f",
                    r.draco_bytes, r.draco_bytes * 8.0 / r.vertices, r.draco_encode_ms, r.draco_decode_ms,
                    double(r.gencode_bytes) / r.draco_bytes);
      if (!r.error.empty()) std::printf(", \"error\": \"%s\"", r.error.c_str());
      std::printf("}%s\n", i + 1 < rows.size() ? "," : "");
    }
    std::printf("], \"total\": {\"vertices\": %zu, \"gencode_bytes\": %zu, \"draco_bytes\": %zu, \"size_ratio\": %.4f, "
                "\"encode_time_ratio\": %.3f, \"decode_time_ratio\": %.3f}, \"failures\": %d}\n",
                total_vd, total_gd, total_d, total_d ? double(total_gd) / total_d : 0.0, de > 0 ? ge / de : 0.0,
                dd > 0 ? gd / dd : 0.0, failures);
    return failures ? 1 : 0;
  }
  std::printf("GEncode kd-tree vs Draco kd-tree point cloud (cl %d), %u bits, median of %d runs\n", cl, bits, repeats);
  std::printf("%-28s %9s | %8s %8s %6s | %8s %8s %8s %8s\n", "file", "vertices", "gnc bpv", "drc bpv", "ratio",
              "gnc enc", "drc enc", "gnc dec", "drc dec");
  for (const Row& r : rows) {
    if (!r.error.empty()) { std::printf("%-28s FAILED: %s\n", r.name.c_str(), r.error.c_str()); continue; }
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
