// The glTF transcoder for EXT_gencode_compression (extension_spec/README.md, "glTF Schema Updates" and "Conformance").
// The model is edited in place: coded accessors lose their bufferView (kept ones are never
// renumbered, so references from unknown extensions stay valid), an accessor shared with data
// still needed elsewhere is duplicated instead, and the buffers are rebuilt at the end from the
// buffer views that something still references.
#include "gltf_transcoder.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <set>

#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "files.h"
#include "gencode.h"
#include "meshopt_input.h"
#include "task_pool.h"

namespace gltf_transcoder {

bool to_codec_type(int component_type, gencode::ComponentType& out) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: out = gencode::ComponentType::Float32; return true;
    case TINYGLTF_COMPONENT_TYPE_BYTE: out = gencode::ComponentType::Int8; return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out = gencode::ComponentType::UInt8; return true;
    case TINYGLTF_COMPONENT_TYPE_SHORT: out = gencode::ComponentType::Int16; return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: out = gencode::ComponentType::UInt16; return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: out = gencode::ComponentType::UInt32; return true;
    default: return false;
  }
}

namespace {

using tinygltf::Accessor;
using tinygltf::Model;
using tinygltf::Primitive;
using tinygltf::Value;

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

int component_bytes(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

double integer_max(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return 127.0;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 255.0;
    case TINYGLTF_COMPONENT_TYPE_SHORT: return 32767.0;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 65535.0;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return 4294967295.0;
    default: return 1.0;
  }
}

double read_component(const uint8_t* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return double(int8_t(p[0]));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return double(p[0]);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return double(v);
    }
    default: return 0.0;
  }
}

// Bytes [offset, offset + length) of a buffer view, checked.
bool view_bytes(const Model& model, int view_index, size_t offset, size_t length, const uint8_t*& out, size_t& stride,
                std::string& error) {
  if (view_index < 0 || size_t(view_index) >= model.bufferViews.size())
    return error = "buffer view " + std::to_string(view_index) + " does not exist", false;
  const tinygltf::BufferView& view = model.bufferViews[size_t(view_index)];
  if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
    return error = "buffer view " + std::to_string(view_index) + " names a missing buffer", false;
  const tinygltf::Buffer& buffer = model.buffers[size_t(view.buffer)];
  if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset ||
      offset > view.byteLength || length > view.byteLength - offset)
    return error = "buffer view " + std::to_string(view_index) + " reaches past its buffer (" + std::to_string(offset) +
                   "+" + std::to_string(length) + " of " + std::to_string(view.byteLength) + ")",
           false;
  out = buffer.data.data() + view.byteOffset + offset;
  stride = view.byteStride;
  return true;
}

// An accessor's values as float64, count * components, sparse substitution applied. With
// `as_stored` false, normalised integers are given their float meaning (v / max, at least -1).
bool read_accessor(const Model& model, int index, bool as_stored, std::vector<double>& values, std::string& error) {
  if (index < 0 || size_t(index) >= model.accessors.size())
    return error = "accessor " + std::to_string(index) + " does not exist", false;
  const Accessor& a = model.accessors[size_t(index)];
  const int comps = component_count(a.type), bytes = component_bytes(a.componentType);
  if (comps == 0 || bytes == 0) return error = "accessor " + std::to_string(index) + " has an unknown type", false;
  const size_t count = a.count, element = size_t(comps) * size_t(bytes);
  const double scale = (!as_stored && a.normalized) ? integer_max(a.componentType) : 1.0;
  auto store = [&](size_t i, const uint8_t* p) {
    for (int c = 0; c < comps; ++c) {
      double v = read_component(p + size_t(c) * size_t(bytes), a.componentType);
      if (scale != 1.0) v = std::max(v / scale, -1.0);
      values[i * size_t(comps) + size_t(c)] = v;
    }
  };
  const uint8_t* base = nullptr;
  if (a.bufferView >= 0) {  // the data is checked to be there before anything is allocated for it
    size_t stride;
    const size_t span = count == 0 ? 0 : element;
    if (!view_bytes(model, a.bufferView, a.byteOffset, 0, base, stride, error)) return false;
    if (stride == 0) stride = element;
    const size_t needed = count == 0 ? 0 : (count - 1) * stride + span;
    if (!view_bytes(model, a.bufferView, a.byteOffset, needed, base, stride, error)) return false;
  }
  values.assign(count * size_t(comps), 0.0);
  if (base) {
    size_t stride = model.bufferViews[size_t(a.bufferView)].byteStride;
    if (stride == 0) stride = element;
    for (size_t i = 0; i < count; ++i) store(i, base + i * stride);
  }
  if (a.sparse.isSparse) {
    const size_t n = size_t(a.sparse.count);
    const uint8_t* idx;
    const uint8_t* val;
    size_t unused;
    const int ibytes = component_bytes(a.sparse.indices.componentType);
    if (ibytes == 0 || (ibytes == 4 && a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT))
      return error = "accessor " + std::to_string(index) + " has bad sparse indices", false;
    if (!view_bytes(model, a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset), n * size_t(ibytes), idx,
                    unused, error) ||
        !view_bytes(model, a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset), n * element, val, unused,
                    error))
      return false;
    for (size_t k = 0; k < n; ++k) {
      const double target = read_component(idx + k * size_t(ibytes), a.sparse.indices.componentType);
      if (!(target < double(count)))
        return error = "accessor " + std::to_string(index) + ": sparse index out of range", false;
      store(size_t(target), val + k * element);
    }
  }
  return true;
}

// The cells of a primitive, strips, fans and loops converted; empty cell_size for points.
bool primitive_cells(const Model& model, const Primitive& p, size_t vertex_count, uint32_t& cell_size,
                     std::vector<uint32_t>& cells, std::string& mode, std::string& error) {
  std::vector<uint32_t> idx;
  // Beyond the decoders' default limits a stream is refused anyway; an accessor without data
  // may declare any count, so this also bounds the memory a hostile file can ask for.
  const gencode::Limits limits;
  if (p.indices >= 0 && model.accessors[size_t(p.indices)].count > 3 * limits.max_cells)
    return error = "more than 2^28 cells (decoders refuse such a stream by default)", false;
  if (p.indices >= 0) {
    std::vector<double> raw;
    if (!read_accessor(model, p.indices, true, raw, error)) return false;
    idx.reserve(raw.size());
    for (double v : raw) {
      if (!(v >= 0 && v < double(vertex_count))) return error = "an index reaches past the vertices", false;
      idx.push_back(uint32_t(v));
    }
  } else {
    idx.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) idx[i] = uint32_t(i);
  }
  cells.clear();
  const size_t n = idx.size();
  switch (p.mode) {
    case TINYGLTF_MODE_POINTS:
      if (p.indices >= 0) return error = "indexed POINTS are left as they are", false;
      cell_size = 0, mode = "points";
      return true;
    case TINYGLTF_MODE_LINE:
      if (n % 2) return error = "a LINES primitive with an odd index count", false;
      cell_size = 2, mode = "lines", cells = idx;
      return true;
    case TINYGLTF_MODE_LINE_STRIP:
    case TINYGLTF_MODE_LINE_LOOP:
      cell_size = 2, mode = "lines";
      for (size_t i = 0; i + 1 < n; ++i) cells.insert(cells.end(), {idx[i], idx[i + 1]});
      if (p.mode == TINYGLTF_MODE_LINE_LOOP && n > 2) cells.insert(cells.end(), {idx[n - 1], idx[0]});
      return true;
    case TINYGLTF_MODE_TRIANGLES:
      if (n % 3) return error = "a TRIANGLES primitive whose index count is not a multiple of 3", false;
      cell_size = 3, mode = "triangles", cells = idx;
      return true;
    case TINYGLTF_MODE_TRIANGLE_STRIP:
    case TINYGLTF_MODE_TRIANGLE_FAN:
      cell_size = 3, mode = "triangles";
      // The glTF winding rules; the degenerate triangles that stitch strips are dropped.
      for (size_t i = 0; i + 2 < n; ++i) {
        uint32_t t[3];
        if (p.mode == TINYGLTF_MODE_TRIANGLE_FAN) t[0] = idx[0], t[1] = idx[i + 1], t[2] = idx[i + 2];
        else if (i % 2 == 0) t[0] = idx[i], t[1] = idx[i + 1], t[2] = idx[i + 2];
        else t[0] = idx[i + 1], t[1] = idx[i], t[2] = idx[i + 2];
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
        cells.insert(cells.end(), t, t + 3);
      }
      return true;
    default: return error = "unknown primitive mode " + std::to_string(p.mode), false;
  }
}

// How a semantic is coded.
struct AttributePlan {
  gencode::AttributeKind kind;
  uint32_t bits;
  bool as_stored;  // the codec gets the stored integers (lossless) rather than their float meaning
};

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

AttributePlan plan_attribute(const std::string& semantic, const Accessor& a, bool morph, const CompressOptions& o) {
  const bool is_float = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (morph) {
    // Morph targets hold displacements, not unit vectors: a uniform grid for all of them.
    const uint32_t bits = semantic == "POSITION"  ? o.encode.bits
                          : semantic == "NORMAL"  ? o.normal_bits
                          : semantic == "TANGENT" ? o.tangent_bits
                                                  : o.generic_bits;
    return {gencode::AttributeKind::Generic, bits, false};
  }
  if (semantic == "NORMAL" && is_float && a.type == TINYGLTF_TYPE_VEC3)
    return {gencode::AttributeKind::Normal, o.normal_bits, false};
  if (semantic == "TANGENT" && is_float && a.type == TINYGLTF_TYPE_VEC4)
    return {gencode::AttributeKind::Tangent, o.tangent_bits, false};
  if (starts_with(semantic, "WEIGHTS_")) return {gencode::AttributeKind::Weights, o.weight_bits, false};
  if (starts_with(semantic, "JOINTS_") || (!is_float && !a.normalized))
    return {gencode::AttributeKind::Integer, 0, true};
  const uint32_t bits = starts_with(semantic, "TEXCOORD_") ? o.texcoord_bits
                        : starts_with(semantic, "COLOR_")  ? o.color_bits
                                                           : o.generic_bits;
  // Normalised integers asked for at least their own precision decode exactly as stored (the
  // codec puts them on the type's own grid). Feature ids are integers whatever their type.
  if (starts_with(semantic, "_FEATURE_ID_")) return {gencode::AttributeKind::Integer, 0, true};
  // --keep-quantization: a normalised integer's own grid, at its own bits (lossless).
  if (o.keep_quantization && !is_float && a.normalized)
    return {gencode::AttributeKind::Generic, std::max(bits, 8 * uint32_t(component_bytes(a.componentType))), false};
  return {gencode::AttributeKind::Generic, bits, false};
}

