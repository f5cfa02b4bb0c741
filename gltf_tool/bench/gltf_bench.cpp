// gencode_gltf_bench: EXT_gencode_compression against KHR_draco_mesh_compression on glTF assets,
// at the same quantisation, per section.
//   gencode_gltf_bench [--draco-transcoder PATH] [--json] DIR_OR_FILE...
// For every asset: `gencode compress` in-process (defaults: -qp 14 -qn 10 -qt 12 -qc 8 -qtg 10
// -qw 8 -qg 12) gives the bytes of each section; `draco_transcoder` at the same settings is run
// on the asset and on copies without one attribute kind (and without any), and Draco's share of
// an attribute kind is the difference ("encode with and without it"). Positions + connectivity
// are Draco's stream without any attribute. Draco gets the mesh content only (no materials,
// images or morph targets). Times: our in-process compress against the draco_transcoder run.
#include <tiny_gltf.h>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "gltf_transcoder.h"
#include "options.h"

namespace {

namespace fs = std::filesystem;

// The attribute kinds reported apart (the per-section table).
const std::vector<std::string> kKinds = {"NORMAL", "TEXCOORD", "COLOR", "TANGENT", "WEIGHTS", "JOINTS", "other"};

std::string kind_of(const std::string& semantic) {
  for (const std::string& k : kKinds)
    if (semantic.rfind(k, 0) == 0) return k;
  return "other";
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Bytes of the KHR_draco streams in a .glb written by draco_transcoder; -1 when it failed.
// `compressed`, when given, receives the (mesh, primitive) pairs Draco compressed: it leaves
// point and line primitives as they are, and those are then not compared.
long draco_bytes(const std::string& transcoder, const std::string& in, const std::string& out, double* ms,
                 std::set<std::pair<int, int>>* compressed = nullptr) {
  const std::string cmd = "'" + transcoder + "' -i '" + in + "' -o '" + out +
                          "' -qp 14 -qn 10 -qt 12 -qc 8 -qtg 10 -qw 8 -qg 12 >/dev/null 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  if (std::system(cmd.c_str()) != 0) return -1;
  if (ms) *ms = ms_since(t0);
  tinygltf::Model m;
  std::string err;
  std::vector<std::string> warnings;
  if (!gltf_transcoder::load_model(out, m, err, warnings)) return -1;
  long total = 0;
  // The loader decoded the Draco streams and left their views in place; the extension names them.
  for (size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& p = m.meshes[mi].primitives[pi];
      auto it = p.extensions.find("KHR_draco_mesh_compression");
      if (it == p.extensions.end()) continue;
      if (compressed) compressed->emplace(int(mi), int(pi));
      const int v = it->second.Get("bufferView").Get<int>();
      total += long(m.bufferViews[size_t(v)].byteLength);
    }
  return total;
}

struct AssetRow {
  std::string name;
  size_t vertices = 0;
  size_t not_compared = 0;                  // primitives Draco left uncompressed
  std::map<std::string, long> ours, draco;  // "positions+connectivity", kinds
  double ours_ms = 0, draco_ms = 0;
  bool draco_ok = true;
};

}  // namespace

int main(int argc, char** argv) {
  cli::Options parsed;
  std::string error;
  if (!cli::parse_options(argc, argv, 1, cli::Command::GltfBench, parsed, error)) {
    std::fprintf(stderr, "gencode_gltf_bench: %s\n", error.c_str());
    return 2;
  }
  if (parsed.help) {
    std::printf("usage: gencode_gltf_bench [--draco-transcoder PATH] [--json] DIR_OR_FILE...\n");
    return 0;
  }
  const std::string& transcoder = parsed.draco_transcoder;
  const bool json = parsed.json;
  std::vector<fs::path> files;
  for (const std::string& a : parsed.positional) {
    std::error_code ec;
    if (fs::is_directory(a, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(a))
        if (e.path().extension() == ".gltf" || e.path().extension() == ".glb") files.push_back(e.path());
    } else {
      files.push_back(a);
    }
  }
  std::sort(files.begin(), files.end());
  const fs::path tmp = fs::temp_directory_path() / ("gencode_gltf_bench_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  std::vector<AssetRow> rows;
  int failures = 0;
  for (const fs::path& file : files) {
    AssetRow row;
    row.name = file.filename().string();
    tinygltf::Model original;
    std::string error;
    std::vector<std::string> warnings;
    if (!gltf_transcoder::load_model(file.string(), original, error, warnings)) {
      std::fprintf(stderr, "%s: %s\n", row.name.c_str(), error.c_str());
      ++failures;
      continue;
    }
    // Ours.
    tinygltf::Model model = original;
    gltf_transcoder::Report report;
    const auto t0 = std::chrono::steady_clock::now();
    if (!gltf_transcoder::compress_model(model, {}, report, error) ||
        !gltf_transcoder::save_model(model, (tmp / "ours.glb").string(), file.string(), error)) {
      std::fprintf(stderr, "%s: %s\n", row.name.c_str(), error.c_str());
      ++failures;
      continue;
    }
    row.ours_ms = ms_since(t0);
    // Draco: the whole asset, then without each kind present, then without any attribute.
    std::vector<std::string> present;
    for (const auto& m : original.meshes)
      for (const auto& p : m.primitives)
        for (const auto& kv : p.attributes)
          if (kv.first != "POSITION" && std::find(present.begin(), present.end(), kind_of(kv.first)) == present.end())
            present.push_back(kind_of(kv.first));
    // Draco sees the mesh content only: no materials, textures or images (an asset whose image
    // file is missing, or whose material extension it does not know, would fail to load), no
    // morph targets (KHR_draco_mesh_compression has none; ours are not compared).
    tinygltf::Model mesh_only = original;
    mesh_only.images.clear(), mesh_only.textures.clear(), mesh_only.samplers.clear(), mesh_only.materials.clear();
    mesh_only.extensionsUsed.clear(), mesh_only.extensionsRequired.clear();
    for (auto& mesh : mesh_only.meshes) {
      mesh.weights.clear();
      for (auto& p : mesh.primitives) p.material = -1, p.targets.clear();
    }
    for (auto& an : mesh_only.animations)
      an.channels.erase(std::remove_if(an.channels.begin(), an.channels.end(),
                                       [](const tinygltf::AnimationChannel& c) { return c.target_path == "weights"; }),
                        an.channels.end());
    auto without = [&](const std::vector<std::string>& kinds, const std::string& tag) {
      tinygltf::Model m = mesh_only;
      for (auto& mesh : m.meshes)
        for (auto& p : mesh.primitives)
          for (auto it = p.attributes.begin(); it != p.attributes.end();)
            it = it->first != "POSITION" && std::find(kinds.begin(), kinds.end(), kind_of(it->first)) != kinds.end()
                     ? p.attributes.erase(it)
                     : std::next(it);
      std::string e;
      const fs::path in = tmp / (tag + ".glb");
      if (!gltf_transcoder::save_model(m, in.string(), file.string(), e)) return -1L;
      return draco_bytes(transcoder, in.string(), (tmp / (tag + "_draco.glb")).string(), nullptr);
    };
    long full = -1;
    std::set<std::pair<int, int>> compared;
    {
      std::string e;
      const fs::path in = tmp / "full.glb";
      if (gltf_transcoder::save_model(mesh_only, in.string(), file.string(), e))
        full = draco_bytes(transcoder, in.string(), (tmp / "full_draco.glb").string(), &row.draco_ms, &compared);
    }
    // Ours, over the primitives Draco compressed.
    for (const auto& p : report.primitives) {
      if (full >= 0 && !compared.count({p.mesh, p.primitive})) {
        row.not_compared += p.stream_bytes > 0;
        continue;
      }
      row.vertices += p.vertices;
      for (const auto& s : p.sections) {
        const std::string k = s.name == "geometry" || s.name == "connectivity" || s.name == "mixed"
                                  ? "positions+connectivity"
                              : s.name.rfind("target", 0) == 0 ? "other"
                                                               : kind_of(s.name);
        row.ours[k] += long(s.bytes);
      }
      // Header and section table bytes go with the positions.
      long sum = 0;
      for (const auto& s : p.sections) sum += long(s.bytes);
      row.ours["positions+connectivity"] += long(p.stream_bytes) - sum;
    }
    const long base = without(kKinds, "base");
    row.draco_ok = full >= 0 && base >= 0;
    if (row.draco_ok) {
      row.draco["positions+connectivity"] = base;
      for (const std::string& k : present) {
        const long w = without({k}, k);
        if (w < 0) row.draco_ok = false;
        row.draco[k] = full - w;
      }
    }
    rows.push_back(row);
  }
  fs::remove_all(tmp);

  // Table and aggregate.
  std::map<std::string, long> total_ours, total_draco;
  const std::vector<std::string> attribute_kinds = {"NORMAL", "TEXCOORD", "COLOR", "TANGENT", "WEIGHTS"};
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  if (!json)
    std::printf("%-44s %8s  %-26s %-26s %-26s %-26s %s\n", "asset", "vertices", "positions+connectivity",
                "attributes (N,UV,C,T,W)", "JOINTS+other", "whole meshes", "time ours/draco");
  for (const AssetRow& r : rows) {
    long oa = 0, da = 0, oj = 0, dj = 0;
    for (const std::string& k : attribute_kinds) {
      oa += r.ours.count(k) ? r.ours.at(k) : 0;
      da += r.draco.count(k) ? r.draco.at(k) : 0;
    }
    for (const std::string& k : {std::string("JOINTS"), std::string("other")}) {
      oj += r.ours.count(k) ? r.ours.at(k) : 0;
      dj += r.draco.count(k) ? r.draco.at(k) : 0;
    }
    // Whole meshes: every kind Draco codes (morph targets, which it has not, left out).
    long ow = 0, dw = 0;
    for (const auto& kv : r.draco) ow += r.ours.count(kv.first) ? r.ours.at(kv.first) : 0, dw += kv.second;
    const long op = r.ours.count("positions+connectivity") ? r.ours.at("positions+connectivity") : 0;
    const long dp = r.draco.count("positions+connectivity") ? r.draco.at("positions+connectivity") : 0;
    if (r.draco_ok) {
      for (const auto& kv : r.ours) total_ours[kv.first] += kv.second;
      for (const auto& kv : r.draco) total_draco[kv.first] += kv.second;
    }
    auto cell = [](long a, long b, bool ok) {
      char buf[64];
      if (!ok) std::snprintf(buf, sizeof buf, "%ld / draco failed", a);
      else std::snprintf(buf, sizeof buf, "%ld / %ld (%.3f)", a, b, b > 0 ? double(a) / double(b) : 0.0);
      return std::string(buf);
    };
    if (json) {
      nlohmann::ordered_json j;
      j["asset"] = r.name;
      j["vertices"] = r.vertices;
      j["draco_ok"] = r.draco_ok;
      j["gencode"] = r.ours;
      j["draco"] = r.draco;
      j["time_ratio"] = r.draco_ms > 0 ? r.ours_ms / r.draco_ms : 0.0;
      out.push_back(j);
    } else {
      std::printf("%-44s %8zu  %-26s %-26s %-26s %-26s %.2f\n", r.name.c_str(), r.vertices,
                  cell(op, dp, r.draco_ok).c_str(), cell(oa, da, r.draco_ok).c_str(), cell(oj, dj, r.draco_ok).c_str(),
                  cell(ow, dw, r.draco_ok).c_str(), r.draco_ms > 0 ? r.ours_ms / r.draco_ms : 0.0);
      if (r.not_compared)
        std::printf("%-44s (%zu point or line primitive(s) Draco leaves uncompressed: not compared)\n", "",
                    r.not_compared);
    }
  }
  if (json) {
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("\naggregate over assets Draco transcoded (bytes, GEncode / Draco):\n");
    long oa = 0, da = 0;
    for (const auto& kv : total_draco) {
      const long o = total_ours.count(kv.first) ? total_ours.at(kv.first) : 0;
      std::printf("  %-24s %9ld / %9ld  %.3f\n", kv.first.c_str(), o, kv.second,
                  kv.second > 0 ? double(o) / double(kv.second) : 0.0);
      if (std::find(attribute_kinds.begin(), attribute_kinds.end(), kv.first) != attribute_kinds.end())
        oa += o, da += kv.second;
    }
    std::printf("  %-24s %9ld / %9ld  %.3f\n", "attributes (N,UV,C,T,W)", oa, da,
                da > 0 ? double(oa) / double(da) : 0.0);
    long ow = 0, dw = 0;  // every kind Draco codes (morph targets, which it has not, left out)
    for (const auto& kv : total_draco) ow += total_ours.count(kv.first) ? total_ours.at(kv.first) : 0, dw += kv.second;
    std::printf("  %-24s %9ld / %9ld  %.3f\n", "whole meshes", ow, dw, dw > 0 ? double(ow) / double(dw) : 0.0);
  }
  return failures ? 1 : 0;
}
