#include "meshopt_input.h"

#include <meshoptimizer.h>

#include <fstream>
#include <iterator>
#include <map>

namespace gltf_transcoder {
namespace {

const char* const kNames[] = {"EXT_meshopt_compression", "KHR_meshopt_compression"};

const nlohmann::json* meshopt_extension(const nlohmann::json& object) {
  if (!object.is_object() || !object.contains("extensions") || !object["extensions"].is_object()) return nullptr;
  for (const char* name : kNames)
    if (object["extensions"].contains(name) && object["extensions"][name].is_object())
      return &object["extensions"][name];
  return nullptr;
}

void erase_extension(nlohmann::json& object) {
  for (const char* name : kNames) object["extensions"].erase(name);
  if (object["extensions"].empty()) object.erase("extensions");
}

void erase_name(nlohmann::json& doc, const char* list) {
  if (!doc.contains(list) || !doc[list].is_array()) return;
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& e : doc[list])
    if (!(e == kNames[0] || e == kNames[1])) kept.push_back(e);
  if (kept.empty()) doc.erase(list);
  else doc[list] = kept;
}

std::string base64(const std::vector<uint8_t>& data) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < data.size(); i += 3) {
    const uint32_t v = uint32_t(data[i]) << 16 | (i + 1 < data.size() ? uint32_t(data[i + 1]) << 8 : 0) |
                       (i + 2 < data.size() ? uint32_t(data[i + 2]) : 0);
    out += digits[v >> 18 & 63];
    out += digits[v >> 12 & 63];
    out += i + 1 < data.size() ? digits[v >> 6 & 63] : '=';
    out += i + 2 < data.size() ? digits[v & 63] : '=';
  }
  return out;
}

// The bytes of buffer `index`: the GLB's BIN chunk, or an external file.
bool source_bytes(const nlohmann::json& doc, size_t index, const std::vector<uint8_t>& bin, bool binary,
                  const std::string& base_dir, std::map<size_t, std::vector<uint8_t>>& files,
                  const std::vector<uint8_t>*& out, std::string& error) {
  const nlohmann::json& b = doc["buffers"][index];
  if (!b.contains("uri")) {
    if (!binary || index != 0)
      return error = "EXT_meshopt_compression: buffer " + std::to_string(index) + " has no data", false;
    out = &bin;
    return true;
  }
  const std::string uri = b["uri"].is_string() ? b["uri"].get<std::string>() : std::string();
  if (uri.empty() || uri.rfind("data:", 0) == 0)
    return error = "EXT_meshopt_compression: buffer " + std::to_string(index) + ": data URIs are not supported", false;
  if (!files.count(index)) {
    std::ifstream f(base_dir.empty() ? uri : base_dir + "/" + uri, std::ios::binary);
    if (!f) return error = "EXT_meshopt_compression: cannot read buffer " + uri, false;
    files[index].assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  out = &files[index];
  return true;
}

// One view's data, decoded as the extension describes it.
bool decode_view(const nlohmann::json& ext, const std::vector<uint8_t>& source, std::vector<uint8_t>& out,
                 std::string& error) {
  const size_t offset = ext.value("byteOffset", size_t(0)), length = ext.value("byteLength", size_t(0));
  const size_t stride = ext.value("byteStride", size_t(0)), count = ext.value("count", size_t(0));
  const std::string mode = ext.value("mode", std::string()), filter = ext.value("filter", std::string("NONE"));
  if (offset > source.size() || length > source.size() - offset || stride == 0 || stride > 256 ||
      count > (size_t(1) << 32) / stride)
    return error = "EXT_meshopt_compression: a buffer view's source is out of range", false;
  out.assign(count * stride, 0);
  const unsigned char* src = source.data() + offset;
  int rc = -1;
  if (mode == "ATTRIBUTES") rc = meshopt_decodeVertexBuffer(out.data(), count, stride, src, length);
  else if (mode == "TRIANGLES") rc = meshopt_decodeIndexBuffer(out.data(), count, stride, src, length);
  else if (mode == "INDICES") rc = meshopt_decodeIndexSequence(out.data(), count, stride, src, length);
  else return error = "EXT_meshopt_compression: unknown mode '" + mode + "'", false;
  if (rc != 0) return error = "EXT_meshopt_compression: a " + mode + " buffer view does not decode", false;
  if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), count, stride);
  else if (filter == "QUATERNION") meshopt_decodeFilterQuat(out.data(), count, stride);
  else if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(out.data(), count, stride);
  else if (filter != "NONE") return error = "EXT_meshopt_compression: unknown filter '" + filter + "'", false;
  return true;
}

}  // namespace