// Accessor uses outside the mesh primitives' attribute/indices/target slots: these accessors
// keep their data.
std::vector<int> accessor_uses(const Model& model) {
  std::vector<int> uses(model.accessors.size(), 0);
  auto use = [&](int i) {
    if (i >= 0 && size_t(i) < uses.size()) ++uses[size_t(i)];
  };
  for (const tinygltf::Mesh& m : model.meshes)
    for (const Primitive& p : m.primitives) {
      use(p.indices);
      for (const auto& kv : p.attributes) use(kv.second);
      for (const auto& t : p.targets)
        for (const auto& kv : t) use(kv.second);
    }
  for (const tinygltf::Skin& s : model.skins) use(s.inverseBindMatrices);
  for (const tinygltf::Animation& an : model.animations)
    for (const tinygltf::AnimationSampler& s : an.samplers) use(s.input), use(s.output);
  return uses;
}

// The accessor a coded primitive fills: the same one when no one else needs its data,
// otherwise a copy of its description (appended, so no index moves).
int claim_accessor(Model& model, std::vector<int>& uses, int index) {
  if (--uses[size_t(index)] == 0) return index;
  Accessor copy = model.accessors[size_t(index)];
  model.accessors.push_back(copy);
  uses.push_back(1);
  return int(model.accessors.size() - 1);
}

void strip_accessor_data(Accessor& a) {
  a.bufferView = -1;
  a.byteOffset = 0;
  a.sparse = decltype(a.sparse){};
  a.sparse.isSparse = false;
}

void set_bounds(Accessor& a, const std::vector<double>& values, int comps) {
  a.minValues.assign(size_t(comps), std::numeric_limits<double>::infinity());
  a.maxValues.assign(size_t(comps), -std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < values.size(); ++i) {
    const size_t c = i % size_t(comps);
    a.minValues[c] = std::min(a.minValues[c], values[i]);
    a.maxValues[c] = std::max(a.maxValues[c], values[i]);
  }
  if (values.empty()) a.minValues.clear(), a.maxValues.clear();
}

// Typed little-endian values of an accessor's component type, from float64.
void append_typed(std::vector<uint8_t>& out, const std::vector<double>& values, int component_type) {
  const size_t bytes = size_t(component_bytes(component_type));
  const size_t at = out.size();
  out.resize(at + values.size() * bytes);
  uint8_t* p = out.data() + at;
  for (double v : values) {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: *p = uint8_t(v); break;
      case TINYGLTF_COMPONENT_TYPE_BYTE: *p = uint8_t(int8_t(v)); break;
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        const int16_t x = int16_t(v);
        std::memcpy(p, &x, 2);
        break;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        const uint16_t x = uint16_t(v);
        std::memcpy(p, &x, 2);
        break;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        const uint32_t x = uint32_t(v);
        std::memcpy(p, &x, 4);
        break;
      }
      default: {
        const float x = float(v);
        std::memcpy(p, &x, 4);
        break;
      }
    }
    p += bytes;
  }
}

void add_extension_name(std::vector<std::string>& list, const std::string& name) {
  if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
}

void remove_extension_name(std::vector<std::string>& list, const std::string& name) {
  list.erase(std::remove(list.begin(), list.end(), name), list.end());
}

// Rebuilds the buffers: one buffer (index 0) holding every buffer view still referenced by an
// accessor, a sparse accessor, an image or a primitive extension, each 4-byte aligned; `extra`
// views are appended to it. Buffer views nobody references are dropped and the rest renumbered.
bool rebuild_buffers(Model& model, std::vector<std::vector<uint8_t>> extra, std::vector<int>& extra_views,
                     std::string& error) {
  std::vector<int> remap(model.bufferViews.size(), -1);
  auto mark = [&](int v) {
    if (v >= 0 && size_t(v) < remap.size()) remap[size_t(v)] = 0;
  };
  for (const Accessor& a : model.accessors) {
    mark(a.bufferView);
    if (a.sparse.isSparse) mark(a.sparse.indices.bufferView), mark(a.sparse.values.bufferView);
  }
  for (const tinygltf::Image& im : model.images) mark(im.bufferView);
  for (const tinygltf::Mesh& m : model.meshes)
    for (const Primitive& p : m.primitives) {
      auto it = p.extensions.find(kExtensionName);
      if (it != p.extensions.end() && it->second.Get("bufferView").IsInt())
        mark(it->second.Get("bufferView").Get<int>());
    }
  for (size_t v = 0; v < model.bufferViews.size(); ++v) {
    if (remap[v] < 0) continue;
    const uint8_t* unused_bytes;
    size_t unused_stride;
    if (!view_bytes(model, int(v), 0, model.bufferViews[v].byteLength, unused_bytes, unused_stride, error))
      return false;
  }
  tinygltf::Buffer merged;
  std::vector<tinygltf::BufferView> views;
  auto append = [&](const uint8_t* bytes, size_t n, tinygltf::BufferView view) {
    while (merged.data.size() % 4) merged.data.push_back(0);
    view.buffer = 0;
    view.byteOffset = merged.data.size();
    view.byteLength = n;
    merged.data.insert(merged.data.end(), bytes, bytes + n);
    views.push_back(view);
    return int(views.size() - 1);
  };
  for (size_t v = 0; v < model.bufferViews.size(); ++v) {
    if (remap[v] < 0) continue;
    const tinygltf::BufferView& old = model.bufferViews[v];
    const std::vector<uint8_t>& data = model.buffers[size_t(old.buffer)].data;
    remap[v] = append(data.data() + old.byteOffset, old.byteLength, old);
  }
  extra_views.clear();
  for (const std::vector<uint8_t>& bytes : extra) extra_views.push_back(append(bytes.data(), bytes.size(), {}));
  auto fix = [&](int& v) {
    if (v >= 0 && size_t(v) < remap.size()) v = remap[size_t(v)];
  };
  for (Accessor& a : model.accessors) {
    fix(a.bufferView);
    if (a.sparse.isSparse) fix(a.sparse.indices.bufferView), fix(a.sparse.values.bufferView);
  }
  for (tinygltf::Image& im : model.images) fix(im.bufferView);
  for (tinygltf::Mesh& m : model.meshes)
    for (Primitive& p : m.primitives) {
      auto it = p.extensions.find(kExtensionName);
      if (it == p.extensions.end()) continue;
      Value::Object o = it->second.Get<Value::Object>();
      int v = o["bufferView"].Get<int>();
      fix(v);
      o["bufferView"] = Value(v);
      it->second = Value(o);
    }
  if (!merged.data.empty() || !views.empty()) {
    model.buffers.assign(1, std::move(merged));
  } else {
    model.buffers.clear();
  }
  model.bufferViews = std::move(views);
  return true;
}

// Images that a data URI carried are moved into buffer views, so that no image is re-encoded.
void images_into_buffer(Model& model, std::vector<std::vector<uint8_t>>& extra, std::vector<int>& image_of_extra) {
  for (size_t i = 0; i < model.images.size(); ++i) {
    tinygltf::Image& im = model.images[i];
    if (im.bufferView < 0 && im.uri.empty() && !im.image.empty()) {
      extra.push_back(im.image);
      image_of_extra.push_back(int(i));
    }
  }
}

std::string mode_name(int mode) {
  if (mode == TINYGLTF_MODE_POINTS) return "points";
  if (mode <= TINYGLTF_MODE_LINE_STRIP) return "lines";
  return "triangles";
}

size_t accessor_raw_bytes(const Model& model, int index) {
  if (index < 0 || size_t(index) >= model.accessors.size()) return 0;
  const Accessor& a = model.accessors[size_t(index)];
  return a.count * size_t(component_count(a.type)) * size_t(component_bytes(a.componentType));
}

struct CodedAttribute {
  std::string semantic;
  int target = -1;    // morph target index, -1 for the base attributes
  int accessor = -1;  // the accessor the decoder fills
  uint32_t id = 0;
  int component_type = -1;  // the componentType that accessor gets (normalised), -1: its own
};

// Float values back in the domain glTF gives their semantic: quantisation can leave a colour
// at 1.00003 or a normal a little off unit length, which a loader may refuse
// (ACCESSOR_NON_CLAMPED, ACCESSOR_NON_UNIT). Colours and weights are clamped to 0..1, normals
// and tangents' directions made unit length again (a tangent's w stays its sign).
void keep_in_domain(const std::string& semantic, uint32_t components, std::vector<uint8_t>& bytes) {
  const size_t n = bytes.size() / 4;
  std::vector<float> v(n);
  std::memcpy(v.data(), bytes.data(), n * 4);
  if (starts_with(semantic, "COLOR_") || starts_with(semantic, "WEIGHTS_")) {
    for (float& x : v) x = std::min(1.0f, std::max(0.0f, x));
  } else if ((semantic == "NORMAL" && components == 3) || (semantic == "TANGENT" && components == 4)) {
    for (size_t i = 0; i + components <= n; i += components) {
      const double length = std::sqrt(double(v[i]) * v[i] + double(v[i + 1]) * v[i + 1] + double(v[i + 2]) * v[i + 2]);
      if (length > 0)
        for (int c = 0; c < 3; ++c) v[i + size_t(c)] = float(double(v[i + size_t(c)]) / length);
    }
  } else {
    return;
  }
  std::memcpy(bytes.data(), v.data(), n * 4);
}

// Integer positions (KHR_mesh_quantization input under --keep-quantization) are coded on a grid
// of step 1, so they decode to whole numbers; those must fit the accessor's type, or the stream
// does not describe it. FLOAT accessors take any decoded value.
bool is_integer_position_type(int component_type) {
  return component_type == TINYGLTF_COMPONENT_TYPE_BYTE || component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
         component_type == TINYGLTF_COMPONENT_TYPE_SHORT || component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
}

bool positions_fit_accessor(const Accessor& pa, const std::vector<double>& positions, std::string& error) {
  if (pa.type != TINYGLTF_TYPE_VEC3) return error = "the POSITION accessor is not a VEC3", false;
  if (pa.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) return true;
  if (!is_integer_position_type(pa.componentType))
    return error = "the POSITION accessor is neither FLOAT nor an 8- or 16-bit integer type", false;
  const double hi = integer_max(pa.componentType);
  const double lo = pa.componentType == TINYGLTF_COMPONENT_TYPE_BYTE    ? -128.0
                    : pa.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ? -32768.0
                                                                        : 0.0;
  for (size_t i = 0; i < positions.size(); ++i)
    if (!(positions[i] >= lo && positions[i] <= hi && positions[i] == std::floor(positions[i])))
      return error = "decoded position " + std::to_string(i / 3) + " is not a whole number in the range of the " +
                     "POSITION accessor's integer type",
             false;
  return true;
}