bool decode_meshopt_views(nlohmann::json& doc, std::vector<uint8_t>& bin, bool binary, const std::string& base_dir,
                          bool& changed, std::string& error) {
  changed = false;
  if (!doc.contains("bufferViews") || !doc["bufferViews"].is_array() || !doc.contains("buffers") ||
      !doc["buffers"].is_array())
    return true;
  nlohmann::json& views = doc["bufferViews"];
  nlohmann::json& buffers = doc["buffers"];
  std::map<size_t, std::vector<uint8_t>> files;
  std::vector<uint8_t> decoded;                   // every decoded view, each 4-byte aligned
  std::vector<std::pair<size_t, size_t>> placed;  // view, offset in `decoded`
  for (size_t v = 0; v < views.size(); ++v) {
    const nlohmann::json* ext = meshopt_extension(views[v]);
    if (!ext) continue;
    const size_t source = ext->value("buffer", size_t(0));
    if (source >= buffers.size()) return error = "EXT_meshopt_compression: missing buffer", false;
    const std::vector<uint8_t>* bytes = nullptr;
    if (!source_bytes(doc, source, bin, binary, base_dir, files, bytes, error)) return false;
    std::vector<uint8_t> out;
    if (!decode_view(*ext, *bytes, out, error)) return false;
    while (decoded.size() % 4) decoded.push_back(0);
    placed.emplace_back(v, decoded.size());
    decoded.insert(decoded.end(), out.begin(), out.end());
  }
  if (placed.empty()) return true;
  changed = true;
  // The fallback buffers (a byteLength, no data) go; the other buffers are renumbered.
  std::vector<int> renumber(buffers.size(), -1);
  nlohmann::json kept = nlohmann::json::array();
  for (size_t b = 0; b < buffers.size(); ++b) {
    const nlohmann::json* ext = meshopt_extension(buffers[b]);
    if (ext && ext->value("fallback", false)) continue;
    renumber[b] = int(kept.size());
    kept.push_back(buffers[b]);
  }
  std::vector<bool> decoded_view(views.size(), false);
  for (const auto& pv : placed) decoded_view[pv.first] = true;
  for (size_t v = 0; v < views.size(); ++v) {
    const int b = views[v].value("buffer", 0);
    if (!decoded_view[v] && b >= 0 && size_t(b) < renumber.size() && renumber[size_t(b)] < 0)
      return error = "EXT_meshopt_compression: buffer view " + std::to_string(v) + " reads a fallback buffer", false;
  }
  size_t target = 0, base = 0;
  if (binary && !kept.empty() && !kept[0].contains("uri")) {
    while (bin.size() % 4) bin.push_back(0);
    base = bin.size();
    bin.insert(bin.end(), decoded.begin(), decoded.end());
    kept[0]["byteLength"] = bin.size();
  } else {
    target = kept.size();
    kept.push_back(
        {{"byteLength", decoded.size()}, {"uri", "data:application/octet-stream;base64," + base64(decoded)}});
  }
  for (size_t v = 0; v < views.size(); ++v) {
    const int b = views[v].value("buffer", 0);
    if (b >= 0 && size_t(b) < renumber.size() && renumber[size_t(b)] >= 0) views[v]["buffer"] = renumber[size_t(b)];
  }
  for (const auto& [v, at] : placed) {
    erase_extension(views[v]);
    views[v]["buffer"] = target;
    views[v]["byteOffset"] = base + at;
  }
  doc["buffers"] = kept;
  erase_name(doc, "extensionsUsed");
  erase_name(doc, "extensionsRequired");
  return true;
}

}  // namespace gltf_transcoder