// Decodes one stream and returns each accessor's data (in accessor order of `coded`, then the
// indices), checking it against the accessors' descriptions.
bool decode_primitive(const Model& model, const uint8_t* data, size_t size, const std::vector<CodedAttribute>& coded,
                      int position_accessor, int indices_accessor, std::vector<std::vector<uint8_t>>& outputs,
                      std::vector<uint8_t>& index_bytes, std::vector<double>& positions, std::string& error) {
  gencode::DecodedMesh decoded;
  gencode::Status st = gencode::decode(data, size, decoded);
  if (!st) return error = st.message, false;
  const Accessor& pa = model.accessors[size_t(position_accessor)];
  if (decoded.info.grid.dimension != 3 || decoded.info.vertex_count != pa.count)
    return error = "the stream holds " + std::to_string(decoded.info.vertex_count) + " vertices of dimension " +
                   std::to_string(decoded.info.grid.dimension) + ", POSITION says " + std::to_string(pa.count),
           false;
  positions.assign(decoded.positions.begin(), decoded.positions.end());
  if (!positions_fit_accessor(pa, positions, error)) return false;
  outputs.clear();
  for (const CodedAttribute& c : coded) {
    size_t k = 0;
    while (k < decoded.info.attributes.size() && decoded.info.attributes[k].id != c.id) ++k;
    if (k == decoded.info.attributes.size())
      return error = "the stream has no attribute " + std::to_string(c.id) + " (" + c.semantic + ")", false;
    const Accessor& a = model.accessors[size_t(c.accessor)];
    const gencode::AttributeInfo& ai = decoded.info.attributes[k];
    gencode::ComponentType type;
    if (!to_codec_type(a.componentType, type) || type != ai.type || int(ai.components) != component_count(a.type) ||
        ai.normalized != a.normalized)
      return error = "attribute " + c.semantic + ": the stream holds " + std::to_string(ai.components) +
                     " components of type " + std::to_string(uint32_t(ai.type)) + (ai.normalized ? " normalized" : "") +
                     ", the accessor describes something else",
             false;
    if (decoded.attributes[k].size() != accessor_raw_bytes(model, c.accessor))
      return error = "attribute " + c.semantic + " decodes to " + std::to_string(decoded.attributes[k].size()) +
                     " bytes, its accessor describes " + std::to_string(accessor_raw_bytes(model, c.accessor)),
             false;
    if (ai.type == gencode::ComponentType::Float32 && c.target < 0)
      keep_in_domain(c.semantic, ai.components, decoded.attributes[k]);
    outputs.push_back(std::move(decoded.attributes[k]));
  }
  index_bytes.clear();
  if (indices_accessor >= 0) {
    const Accessor& ia = model.accessors[size_t(indices_accessor)];
    if (ia.type != TINYGLTF_TYPE_SCALAR || (ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                            ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                            ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
      return error = "the indices accessor is not an unsigned integer SCALAR", false;
    if (decoded.info.vertex_count > 0 && double(decoded.info.vertex_count - 1) > integer_max(ia.componentType))
      return error =
                 "the indices accessor's type cannot index " + std::to_string(decoded.info.vertex_count) + " vertices",
             false;
    if (decoded.cells.size() != ia.count)
      return error = "the stream holds " + std::to_string(decoded.cells.size()) + " corner indices, the accessor " +
                     std::to_string(ia.count),
             false;
    std::vector<double> as_double(decoded.cells.begin(), decoded.cells.end());
    append_typed(index_bytes, as_double, ia.componentType);
  }
  return true;
}

// Every index the transcoder follows, checked once, so that hostile files fail with a message.
bool check_references(const Model& model, std::string& error) {
  auto accessor_ok = [&](int i) { return i >= 0 && size_t(i) < model.accessors.size(); };
  for (size_t mi = 0; mi < model.meshes.size(); ++mi)
    for (size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
      const Primitive& p = model.meshes[mi].primitives[pi];
      const std::string where = "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi) + ": ";
      if (p.indices != -1 && !accessor_ok(p.indices)) return error = where + "indices name a missing accessor", false;
      for (const auto& kv : p.attributes)
        if (!accessor_ok(kv.second)) return error = where + kv.first + " names a missing accessor", false;
      for (const auto& t : p.targets)
        for (const auto& kv : t)
          if (!accessor_ok(kv.second))
            return error = where + "morph target " + kv.first + " names a missing accessor", false;
    }
  for (size_t i = 0; i < model.accessors.size(); ++i) {
    const Accessor& a = model.accessors[i];
    if (a.bufferView < -1 || a.bufferView >= int(model.bufferViews.size()))
      return error = "accessor " + std::to_string(i) + " names a missing buffer view", false;
    if (component_count(a.type) == 0 || component_bytes(a.componentType) == 0)
      return error = "accessor " + std::to_string(i) + " has an unknown type or componentType", false;
    if (a.count > (size_t(1) << 32)) return error = "accessor " + std::to_string(i) + " is too large", false;
  }
  for (size_t i = 0; i < model.bufferViews.size(); ++i)
    if (model.bufferViews[i].buffer < 0 || size_t(model.bufferViews[i].buffer) >= model.buffers.size())
      return error = "buffer view " + std::to_string(i) + " names a missing buffer", false;
  return true;
}

// glTF wants every vertex attribute element aligned to 4 bytes (an int8 VEC3 normal takes 3): such
// data gets each element padded to a multiple of 4, and the stride to give its buffer view
// (0: tightly packed already, no stride needed).
size_t align_vertex_elements(const Model& model, int accessor, std::vector<uint8_t>& bytes) {
  const Accessor& a = model.accessors[size_t(accessor)];
  const size_t element = size_t(component_count(a.type)) * size_t(component_bytes(a.componentType));
  if (element == 0 || element % 4 == 0) return 0;
  const size_t stride = (element + 3) / 4 * 4;
  std::vector<uint8_t> padded(a.count * stride, 0);
  for (size_t i = 0; i < a.count && (i + 1) * element <= bytes.size(); ++i)
    std::memcpy(padded.data() + i * stride, bytes.data() + i * element, element);
  bytes = std::move(padded);
  return stride;
}

// compress_model's steps, in the order it takes them. A primitive goes through read_primitive
// (its accessors as float64, its cells), encode_primitive, report_primitive, rewire_accessors
// (the accessors the decoder fills lose their data), self_check (the stream decoded again: the
// bounds come from what a decoder gets), extension_json, and keep_fallback_copy; the asset then
// through place_streams and add_fallback_buffer.

// Draco input was decoded by the loader; its extension goes.
void drop_draco_extension(Model& model) {
  bool had_draco = false;
  for (tinygltf::Mesh& m : model.meshes)
    for (Primitive& p : m.primitives)
      if (p.extensions.erase("KHR_draco_mesh_compression")) had_draco = true;
  if (had_draco) {
    remove_extension_name(model.extensionsUsed, "KHR_draco_mesh_compression");
    remove_extension_name(model.extensionsRequired, "KHR_draco_mesh_compression");
  }
}

// More vertices than a decoder takes by default (gencode::Limits): the primitive is left as it is.
bool too_many_vertices(const Accessor& position) { return position.count > gencode::Limits{}.max_vertices; }

// The scene grid: the bounding box of every POSITION accessor, step = largest side / (2^bits - 1),
// moved to binary32 values as gencode::grid_of_box does.
struct SceneGrid {
  std::vector<double> origin;
  double step = 1.0;
  size_t primitives = 0;  // in all meshes, for the progress report
};

bool scene_grid(const Model& model, uint32_t position_bits, bool keep_quantization, bool binary32, SceneGrid& grid,
                std::string& error) {
  std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
  for (const tinygltf::Mesh& m : model.meshes)
    for (const Primitive& p : m.primitives) {
      ++grid.primitives;
      auto it = p.attributes.find("POSITION");
      if (it == p.attributes.end()) continue;
      // Integer positions kept on their own grid (--keep-quantization) are not on this one, nor
      // are positions of a primitive left uncoded for its size.
      const Accessor& a = model.accessors[size_t(it->second)];
      if (too_many_vertices(a) || (keep_quantization && is_integer_position_type(a.componentType))) continue;
      std::vector<double> v;
      if (!read_accessor(model, it->second, false, v, error)) return false;
      for (size_t i = 0; i < v.size(); ++i)  // a primitive with non-finite positions is not coded
        if (std::isfinite(v[i])) lo[i % 3] = std::min(lo[i % 3], v[i]), hi[i % 3] = std::max(hi[i % 3], v[i]);
    }
  bool empty = false;
  for (int a = 0; a < 3; ++a) empty = empty || !(lo[size_t(a)] <= hi[size_t(a)]);
  if (empty) lo.assign(3, 0.0), hi.assign(3, 0.0);
  gencode::Quantization g = gencode::grid_of_box(lo.data(), hi.data(), 3, position_bits, binary32);
  grid.step = g.step;
  grid.origin = std::move(g.origin);
  return true;
}

// One primitive as the codec takes it. `attributes[k]` points into `values[k]`.
struct PrimitiveData {
  int position_accessor = -1;
  std::vector<double> positions;
  bool integer_positions = false;  // --keep-quantization: the stored integers, on a grid of step 1
  uint32_t cell_size = 0;
  std::vector<uint32_t> cells;
  std::vector<std::vector<double>> values;
  std::vector<CodedAttribute> coded;  // ids from 1 (0 names the positions, the geometry section)
  gencode::MeshInput input;
};

enum class Read { ok, skip, fail };

// Several WEIGHTS_n sets (more than 4 influences): glTF wants each vertex's weights summed over
// all its sets to be 1, while the codec's Weights kind makes each attribute sum to 1 on its own
// (WEIGHTS_0 and WEIGHTS_1 would each come back summing to 1: twice the skinning). The sets are
// put on one lattice together instead: each vertex's weights, over all sets, become whole
// shares of M = 255 (weight bits <= 8, UNSIGNED_BYTE) or 65535 (UNSIGNED_SHORT) summing to
// exactly M by largest remainder (ties to the earlier set and component), and each set is coded
// as that normalised type on the type's own lattice, losslessly. The accessors become that type
// (glTF allows both for WEIGHTS_n), so the decoded sums are exact, as with one set. False, with
// `why`, for a negative weight.
bool joint_weight_sets(PrimitiveData& d, size_t n, uint32_t weight_bits, std::string& why) {
  std::vector<size_t> sets;
  for (size_t k = 0; k < d.coded.size(); ++k)
    if (d.coded[k].target < 0 && starts_with(d.coded[k].semantic, "WEIGHTS_")) sets.push_back(k);
  if (sets.size() < 2) return true;
  bool wide = weight_bits > 8;
  for (size_t k : sets) wide = wide || d.input.attributes[k].type == gencode::ComponentType::UInt16;
  const double total = wide ? 65535.0 : 255.0;
  std::vector<double*> row;
  std::vector<double> frac;
  for (size_t i = 0; i < n; ++i) {
    row.clear();
    double sum = 0;
    for (size_t k : sets) {
      const size_t m = d.input.attributes[k].components;
      for (size_t c = 0; c < m; ++c) {
        double& w = d.values[k][i * m + c];
        if (w < 0) return why = d.coded[k].semantic + " of vertex " + std::to_string(i) + " is negative", false;
        row.push_back(&w), sum += w;
      }
    }
    if (!(sum > 0)) continue;  // all zero: stays all zero
    frac.assign(row.size(), 0.0);
    double left = total;
    for (size_t j = 0; j < row.size(); ++j) {
      const double x = *row[j] / sum * total, q = std::floor(x);
      frac[j] = *row[j] > 0 ? x - q : -1.0;  // a zero weight gets no remainder
      *row[j] = q, left -= q;
    }
    for (; left > 0; --left) {
      const size_t best = size_t(std::max_element(frac.begin(), frac.end()) - frac.begin());
      if (frac[best] < 0) {  // rounding left more than one share per weight: the rest to the largest
        **std::max_element(row.begin(), row.end(), [](double* a, double* b) { return *a < *b; }) += left;
        break;
      }
      *row[best] += 1, frac[best] = -1.0;
    }
    for (double* w : row) *w /= total;
  }
  for (size_t k : sets) {
    gencode::AttributeInput& in = d.input.attributes[k];
    in.kind = gencode::AttributeKind::Generic;
    in.type = wide ? gencode::ComponentType::UInt16 : gencode::ComponentType::UInt8;
    in.normalized = true;
    in.bits = wide ? 16 : 8;  // the type's own bits: its exact lattice
    d.coded[k].component_type = wide ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  }
  return true;
}

// The primitive's accessors: Read::skip with `why` when it cannot be coded, Read::fail with
// `error` when the file is broken.
Read read_primitive(const Model& model, const Primitive& p, const CompressOptions& options, PrimitiveData& d,
                    std::string& mode, std::string& why, std::string& error) {
  auto pos_it = p.attributes.find("POSITION");
  if (pos_it == p.attributes.end()) return why = "no POSITION", Read::skip;
  const Accessor& pos_acc = model.accessors[size_t(pos_it->second)];
  // Float, or quantised as KHR_mesh_quantization allows (8 or 16 bits, normalised or not, with
  // the node's transform giving the scale): read as the values they stand for.
  const int ct = pos_acc.componentType;
  if (pos_acc.type != TINYGLTF_TYPE_VEC3 ||
      (ct != TINYGLTF_COMPONENT_TYPE_FLOAT && ct != TINYGLTF_COMPONENT_TYPE_BYTE &&
       ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_SHORT &&
       ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT))
    return why = "POSITION is not a VEC3 of float, byte or short", Read::skip;
  d.position_accessor = pos_it->second;
  const size_t n = pos_acc.count;
  if (too_many_vertices(pos_acc))
    return why = "more than 2^27 vertices (decoders refuse such a stream by default)", Read::skip;
  d.integer_positions = options.keep_quantization && ct != TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (!read_accessor(model, pos_it->second, d.integer_positions, d.positions, error)) return Read::fail;
  if (!primitive_cells(model, p, n, d.cell_size, d.cells, mode, why)) return Read::skip;
  // A stream without cells reads as points (its cell size is not recorded), which a decoder
  // must refuse for a LINES or TRIANGLES primitive: one that draws nothing (no indices, a strip
  // of fewer than 3 vertices or only degenerate triangles) stays as it is.
  if (d.cell_size && d.cells.empty()) return why = "no " + mode + " to code (it draws nothing)", Read::skip;

  bool ok = true;
  auto add = [&](const std::string& semantic, int target, int accessor) {
    const Accessor& a = model.accessors[size_t(accessor)];
    if (a.count != n) {
      why = semantic + " has " + std::to_string(a.count) + " values for " + std::to_string(n) + " vertices";
      return ok = false;
    }
    const AttributePlan plan = plan_attribute(semantic, a, target >= 0, options);
    d.values.emplace_back();
    if (!read_accessor(model, accessor, plan.as_stored, d.values.back(), error)) return ok = false;
    gencode::AttributeInput in;
    in.id = uint32_t(d.coded.size() + 1);
    in.kind = plan.kind;
    in.components = uint32_t(component_count(a.type));
    if (!to_codec_type(a.componentType, in.type)) return ok = false;
    in.normalized = a.normalized;
    in.bits = plan.bits;
    d.input.attributes.push_back(in);
    d.coded.push_back({semantic, target, accessor, in.id});
    return true;
  };
  for (const auto& kv : p.attributes)
    if (kv.first != "POSITION" && !add(kv.first, -1, kv.second)) break;
  for (size_t t = 0; ok && t < p.targets.size(); ++t)
    for (const auto& kv : p.targets[t])
      if (!add(kv.first, int(t), kv.second)) break;
  if (!ok) return error.empty() ? Read::skip : Read::fail;
  // NaN and infinities (invalid glTF, ACCESSOR_INVALID_FLOAT) cannot be quantised: such a
  // primitive stays as it is, with its accessor and vertex named, and the others are coded.
  auto not_finite = [&](const std::vector<double>& v, size_t comps, const std::string& what) {
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        return why =
                   what + " of vertex " + std::to_string(i / comps) + " is " + (std::isnan(v[i]) ? "NaN" : "infinite"),
               true;
    return false;
  };
  if (not_finite(d.positions, 3, "POSITION")) return Read::skip;
  for (size_t k = 0; k < d.values.size(); ++k)
    if (not_finite(d.values[k], d.input.attributes[k].components,
                   d.coded[k].target < 0
                       ? d.coded[k].semantic
                       : "morph target " + std::to_string(d.coded[k].target) + " " + d.coded[k].semantic))
      return Read::skip;
  if (!joint_weight_sets(d, n, options.weight_bits, why)) return Read::skip;

  for (size_t k = 0; k < d.values.size(); ++k) d.input.attributes[k].values = d.values[k].data();
  d.input.coords = d.positions.data();
  d.input.vertex_count = n;
  d.input.dimension = 3;
  d.input.cell_size = d.cell_size;
  d.input.cells = d.cells.data();
  d.input.cell_count = d.cell_size ? d.cells.size() / d.cell_size : 0;
  return Read::ok;
}

gencode::Status encode_primitive(const PrimitiveData& d, const CompressOptions& options, const SceneGrid& grid,
                                 gencode::EncodeResult& result) {
  gencode::EncodeOptions eo = options.encode;
  if (d.integer_positions) {
    // The input's own grid: step 1 from the smallest stored integer, as many bits as its
    // extent needs (at most the type's 16): lossless.
    eo.grid_origin.assign(3, 0.0);
    double extent = 0;
    for (int a = 0; a < 3; ++a) {
      double lo = 0, hi = 0;
      for (size_t i = size_t(a); i < d.positions.size(); i += 3)
        lo = i == size_t(a) ? d.positions[i] : std::min(lo, d.positions[i]),
        hi = i == size_t(a) ? d.positions[i] : std::max(hi, d.positions[i]);
      eo.grid_origin[size_t(a)] = lo;
      extent = std::max(extent, hi - lo);
    }
    eo.grid_step = 1.0;
    eo.bits = 1;
    while (double((uint64_t(1) << eo.bits) - 1) < extent) ++eo.bits;
  } else if (!options.per_primitive_grid) {
    eo.grid_origin = grid.origin, eo.grid_step = grid.step;
  }
  // The codec's independent parts (both methods' first passes, the attribute sections, their
  // prediction trials) go to the pool too, so that one large primitive keeps every thread busy.
  if (TaskPool* pool = options.pool)
    eo.parallel_for = [pool](size_t count, const std::function<void(size_t)>& part) { pool->run(count, part); };
  return gencode::encode(d.input, eo, result);
}

// Sizes before and after, per section; from the input's accessors, so before rewiring.
void report_primitive(const Model& model, const Primitive& p, const PrimitiveData& d,
                      const gencode::EncodeResult& result, PrimitiveReport& r) {
  r.vertices = d.input.vertex_count;
  r.cells = d.input.cell_count;
  r.raw_bytes = accessor_raw_bytes(model, d.position_accessor) + accessor_raw_bytes(model, p.indices);
  for (const CodedAttribute& c : d.coded) r.raw_bytes += accessor_raw_bytes(model, c.accessor);
  r.stream_bytes = result.stream.size();
  r.method = result.method == gencode::Method::Mixed ? "mixed" : "classic";
  if (result.method == gencode::Method::Mixed) {
    r.sections.push_back({"mixed", result.geometry_bytes});
  } else {
    r.sections.push_back({"geometry", result.geometry_bytes});
    if (d.cell_size) r.sections.push_back({"connectivity", result.connectivity_bytes});
  }
  for (size_t k = 0; k < d.coded.size(); ++k)
    r.sections.push_back(
        {(d.coded[k].target >= 0 ? "target" + std::to_string(d.coded[k].target) + "." : std::string()) +
             d.coded[k].semantic,
         k < result.attribute_bytes.size() ? result.attribute_bytes[k] : 0});
}

// The accessors a coded primitive's decoder fills.
struct Rewired {
  int position_accessor = -1, indices_accessor = -1;
};

// Points the primitive at the accessors the decoder fills (claimed: copies where the data is
// still needed elsewhere), describes the indices the stream decodes to, and strips their data.
// coded_vertices: the stream's vertex count (the input's, or fewer with --weld).
Rewired rewire_accessors(Model& model, std::vector<int>& uses, Primitive& p, PrimitiveData& d, size_t coded_vertices) {
  Rewired w;
  w.position_accessor = claim_accessor(model, uses, d.position_accessor);
  p.attributes["POSITION"] = w.position_accessor;
  // The stream's positions decode as float32, in the accessor's own (possibly quantised) space;
  // integer ones kept on their grid are written back with their own type.
  if (!d.integer_positions) {
    model.accessors[size_t(w.position_accessor)].componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    model.accessors[size_t(w.position_accessor)].normalized = false;
  }
  for (CodedAttribute& c : d.coded) {
    c.accessor = claim_accessor(model, uses, c.accessor);
    if (c.component_type >= 0) {
      model.accessors[size_t(c.accessor)].componentType = c.component_type;
      model.accessors[size_t(c.accessor)].normalized = true;
    }
    if (c.target < 0) p.attributes[c.semantic] = c.accessor;
    else p.targets[size_t(c.target)][c.semantic] = c.accessor;
  }
  const size_t n = coded_vertices;
  model.accessors[size_t(w.position_accessor)].count = n;
  for (const CodedAttribute& c : d.coded) model.accessors[size_t(c.accessor)].count = n;
  if (d.cell_size) {
    if (p.indices >= 0) {
      w.indices_accessor = claim_accessor(model, uses, p.indices);
    } else {
      model.accessors.emplace_back();
      uses.push_back(1);
      w.indices_accessor = int(model.accessors.size() - 1);
    }
    Accessor& ia = model.accessors[size_t(w.indices_accessor)];
    ia.type = TINYGLTF_TYPE_SCALAR;
    ia.normalized = false;
    if (ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT &&
        ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE)
      ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    if (n > 65535) ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    else if (n > 255 && ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE)
      ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    ia.count = d.cells.size();
    ia.minValues.clear(), ia.maxValues.clear();
    p.indices = w.indices_accessor;
    p.mode = d.cell_size == 2 ? TINYGLTF_MODE_LINE : TINYGLTF_MODE_TRIANGLES;
  }
  strip_accessor_data(model.accessors[size_t(w.position_accessor)]);
  for (const CodedAttribute& c : d.coded) strip_accessor_data(model.accessors[size_t(c.accessor)]);
  if (w.indices_accessor >= 0) strip_accessor_data(model.accessors[size_t(w.indices_accessor)]);
  return w;
}

// What the stream decodes to, per accessor (the fallback copy is made of it).
struct Decoded {
  std::vector<std::vector<uint8_t>> outputs;  // per coded attribute
  std::vector<uint8_t> index_bytes;
  std::vector<double> positions;
};

// Decodes what was written: the bounds come from the decoded data (set_decoded_bounds), and a
// stream that does not decode to its accessors is caught here rather than by a user. Reads the
// model only, so the primitives of an asset are checked in parallel.
bool self_check(const Model& model, const std::vector<uint8_t>& stream, const PrimitiveData& d, const Rewired& w,
                Decoded& out, std::string& error) {
  return decode_primitive(model, stream.data(), stream.size(), d.coded, w.position_accessor, w.indices_accessor,
                          out.outputs, out.index_bytes, out.positions, error);
}

void set_decoded_bounds(Model& model, const PrimitiveData& d, const Rewired& w, const Decoded& out) {
  set_bounds(model.accessors[size_t(w.position_accessor)], out.positions, 3);
  for (size_t k = 0; k < d.coded.size(); ++k) {
    Accessor& a = model.accessors[size_t(d.coded[k].accessor)];
    if (a.minValues.empty() && a.maxValues.empty() && d.coded[k].target < 0) continue;
    // Bounds of the decoded values, in the accessor's stored units.
    std::vector<double> v;
    const int comps = component_count(a.type), bytes = component_bytes(a.componentType);
    for (size_t off = 0; off + size_t(bytes) <= out.outputs[k].size(); off += size_t(bytes))
      v.push_back(read_component(out.outputs[k].data() + off, a.componentType));
    set_bounds(a, v, comps);
  }
}

// The primitive's EXT_gencode_compression object; its bufferView is a placeholder (-1 - the
// stream's number) until place_streams knows the view.
void extension_json(Primitive& p, const std::vector<CodedAttribute>& coded, size_t stream_number) {
  Value::Object attr_ids, ext;
  Value::Array targets(p.targets.size(), Value(Value::Object{}));
  std::vector<Value::Object> target_ids(p.targets.size());
  attr_ids["POSITION"] = Value(0);
  for (const CodedAttribute& c : coded) {
    if (c.target < 0) attr_ids[c.semantic] = Value(int(c.id));
    else target_ids[size_t(c.target)][c.semantic] = Value(int(c.id));
  }
  ext["bufferView"] = Value(int(-1 - int(stream_number)));
  ext["attributes"] = Value(attr_ids);
  if (!p.targets.empty()) {
    for (size_t t = 0; t < p.targets.size(); ++t) targets[t] = Value(target_ids[t]);
    ext["targets"] = Value(targets);
  }
  p.extensions[kExtensionName] = Value(ext);
}

// The uncompressed copy (--fallback): the decoded data of every coded accessor.
struct FallbackCopy {
  struct Slot {
    int accessor = -1;
    size_t data = 0;    // index into data
    size_t stride = 0;  // a byteStride for padded vertex data, else 0
  };
  std::vector<std::vector<uint8_t>> data;
  std::vector<Slot> slots;
};

void keep_fallback_copy(const Model& model, const PrimitiveData& d, const Rewired& w, Decoded& decoded,
                        FallbackCopy& fallback) {
  std::vector<uint8_t> pos_bytes;
  append_typed(pos_bytes, decoded.positions, model.accessors[size_t(w.position_accessor)].componentType);
  const size_t pos_stride = align_vertex_elements(model, w.position_accessor, pos_bytes);
  fallback.slots.push_back({w.position_accessor, fallback.data.size(), pos_stride});
  fallback.data.push_back(std::move(pos_bytes));
  for (size_t k = 0; k < d.coded.size(); ++k) {
    const size_t stride = align_vertex_elements(model, d.coded[k].accessor, decoded.outputs[k]);
    fallback.slots.push_back({d.coded[k].accessor, fallback.data.size(), stride});
    fallback.data.push_back(std::move(decoded.outputs[k]));
  }
  if (w.indices_accessor >= 0) {
    fallback.slots.push_back({w.indices_accessor, fallback.data.size(), 0});
    fallback.data.push_back(std::move(decoded.index_bytes));
  }
}

// Rebuilds the buffers (the kept views, then the images that were data URIs, then the streams)
// and gives each coded primitive's extension its stream's buffer view.
bool place_streams(Model& model, std::vector<std::vector<uint8_t>> streams,
                   const std::vector<std::pair<size_t, size_t>>& coded_primitives, bool fallback, std::string& error) {
  std::vector<std::vector<uint8_t>> extra;
  std::vector<int> image_of_extra;
  images_into_buffer(model, extra, image_of_extra);
  const size_t first_stream = extra.size();
  for (std::vector<uint8_t>& s : streams) extra.push_back(std::move(s));
  // Placeholders (negative) are not buffer views yet: keep them out of the rebuild's marking.
  std::vector<int> views;
  if (!rebuild_buffers(model, std::move(extra), views, error)) return false;
  for (size_t k = 0; k < image_of_extra.size(); ++k) {
    tinygltf::Image& im = model.images[size_t(image_of_extra[k])];
    im.bufferView = views[k];
    im.image.clear();
  }
  for (size_t k = 0; k < coded_primitives.size(); ++k) {
    Primitive& p = model.meshes[coded_primitives[k].first].primitives[coded_primitives[k].second];
    Value::Object o = p.extensions[kExtensionName].Get<Value::Object>();
    o["bufferView"] = Value(views[first_stream + k]);
    p.extensions[kExtensionName] = Value(o);
  }
  if (!coded_primitives.empty()) {
    add_extension_name(model.extensionsUsed, kExtensionName);
    if (!fallback) add_extension_name(model.extensionsRequired, kExtensionName);
  }
  return true;
}

// The uncompressed copy goes in a second buffer, so a loader with the extension never fetches it.
void add_fallback_buffer(Model& model, const FallbackCopy& fallback) {
  tinygltf::Buffer fb;
  for (const auto& slot : fallback.slots) {
    while (fb.data.size() % 4) fb.data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = int(model.buffers.size());
    view.byteOffset = fb.data.size();
    view.byteLength = fallback.data[slot.data].size();
    view.byteStride = slot.stride;
    fb.data.insert(fb.data.end(), fallback.data[slot.data].begin(), fallback.data[slot.data].end());
    model.bufferViews.push_back(view);
    model.accessors[size_t(slot.accessor)].bufferView = int(model.bufferViews.size() - 1);
  }
  fb.name = "EXT_gencode_compression fallback";
  model.buffers.push_back(std::move(fb));
}

}  // namespace

namespace {

// Per primitive in mesh order: the compression extension it came with and the bytes of its
// compressed data there (its buffer view), or empty and 0.
std::vector<std::pair<std::string, size_t>> input_compression(const Model& model) {
  std::vector<std::pair<std::string, size_t>> forms;
  for (const tinygltf::Mesh& m : model.meshes)
    for (const Primitive& p : m.primitives) {
      forms.emplace_back();
      for (const char* name : {"KHR_draco_mesh_compression", kExtensionName}) {
        auto it = p.extensions.find(name);
        if (it == p.extensions.end()) continue;
        forms.back().first = name;
        const Value& view = it->second.Get("bufferView");
        if (view.IsInt() && view.Get<int>() >= 0 && size_t(view.Get<int>()) < model.bufferViews.size())
          forms.back().second = model.bufferViews[size_t(view.Get<int>())].byteLength;
      }
    }
  return forms;
}

// One primitive's way through compress_model.
struct PrimitiveWork {
  size_t mesh = 0, primitive = 0;
  PrimitiveReport report;
  PrimitiveData data;
  Read read = Read::ok;
  std::string why, error;  // why it is skipped; what failed
  gencode::EncodeResult result;
  Rewired rewired;
  Decoded decoded;
};

// fn(i) for every i < n: on the pool when there is one, else in turn.
void for_each_index(TaskPool* pool, size_t n, const std::function<void(size_t)>& fn) {
  if (pool) pool->run(n, fn);
  else
    for (size_t i = 0; i < n; ++i) fn(i);
}

}  // namespace

// The steps that read the model only (reading the accessors and encoding; decoding the streams
// again) run for every primitive at once, on the pool; those that change it (rewiring the
// accessors, the bounds, the extension, the buffers) in primitive order, so that the asset is
// the same byte for byte whatever the number of threads.
bool compress_model(Model& model, const CompressOptions& options, Report& report, std::string& error,
                    const Progress& progress) {
  if (!check_references(model, error)) return false;
  const std::vector<std::pair<std::string, size_t>> came_as = input_compression(model);
  if (std::any_of(came_as.begin(), came_as.end(), [](const auto& c) { return c.first == kExtensionName; })) {
    // Already EXT_gencode_compression: decoded first, then coded at these settings.
    Report decoded;
    if (!decompress_model(model, decoded, error)) return error = "decoding the compressed input: " + error, false;
    report.warnings.push_back(std::string("the input was already ") + kExtensionName +
                              ": decoded, then coded again at the settings given");
  }
  drop_draco_extension(model);
  SceneGrid grid;
  if (!scene_grid(model, options.encode.bits, options.keep_quantization, options.encode.binary32_grids, grid, error))
    return false;

  std::vector<PrimitiveWork> work;
  work.reserve(grid.primitives);
  for (size_t mi = 0; mi < model.meshes.size(); ++mi)
    for (size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
      work.emplace_back();
      work.back().mesh = mi, work.back().primitive = pi;
    }
  auto where = [](const PrimitiveWork& w) {
    return "mesh " + std::to_string(w.mesh) + " primitive " + std::to_string(w.primitive);
  };
  std::mutex progress_mutex;
  size_t encoded = 0;
  if (progress) progress(0, work.size());
  for_each_index(options.pool, work.size(), [&](size_t i) {
    PrimitiveWork& w = work[i];
    const Primitive& p = model.meshes[w.mesh].primitives[w.primitive];
    w.report.mesh = int(w.mesh), w.report.primitive = int(w.primitive), w.report.mode = mode_name(p.mode);
    w.read = read_primitive(model, p, options, w.data, w.report.mode, w.why, w.error);
    if (w.read == Read::ok) {
      const gencode::Status st = encode_primitive(w.data, options, grid, w.result);
      if (!st) w.read = Read::fail, w.error = st.message;
    }
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(++encoded, work.size());
    }
  });
  std::vector<int> uses = accessor_uses(model);
  for (PrimitiveWork& w : work) {
    if (w.read == Read::fail) return error = w.error.empty() ? where(w) : where(w) + ": " + w.error, false;
    if (w.read == Read::skip) continue;
    Primitive& p = model.meshes[w.mesh].primitives[w.primitive];
    report_primitive(model, p, w.data, w.result, w.report);
    w.rewired = rewire_accessors(model, uses, p, w.data, w.result.order.size());
  }
  for_each_index(options.pool, work.size(), [&](size_t i) {
    PrimitiveWork& w = work[i];
    if (w.read == Read::ok && !self_check(model, w.result.stream, w.data, w.rewired, w.decoded, w.error))
      w.read = Read::fail;
  });
  std::vector<std::vector<uint8_t>> streams;
  std::vector<std::pair<size_t, size_t>> coded_primitives;
  FallbackCopy fallback;
  for (size_t i = 0; i < work.size(); ++i) {
    PrimitiveWork& w = work[i];
    if (w.read == Read::fail) return error = where(w) + ": self-check: " + w.error, false;
    w.report.input_compression = came_as[i].first, w.report.input_compressed_bytes = came_as[i].second;
    if (w.read == Read::skip) {
      w.report.skipped = w.why;
      // What was read before the reason was found (nothing when POSITION is missing).
      w.report.vertices = w.data.positions.size() / 3;
      w.report.cells = w.data.cell_size ? w.data.cells.size() / w.data.cell_size : 0;
      report.warnings.push_back(where(w) + " left uncompressed: " + w.why);
      report.primitives.push_back(w.report);
      continue;
    }
    Primitive& p = model.meshes[w.mesh].primitives[w.primitive];
    set_decoded_bounds(model, w.data, w.rewired, w.decoded);
    extension_json(p, w.data.coded, streams.size());
    streams.push_back(std::move(w.result.stream));
    coded_primitives.emplace_back(w.mesh, w.primitive);
    if (options.fallback) keep_fallback_copy(model, w.data, w.rewired, w.decoded, fallback);
    report.primitives.push_back(w.report);
    w = PrimitiveWork{};  // its arrays are not needed any more
  }
  if (!place_streams(model, std::move(streams), coded_primitives, options.fallback, error)) return false;
  if (options.fallback && !fallback.data.empty()) add_fallback_buffer(model, fallback);
  for (const std::vector<uint8_t>& f : fallback.data) report.fallback_bytes += f.size();
  return true;
}

namespace {
bool primitive_extension(const Primitive& p, int& view, std::vector<CodedAttribute>& coded, std::string& error) {
  auto it = p.extensions.find(kExtensionName);
  if (it == p.extensions.end()) return false;
  const Value& ext = it->second;
  coded.clear();
  if (!ext.Get("bufferView").IsInt()) return error = std::string(kExtensionName) + " has no integer bufferView", false;
  view = ext.Get("bufferView").Get<int>();
  const Value& attrs = ext.Get("attributes");
  if (!attrs.IsObject()) return error = std::string(kExtensionName) + " has no attributes object", false;
  if (!attrs.Has("POSITION"))
    return error = std::string(kExtensionName) + ": attributes must name POSITION (id 0)", false;
  for (const auto& kv : p.attributes)
    if (!attrs.Has(kv.first))
      return error = "the primitive's " + kv.first + " is not in " + kExtensionName + " (every attribute is coded)",
             false;
  for (const std::string& key : attrs.Keys()) {
    if (!attrs.Get(key).IsInt()) return error = "attribute id of " + key + " is not an integer", false;
    const int id = attrs.Get(key).Get<int>();
    if (key == "POSITION") {
      if (id != 0) return error = "POSITION must have id 0", false;
      continue;
    }
    auto a = p.attributes.find(key);
    if (a == p.attributes.end())
      return error = "the extension names " + key + ", the primitive has no such attribute", false;
    coded.push_back({key, -1, a->second, uint32_t(id)});
  }
  const Value& targets = ext.Get("targets");
  if (targets.IsArray()) {
    if (targets.ArrayLen() != p.targets.size())
      return error = "the extension's targets do not match the primitive's", false;
    for (size_t t = 0; t < targets.ArrayLen(); ++t)
      for (const std::string& key : targets.Get(int(t)).Keys()) {
        auto a = p.targets[t].find(key);
        if (a == p.targets[t].end() || !targets.Get(int(t)).Get(key).IsInt())
          return error = "morph target " + std::to_string(t) + ": bad entry " + key, false;
        coded.push_back({key, int(t), a->second, uint32_t(targets.Get(int(t)).Get(key).Get<int>())});
      }
  }
  return true;
}
}  // namespace

bool decompress_model(Model& model, Report& report, std::string& error) {
  if (!check_references(model, error)) return false;
  std::vector<std::vector<uint8_t>> extra;
  std::vector<int> accessor_of_extra;
  std::vector<size_t> stride_of_extra;  // a byteStride for padded vertex data, else 0
  for (size_t mi = 0; mi < model.meshes.size(); ++mi)
    for (size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
      Primitive& p = model.meshes[mi].primitives[pi];
      int view = -1;
      std::vector<CodedAttribute> coded;
      error.clear();
      if (!primitive_extension(p, view, coded, error)) {
        if (!error.empty()) return false;
        continue;
      }
      const std::string where = "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi) + ": ";
      auto pos = p.attributes.find("POSITION");
      if (pos == p.attributes.end()) return error = where + "no POSITION accessor", false;
      const uint8_t* bytes;
      size_t stride;
      if (view < 0 || size_t(view) >= model.bufferViews.size()) return error = where + "bad bufferView", false;
      if (!view_bytes(model, view, 0, model.bufferViews[size_t(view)].byteLength, bytes, stride, error))
        return error = where + error, false;
      {
        gencode::StreamInfo info;
        gencode::Status st = gencode::read_stream_info(bytes, model.bufferViews[size_t(view)].byteLength, info);
        if (!st) return error = where + st.message, false;
        const uint32_t want = p.mode == TINYGLTF_MODE_POINTS      ? 0
                              : p.mode == TINYGLTF_MODE_LINE      ? 2
                              : p.mode == TINYGLTF_MODE_TRIANGLES ? 3
                                                                  : 99;
        if (info.cell_size != want)
          return error = where + "mode " + std::to_string(p.mode) + " does not match the stream's cells of " +
                         std::to_string(info.cell_size) + " vertices (POINTS 0, LINES 2, TRIANGLES 3)",
                 false;
        if ((want == 0) != (p.indices < 0))
          return error = where +
                         (want == 0 ? "POINTS must have no indices" : "LINES and TRIANGLES need an indices accessor"),
                 false;
        for (const gencode::AttributeInfo& a : info.attributes) {
          size_t named = 0;
          for (const CodedAttribute& c : coded) named += c.id == a.id;
          if (named > 1) return error = where + "attribute id " + std::to_string(a.id) + " is named twice", false;
        }
      }
      std::vector<std::vector<uint8_t>> outputs;
      std::vector<uint8_t> index_bytes;
      std::vector<double> positions;
      if (!decode_primitive(model, bytes, model.bufferViews[size_t(view)].byteLength, coded, pos->second, p.indices,
                            outputs, index_bytes, positions, error))
        return error = where + error, false;
      std::vector<uint8_t> pos_bytes;
      append_typed(pos_bytes, positions, model.accessors[size_t(pos->second)].componentType);
      const size_t first_output = extra.size();
      stride_of_extra.resize(extra.size() + 1, 0);
      stride_of_extra[extra.size()] = align_vertex_elements(model, pos->second, pos_bytes);
      extra.push_back(std::move(pos_bytes));
      accessor_of_extra.push_back(pos->second);
      for (size_t k = 0; k < coded.size(); ++k) {
        stride_of_extra.resize(extra.size() + 1, 0);
        stride_of_extra[extra.size()] = align_vertex_elements(model, coded[k].accessor, outputs[k]);
        extra.push_back(std::move(outputs[k]));
        accessor_of_extra.push_back(coded[k].accessor);
      }
      if (p.indices >= 0) {
        extra.push_back(std::move(index_bytes));
        accessor_of_extra.push_back(p.indices);
      }
      PrimitiveReport r;
      r.mesh = int(mi), r.primitive = int(pi), r.mode = mode_name(p.mode);
      r.vertices = model.accessors[size_t(pos->second)].count;
      r.stream_bytes = model.bufferViews[size_t(view)].byteLength;
      const size_t corners = p.indices >= 0 ? model.accessors[size_t(p.indices)].count : 0;
      r.cells = p.mode == TINYGLTF_MODE_LINE ? corners / 2 : corners / 3;
      for (size_t k = first_output; k < extra.size(); ++k) r.raw_bytes += extra[k].size();
      report.primitives.push_back(r);
      p.extensions.erase(kExtensionName);
    }
  // A fallback copy, when there is one, is replaced by the freshly decoded data.
  for (int a : accessor_of_extra) strip_accessor_data(model.accessors[size_t(a)]);
  std::vector<int> image_of_extra;
  const size_t first_image = extra.size();
  images_into_buffer(model, extra, image_of_extra);
  std::vector<int> views;
  if (!rebuild_buffers(model, std::move(extra), views, error)) return false;
  for (size_t k = 0; k < accessor_of_extra.size(); ++k) {
    model.accessors[size_t(accessor_of_extra[k])].bufferView = views[k];
    if (k < stride_of_extra.size() && stride_of_extra[k])
      model.bufferViews[size_t(views[k])].byteStride = stride_of_extra[k];
  }
  for (size_t k = 0; k < image_of_extra.size(); ++k) {
    model.images[size_t(image_of_extra[k])].bufferView = views[first_image + k];
    model.images[size_t(image_of_extra[k])].image.clear();
  }
  remove_extension_name(model.extensionsUsed, kExtensionName);
  remove_extension_name(model.extensionsRequired, kExtensionName);
  return true;
}

bool inspect_model(const Model& model, Report& report, std::string& error) {
  if (!check_references(model, error)) return false;
  for (size_t mi = 0; mi < model.meshes.size(); ++mi)
    for (size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
      const Primitive& p = model.meshes[mi].primitives[pi];
      PrimitiveReport r;
      r.mesh = int(mi), r.primitive = int(pi), r.mode = mode_name(p.mode);
      int view = -1;
      std::vector<CodedAttribute> coded;
      error.clear();
      if (!primitive_extension(p, view, coded, error)) {
        if (!error.empty()) return false;
        r.skipped = "not compressed";
        auto pos = p.attributes.find("POSITION");
        if (pos != p.attributes.end()) r.vertices = model.accessors[size_t(pos->second)].count;
        report.primitives.push_back(r);
        continue;
      }
      const uint8_t* bytes;
      size_t stride;
      if (view < 0 || size_t(view) >= model.bufferViews.size()) return error = "bad bufferView", false;
      const size_t size = model.bufferViews[size_t(view)].byteLength;
      if (!view_bytes(model, view, 0, size, bytes, stride, error)) return false;
      gencode::StreamInfo info;
      gencode::Status st = gencode::read_stream_info(bytes, size, info);
      if (!st) return error = st.message, false;
      r.vertices = info.vertex_count;
      r.cells = info.cell_count;
      r.stream_bytes = size;
      r.method = info.method == gencode::Method::Mixed ? "mixed" : "classic";
      for (const auto& kv : p.attributes) r.raw_bytes += accessor_raw_bytes(model, kv.second);
      r.raw_bytes += accessor_raw_bytes(model, p.indices);
      for (const auto& t : p.targets)
        for (const auto& kv : t) r.raw_bytes += accessor_raw_bytes(model, kv.second);
      for (const gencode::SectionInfo& s : info.sections) {
        std::string name = s.type == uint32_t(gencode::SectionType::Geometry)       ? "geometry"
                           : s.type == uint32_t(gencode::SectionType::Connectivity) ? "connectivity"
                           : s.type == uint32_t(gencode::SectionType::Mixed)        ? "mixed"
                           : s.type == uint32_t(gencode::SectionType::Checksum)     ? "checksum"
                                                                                : "section " + std::to_string(s.type);
        for (const gencode::AttributeInfo& a : info.attributes)
          if (&info.sections[a.section] == &s)
            for (const CodedAttribute& c : coded)
              if (c.id == a.id)
                name = (c.target >= 0 ? "target" + std::to_string(c.target) + "." : std::string()) + c.semantic;
        r.sections.push_back({name, size_t(s.size)});
      }
      report.primitives.push_back(r);
    }
  return true;
}

namespace {
// Images are kept as the bytes they were (no decoding, no re-encoding).
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}
bool leave_image_files(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*) {
  return false;  // the image keeps its uri
}
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                                                 [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}
}  // namespace

namespace {
// tinygltf 2.7 refuses an indices accessor without a bufferView, which is exactly what a
// compressed primitive has (the glTF schema allows it). Such accessors are given a placeholder
// buffer view (appended last) in the JSON before parsing, and lose it again afterwards.
std::vector<int> patch_dataless_indices(nlohmann::json& doc, int& placeholder) {
  std::vector<int> patched;
  if (!doc.contains("accessors") || !doc["accessors"].is_array() || !doc.contains("meshes")) return patched;
  nlohmann::json& accessors = doc["accessors"];
  std::set<int> wanted;
  for (const auto& m : doc["meshes"])
    if (m.contains("primitives") && m["primitives"].is_array())
      for (const auto& p : m["primitives"])
        if (p.contains("indices") && p["indices"].is_number_integer() &&
            !(p.contains("extensions") && p["extensions"].contains("KHR_draco_mesh_compression"))) {
          const int i = p["indices"].get<int>();
          if (i >= 0 && size_t(i) < accessors.size() && accessors[size_t(i)].is_object() &&
              !accessors[size_t(i)].contains("bufferView"))
            wanted.insert(i);
        }
  if (wanted.empty()) return patched;
  if (!doc.contains("bufferViews") || !doc["bufferViews"].is_array()) doc["bufferViews"] = nlohmann::json::array();
  if (!doc.contains("buffers") || !doc["buffers"].is_array() || doc["buffers"].empty()) return patched;
  const int view = placeholder = int(doc["bufferViews"].size());
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteLength", 1}});
  for (int i : wanted) accessors[size_t(i)]["bufferView"] = view, patched.push_back(i);
  return patched;
}

// The whole file at once, into a vector sized from the file (an istreambuf_iterator grew it a
// byte at a time).
bool read_bytes(const std::string& path, std::vector<uint8_t>& bytes) {
  std::string error;
  return gencode::io::read_file(path, bytes, error);
}

uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
void put32(std::vector<uint8_t>& v, uint32_t x) {
  for (int i = 0; i < 4; ++i) v.push_back(uint8_t(x >> (8 * i)));
}
}  // namespace

bool load_model(const std::string& path, Model& model, std::string& error, std::vector<std::string>& warnings,
                std::vector<std::string>* decoded) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_bytes, nullptr);
  std::vector<uint8_t> bytes;
  if (!read_bytes(path, bytes)) return error = "cannot read " + path, false;
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  // The JSON, and for GLB the BIN chunk after it.
  std::string json_text;
  size_t bin_at = 0;
  if (binary) {
    if (bytes.size() < 20 || le32(bytes.data() + 16) != 0x4E4F534Au)
      return error = path + ": not a GLB file (no JSON chunk)", false;
    const uint32_t json_length = le32(bytes.data() + 12);
    if (json_length > bytes.size() - 20) return error = path + ": truncated GLB JSON chunk", false;
    json_text.assign(reinterpret_cast<const char*>(bytes.data() + 20), json_length);
    bin_at = 20 + size_t(json_length);
  } else {
    json_text.assign(bytes.begin(), bytes.end());
  }
  nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
  if (doc.is_discarded()) return error = path + ": the JSON does not parse", false;
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  // EXT_meshopt_compression views are decoded first: tinygltf refuses their fallback buffers.
  // A GLB's BIN chunk then grows by the decoded data and is written anew below.
  std::vector<uint8_t> bin;
  if (binary && bytes.size() >= bin_at + 8 && le32(bytes.data() + bin_at + 4) == 0x004E4942u) {
    const size_t length = std::min<size_t>(le32(bytes.data() + bin_at), bytes.size() - bin_at - 8);
    bin.assign(bytes.begin() + std::ptrdiff_t(bin_at + 8), bytes.begin() + std::ptrdiff_t(bin_at + 8 + length));
  }
  bool meshopt = false;
  if (!decode_meshopt_views(doc, bin, binary, base_dir, meshopt, error)) return error = path + ": " + error, false;
  if (meshopt && decoded) decoded->push_back("EXT_meshopt_compression");
  if (meshopt && binary) {
    while (bin.size() % 4) bin.push_back(0);
    bytes.resize(bin_at);
    put32(bytes, uint32_t(bin.size()));
    put32(bytes, 0x004E4942u);
    bytes.insert(bytes.end(), bin.begin(), bin.end());
  }
  int placeholder = -1;
  const std::vector<int> patched = patch_dataless_indices(doc, placeholder);
  std::string err, warn;
  bool ok;
  if (binary) {
    std::string text = doc.dump();
    while (text.size() % 4) text.push_back(' ');
    // An empty BIN chunk (draco_transcoder writes one for an asset without data) is dropped:
    // tinygltf 2.7 refuses it ("Chunk1 Must have 4 bytes or more bytes, but got 4").
    size_t tail = bin_at;
    if (bytes.size() >= bin_at + 8 && le32(bytes.data() + bin_at + 4) == 0x004E4942u &&
        le32(bytes.data() + bin_at) == 0)
      tail += 8;
    std::vector<uint8_t> glb;
    glb.insert(glb.end(), {'g', 'l', 'T', 'F'});
    put32(glb, 2);
    put32(glb, uint32_t(12 + 8 + text.size() + (bytes.size() - tail)));
    put32(glb, uint32_t(text.size()));
    put32(glb, 0x4E4F534Au);
    glb.insert(glb.end(), text.begin(), text.end());
    glb.insert(glb.end(), bytes.begin() + std::ptrdiff_t(tail), bytes.end());
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, glb.data(), unsigned(glb.size()), base_dir);
  } else {
    const std::string text = patched.empty() && !meshopt ? json_text : doc.dump();
    ok = loader.LoadASCIIFromString(&model, &err, &warn, text.c_str(), unsigned(text.size()), base_dir);
  }
  if (!warn.empty()) warnings.push_back(warn);
  if (!ok) return error = "cannot load " + path + (err.empty() ? "" : ": " + err), false;
  if (!patched.empty()) {
    for (int i : patched)
      if (model.accessors[size_t(i)].bufferView == placeholder) model.accessors[size_t(i)].bufferView = -1;
    // Views decoded from Draco come after it; otherwise it is the last one. An unreferenced
    // placeholder left in the middle is dropped when the buffers are rebuilt.
    if (size_t(placeholder) + 1 == model.bufferViews.size()) model.bufferViews.pop_back();
  }
  return true;
}

namespace {
// tinygltf writes the asset and its buffer files without checking the close; so it writes them
// into a temporary folder beside the target, each file is checked against what it must hold
// (a GLB's declared length, a .gltf that parses, each buffer's size), and only then are they
// renamed into place, the buffers first: a failure leaves the old files, and no temporary.
bool write_model_files(tinygltf::TinyGLTF& writer, Model& out, const std::string& path, bool binary,
                       std::string& error) {
  namespace fs = std::filesystem;
  const std::string folder = gencode::io::temporary_folder_beside(path, error);
  if (folder.empty()) return false;
  const std::string name = fs::path(path).filename().string();
  std::vector<std::string> files;  // written, in the order they are renamed
  for (const tinygltf::Buffer& b : out.buffers)
    if (!b.uri.empty() && b.uri.rfind("data:", 0) != 0) files.push_back(b.uri);
  files.push_back(name);
  auto check = [&]() -> bool {
    if (!writer.WriteGltfSceneToFile(&out, folder + "/" + name, false, false, !binary, binary))
      return error = path + ": cannot write", false;
    std::error_code ec;
    for (const tinygltf::Buffer& b : out.buffers) {
      if (b.uri.empty() || b.uri.rfind("data:", 0) == 0) continue;
      if (fs::file_size(folder + "/" + b.uri, ec) != b.data.size() || ec)
        return error = path + ": cannot write its buffer " + b.uri, false;
    }
    std::vector<uint8_t> bytes;
    if (!read_bytes(folder + "/" + name, bytes)) return error = path + ": cannot write", false;
    if (binary) {
      uint32_t length = 0;
      if (bytes.size() >= 12) std::memcpy(&length, bytes.data() + 8, 4);
      if (bytes.size() < 12 || length != bytes.size()) return error = path + ": cannot write (incomplete)", false;
    } else if (nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false).is_discarded()) {
      return error = path + ": cannot write (incomplete)", false;
    }
    const fs::path dir = fs::path(path).parent_path();
    for (const std::string& f : files) {
      fs::rename(folder + "/" + f, dir / f, ec);
      if (ec) return error = (dir / f).string() + ": cannot replace it: " + ec.message(), false;
    }
    return true;
  };
  const bool ok = check();
  std::error_code ec;
  fs::remove_all(folder, ec);
  return ok;
}

}  // namespace

bool save_model(const Model& model, const std::string& path, const std::string& input_path, std::string& error) {
  namespace fs = std::filesystem;
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(leave_image_files, nullptr);
  const bool binary = ends_with(path, ".glb");
  Model out = model;
  if (!binary && !out.buffers.empty()) {
    // Buffer files beside the .gltf, named after it.
    const std::string stem = fs::path(path).stem().string();
    for (size_t b = 0; b < out.buffers.size(); ++b)
      out.buffers[b].uri = stem + (b == 0 ? std::string() : "_" + std::to_string(b)) + ".bin";
  }
  if (binary)
    for (size_t b = 1; b < out.buffers.size(); ++b)
      out.buffers[b].uri = fs::path(path).stem().string() + "_" + std::to_string(b) + ".bin";
  // External images move with the asset when it is written elsewhere.
  std::error_code ec;
  const fs::path in_dir = fs::absolute(fs::path(input_path)).parent_path(),
                 out_dir = fs::absolute(fs::path(path)).parent_path();
  if (fs::weakly_canonical(in_dir, ec) != fs::weakly_canonical(out_dir, ec))
    for (const tinygltf::Image& im : out.images) {
      if (im.uri.empty() || im.uri.rfind("data:", 0) == 0) continue;
      const fs::path from = in_dir / im.uri, to = out_dir / im.uri;
      if (fs::exists(from, ec) && !fs::exists(to, ec)) {
        fs::create_directories(to.parent_path(), ec);
        fs::copy_file(from, to, ec);
      }
    }
  return write_model_files(writer, out, path, binary, error);
}

std::string larger_output_warning(const Report& report) {
  if (report.output_bytes <= report.input_bytes) return {};
  std::vector<std::string> why;
  for (const PrimitiveReport& p : report.primitives) {
    const std::string where = "mesh " + std::to_string(p.mesh) + " primitive " + std::to_string(p.primitive);
    if (!p.skipped.empty()) {
      why.push_back(where + " is left as it was (" + p.skipped + ")");
    } else if (!p.input_compression.empty() && p.stream_bytes > p.input_compressed_bytes) {
      why.push_back(where + " came " + p.input_compression + "-compressed in " +
                    std::to_string(p.input_compressed_bytes) + " bytes, its stream takes " +
                    std::to_string(p.stream_bytes));
    } else if (p.stream_bytes >= p.raw_bytes) {
      why.push_back(where + " is tiny (" + std::to_string(p.vertices) + " vertices): its stream (" +
                    std::to_string(p.stream_bytes) + " bytes) is no smaller than its data (" +
                    std::to_string(p.raw_bytes) + " bytes), the stream's fixed costs dominate");
    }
  }
  for (const std::string& e : report.decoded_on_load) {
    std::string largest;
    size_t most = 0;
    for (const PrimitiveReport& p : report.primitives)
      if (p.skipped.empty() && p.stream_bytes > most)
        most = p.stream_bytes, largest = "mesh " + std::to_string(p.mesh) + " primitive " + std::to_string(p.primitive);
    why.push_back("the input's buffers were " + e + "-compressed (decoded on loading, sizes per primitive unknown)" +
                  (largest.empty() ? std::string()
                                   : "; the largest stream is " + largest + "'s, " + std::to_string(most) + " bytes"));
  }
  if (report.fallback_bytes)
    why.push_back("--fallback keeps an uncompressed copy (" + std::to_string(report.fallback_bytes) + " bytes)");
  if (why.empty()) why.push_back("no primitive grew: the rest of the asset (its JSON, buffer alignment) did");
  std::string text = "the output (" + std::to_string(report.output_bytes) + " bytes) is larger than the input (" +
                     std::to_string(report.input_bytes) + " bytes): ";
  for (size_t k = 0; k < why.size(); ++k) text += (k ? "; " : "") + why[k];
  return text;
}

size_t asset_bytes(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  size_t total = size_t(fs::file_size(path, ec));
  if (ec) return 0;
  if (ends_with(path, ".gltf")) {
    // Its external buffers too, from the JSON alone (images are the same before and after, and
    // not counted): loading the whole asset again would decode every buffer a second time.
    std::vector<uint8_t> bytes;
    if (!read_bytes(path, bytes)) return total;
    const nlohmann::json doc = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
    if (doc.is_discarded() || !doc.contains("buffers") || !doc["buffers"].is_array()) return total;
    const fs::path dir = fs::path(path).parent_path();
    for (const auto& b : doc["buffers"])
      if (b.is_object() && b.contains("uri") && b["uri"].is_string()) {
        const std::string uri = b["uri"].get<std::string>();
        if (uri.rfind("data:", 0) == 0) continue;
        const auto size = fs::file_size(dir / uri, ec);
        if (!ec) total += size_t(size);
      }
  }
  return total;
}

}  // namespace gltf_transcoder
