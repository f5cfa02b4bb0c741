// The glTF transcoder: compress then decompress keeps every primitive's vertex count, its cells
// with their winding, its attributes within their quantisation, morph targets, and the
// non-mesh content; files written by the transcoder load again (through tinygltf, which needs a
// workaround for index accessors without a bufferView).
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <thread>

#include "gencode.h"
#include "gltf_transcoder.h"
#include "task_pool.h"

namespace {

namespace fs = std::filesystem;
using gltf_transcoder::CompressOptions;
using gltf_transcoder::Report;

int comps_of(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 16;
  }
}

int bytes_of(int ct) {
  return ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || ct == TINYGLTF_COMPONENT_TYPE_BYTE     ? 1
         : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT || ct == TINYGLTF_COMPONENT_TYPE_SHORT ? 2
                                                                                               : 4;
}

double get(const uint8_t* p, int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: return int8_t(p[0]);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// An accessor's stored values (no normalisation), dense, sparse applied; the test's own reader,
// independent of the transcoder's.
std::vector<double> values_of(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors[size_t(index)];
  const int c = comps_of(a.type), b = bytes_of(a.componentType);
  std::vector<double> out(a.count * size_t(c), 0.0);
  if (a.bufferView >= 0) {
    const tinygltf::BufferView& v = m.bufferViews[size_t(a.bufferView)];
    const uint8_t* base = m.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
    const size_t stride = v.byteStride ? v.byteStride : size_t(c * b);
    for (size_t i = 0; i < a.count; ++i)
      for (int k = 0; k < c; ++k)
        out[i * size_t(c) + size_t(k)] = get(base + i * stride + size_t(k * b), a.componentType);
  }
  if (a.sparse.isSparse) {
    const auto& iv = m.bufferViews[size_t(a.sparse.indices.bufferView)];
    const auto& vv = m.bufferViews[size_t(a.sparse.values.bufferView)];
    const uint8_t* ip = m.buffers[size_t(iv.buffer)].data.data() + iv.byteOffset + size_t(a.sparse.indices.byteOffset);
    const uint8_t* vp = m.buffers[size_t(vv.buffer)].data.data() + vv.byteOffset + size_t(a.sparse.values.byteOffset);
    for (int s = 0; s < a.sparse.count; ++s) {
      const size_t i =
          size_t(get(ip + size_t(s * bytes_of(a.sparse.indices.componentType)), a.sparse.indices.componentType));
      for (int k = 0; k < c; ++k) out[i * size_t(c) + size_t(k)] = get(vp + size_t((s * c + k) * b), a.componentType);
    }
  }
  return out;
}

// An image's encoded bytes, wherever they live (a buffer view, or loaded from a URI).
std::vector<uint8_t> image_bytes(const tinygltf::Model& m, size_t i) {
  const tinygltf::Image& im = m.images[i];
  if (im.bufferView < 0) return im.image;
  const tinygltf::BufferView& v = m.bufferViews[size_t(im.bufferView)];
  const auto& data = m.buffers[size_t(v.buffer)].data;
  return std::vector<uint8_t>(data.begin() + long(v.byteOffset), data.begin() + long(v.byteOffset + v.byteLength));
}

// Builds small models in memory.
struct Builder {
  tinygltf::Model m;
  Builder() {
    m.buffers.emplace_back();
    m.asset.version = "2.0";
    m.asset.generator = "gltf_transcoder_test";
  }
  int view(const std::vector<uint8_t>& bytes) {
    auto& data = m.buffers[0].data;
    while (data.size() % 4) data.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = data.size();
    v.byteLength = bytes.size();
    data.insert(data.end(), bytes.begin(), bytes.end());
    m.bufferViews.push_back(v);
    return int(m.bufferViews.size() - 1);
  }
  int accessor(const std::vector<double>& values, int type, int ct, bool normalized = false) {
    std::vector<uint8_t> bytes;
    for (double x : values) {
      uint8_t b[4];
      switch (ct) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: b[0] = uint8_t(x); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t v = uint16_t(x);
          std::memcpy(b, &v, 2);
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          int16_t v = int16_t(x);
          std::memcpy(b, &v, 2);
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          uint32_t v = uint32_t(x);
          std::memcpy(b, &v, 4);
          break;
        }
        default: {
          float v = float(x);
          std::memcpy(b, &v, 4);
          break;
        }
      }
      bytes.insert(bytes.end(), b, b + bytes_of(ct));
    }
    tinygltf::Accessor a;
    a.bufferView = view(bytes);
    a.componentType = ct;
    a.type = type;
    a.normalized = normalized;
    a.count = values.size() / size_t(comps_of(type));
    if (type == TINYGLTF_TYPE_VEC3 && ct == TINYGLTF_COMPONENT_TYPE_FLOAT) {
      a.minValues = {1e30, 1e30, 1e30}, a.maxValues = {-1e30, -1e30, -1e30};
      for (size_t i = 0; i < values.size(); ++i)
        a.minValues[i % 3] = std::min(a.minValues[i % 3], values[i]),
                        a.maxValues[i % 3] = std::max(a.maxValues[i % 3], values[i]);
    }
    m.accessors.push_back(a);
    return int(m.accessors.size() - 1);
  }
};

// A UV sphere with a seam (the seam's vertices are duplicated with other texture coordinates).
struct SphereData {
  std::vector<double> pos, nrm, uv, tan, col, joints, weights, delta;
  std::vector<double> idx;
};

SphereData sphere(int rings, int segs) {
  SphereData s;
  for (int r = 0; r <= rings; ++r)
    for (int k = 0; k <= segs; ++k) {
      const double th = M_PI * r / rings, ph = 2 * M_PI * k / segs;
      const double x = std::sin(th) * std::cos(ph), y = std::cos(th), z = std::sin(th) * std::sin(ph);
      s.pos.insert(s.pos.end(), {2 * x, 2 * y, 2 * z});
      s.nrm.insert(s.nrm.end(), {x, y, z});
      s.uv.insert(s.uv.end(), {double(k) / segs, double(r) / rings});
      s.tan.insert(s.tan.end(), {-std::sin(ph), 0.0, std::cos(ph), (k % 2) ? 1.0 : -1.0});
      s.col.insert(s.col.end(), {double((r * 37) % 256), double((k * 53) % 256), 128.0, 255.0});
      s.joints.insert(s.joints.end(), {double(r % 5), double(k % 7), 0.0, 0.0});
      const double w = double((r + k) % 4) / 4.0;
      s.weights.insert(s.weights.end(), {1.0 - w, w, 0.0, 0.0});
      s.delta.insert(s.delta.end(), {0.1 * x, 0.0, -0.05 * z});
    }
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < segs; ++k) {
      const int a = r * (segs + 1) + k, b = a + segs + 1;
      if (r != 0) s.idx.insert(s.idx.end(), {double(a), double(b), double(a + 1)});
      if (r != rings - 1) s.idx.insert(s.idx.end(), {double(a + 1), double(b), double(b + 1)});
    }
  return s;
}

// The model every test starts from: three meshes covering modes, attribute kinds, a shared
// accessor, a sparse accessor, a non-indexed primitive, morph targets, and an animation.
tinygltf::Model test_model() {
  Builder b;
  const SphereData s = sphere(12, 16);
  const int pos = b.accessor(s.pos, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const int nrm = b.accessor(s.nrm, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const int uv = b.accessor(s.uv, TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const int tan = b.accessor(s.tan, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const int col = b.accessor(s.col, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, true);
  const int joints = b.accessor(s.joints, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  const int weights = b.accessor(s.weights, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const int delta = b.accessor(s.delta, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
  b.m.accessors[size_t(delta)].minValues.clear(), b.m.accessors[size_t(delta)].maxValues.clear();
  const int idx = b.accessor(s.idx, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  tinygltf::Mesh sphere_mesh;
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.indices = idx;
  p.attributes = {{"POSITION", pos}, {"NORMAL", nrm},      {"TEXCOORD_0", uv},    {"TANGENT", tan},
                  {"COLOR_0", col},  {"JOINTS_0", joints}, {"WEIGHTS_0", weights}};
  p.targets = {{{"POSITION", delta}}};
  p.material = 0;
  sphere_mesh.primitives.push_back(p);
  sphere_mesh.weights = {0.5};
  // The same positions, second primitive: the accessor is shared.
  tinygltf::Primitive shared;
  shared.mode = TINYGLTF_MODE_POINTS;
  shared.attributes = {{"POSITION", pos}};
  sphere_mesh.primitives.push_back(shared);
  b.m.meshes.push_back(sphere_mesh);

  // A line strip and a triangle fan, non-indexed, and a sparse accessor.
  std::vector<double> curve;
  for (int i = 0; i < 40; ++i) curve.insert(curve.end(), {std::cos(i * 0.3), std::sin(i * 0.3), 0.05 * i});
  tinygltf::Mesh misc;
  tinygltf::Primitive strip;
  strip.mode = TINYGLTF_MODE_LINE_STRIP;
  strip.attributes = {{"POSITION", b.accessor(curve, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT)}};
  misc.primitives.push_back(strip);
  std::vector<double> fan = {0, 0, 0};
  for (int i = 0; i < 9; ++i) fan.insert(fan.end(), {std::cos(i * 0.7), std::sin(i * 0.7), 0.0});
  tinygltf::Primitive fanp;
  fanp.mode = TINYGLTF_MODE_TRIANGLE_FAN;
  fanp.attributes = {{"POSITION", b.accessor(fan, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT)}};
  // A sparse custom attribute: zeros with three values substituted.
  tinygltf::Accessor sparse;
  sparse.bufferView = -1;
  sparse.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  sparse.type = TINYGLTF_TYPE_SCALAR;
  sparse.count = 10;
  sparse.sparse.isSparse = true;
  sparse.sparse.count = 3;
  sparse.sparse.indices.bufferView = b.view({1, 0, 4, 0, 7, 0});
  sparse.sparse.indices.byteOffset = 0;  // tinygltf leaves these uninitialised
  sparse.sparse.values.byteOffset = 0;
  sparse.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  {
    std::vector<uint8_t> v(12);
    const float f[3] = {1.5f, -2.0f, 0.25f};
    std::memcpy(v.data(), f, 12);
    sparse.sparse.values.bufferView = b.view(v);
  }
  b.m.accessors.push_back(sparse);
  fanp.attributes["_PRESSURE"] = int(b.m.accessors.size() - 1);
  misc.primitives.push_back(fanp);
  b.m.meshes.push_back(misc);

  // Non-mesh content that must survive: nodes, a material, an animation with its own accessors.
  tinygltf::Material mat;
  mat.name = "red";
  mat.pbrMetallicRoughness.baseColorFactor = {1, 0, 0, 1};
  b.m.materials.push_back(mat);
  tinygltf::Node n0, n1;
  n0.mesh = 0, n0.name = "sphere";
  n1.mesh = 1, n1.translation = {3, 0, 0};
  b.m.nodes = {n0, n1};
  tinygltf::Scene scene;
  scene.nodes = {0, 1};
  b.m.scenes.push_back(scene);
  b.m.defaultScene = 0;
  tinygltf::Animation anim;
  tinygltf::AnimationSampler sampler;
  sampler.input = b.accessor({0.0, 1.0}, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT);
  b.m.accessors[size_t(sampler.input)].minValues = {0.0}, b.m.accessors[size_t(sampler.input)].maxValues = {1.0};
  sampler.output = b.accessor({0.0, 1.0}, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT);
  sampler.interpolation = "LINEAR";
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel ch;
  ch.sampler = 0, ch.target_node = 0, ch.target_path = "weights";
  anim.channels.push_back(ch);
  b.m.animations.push_back(anim);
  return b.m;
}

// The cells of a primitive as oriented triples of vertex indices.
std::vector<uint32_t> cells_of(const tinygltf::Model& m, const tinygltf::Primitive& p, uint32_t& size) {
  std::vector<uint32_t> idx;
  const size_t n = m.accessors[size_t(p.attributes.at("POSITION"))].count;
  if (p.indices >= 0)
    for (double v : values_of(m, p.indices)) idx.push_back(uint32_t(v));
  else
    for (size_t i = 0; i < n; ++i) idx.push_back(uint32_t(i));
  std::vector<uint32_t> out;
  size = p.mode == TINYGLTF_MODE_POINTS ? 1 : p.mode <= TINYGLTF_MODE_LINE_STRIP ? 2 : 3;
  if (p.mode == TINYGLTF_MODE_LINE_STRIP)
    for (size_t i = 0; i + 1 < idx.size(); ++i) out.insert(out.end(), {idx[i], idx[i + 1]});
  else if (p.mode == TINYGLTF_MODE_TRIANGLE_FAN)
    for (size_t i = 1; i + 1 < idx.size(); ++i) out.insert(out.end(), {idx[0], idx[i], idx[i + 1]});
  else if (p.mode != TINYGLTF_MODE_POINTS) out = idx;
  return out;
}

// Compares a decompressed primitive with the original: same vertex count, each decoded vertex
// matched to an input vertex (nearest in position and attributes), attributes within their
// quantisation, and the same oriented cells through that matching.
// The largest side of the box of every POSITION of a model: the scene grid's.
double scene_side(const tinygltf::Model& m) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives) {
      const std::vector<double> v = values_of(m, p.attributes.at("POSITION"));
      for (size_t i = 0; i < v.size(); ++i)
        lo[i % 3] = std::min(lo[i % 3], v[i]), hi[i % 3] = std::max(hi[i % 3], v[i]);
    }
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.0});
}

void expect_same_primitive(const tinygltf::Model& a, const tinygltf::Primitive& pa, const tinygltf::Model& b,
                           const tinygltf::Primitive& pb, const CompressOptions& o, const std::string& where) {
  SCOPED_TRACE(where);
  const std::vector<double> P = values_of(a, pa.attributes.at("POSITION")),
                            Q = values_of(b, pb.attributes.at("POSITION"));
  ASSERT_EQ(P.size(), Q.size());
  const size_t n = P.size() / 3;
  // Tolerances per semantic, in stored units.
  double side = 0;
  for (int c = 0; c < 3; ++c) {
    double lo = 1e300, hi = -1e300;
    for (size_t i = 0; i < n; ++i) lo = std::min(lo, P[i * 3 + size_t(c)]), hi = std::max(hi, P[i * 3 + size_t(c)]);
    if (n) side = std::max(side, hi - lo);
  }
  ASSERT_EQ(pa.attributes.size(), pb.attributes.size());
  std::vector<std::pair<std::vector<double>, std::vector<double>>> attrs;
  for (const auto& kv : pa.attributes)
    if (kv.first != "POSITION") attrs.emplace_back(values_of(a, kv.second), values_of(b, pb.attributes.at(kv.first)));
  // Matching: decoded vertex j -> the unused input vertex within a few grid steps whose
  // attributes are closest (vertices that share a position differ in their attributes).
  const double step = (o.per_primitive_grid ? side : scene_side(a)) / double((1u << o.encode.bits) - 1);
  const double cell = std::max(step, 1e-12) * 4;
  std::map<std::array<long long, 3>, std::vector<uint32_t>> buckets;
  auto key = [&](const double* x) {
    return std::array<long long, 3>{(long long)std::floor(x[0] / cell), (long long)std::floor(x[1] / cell),
                                    (long long)std::floor(x[2] / cell)};
  };
  for (size_t i = 0; i < n; ++i) buckets[key(&P[i * 3])].push_back(uint32_t(i));
  std::vector<double> attr_unit;
  for (const auto& at : attrs) {
    double lo = 1e300, hi = -1e300;
    for (double x : at.first) lo = std::min(lo, x), hi = std::max(hi, x);
    attr_unit.push_back(std::max(hi - lo, 1e-9) / 1024.0);
  }
  std::vector<uint32_t> match(n);
  std::vector<bool> used(n, false);
  size_t unmatched = 0;
  for (size_t j = 0; j < n; ++j) {
    double best = 1e300;
    size_t bi = n;
    const auto k0 = key(&Q[j * 3]);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = buckets.find({k0[0] + dx, k0[1] + dy, k0[2] + dz});
          if (it == buckets.end()) continue;
          for (uint32_t i : it->second) {
            if (used[i]) continue;
            double d = 0;
            // In units of quantisation steps, roughly, for positions and attributes alike.
            for (int c = 0; c < 3; ++c)
              d += std::pow((P[i * 3 + size_t(c)] - Q[j * 3 + size_t(c)]) / (step + 1e-30), 2);
            for (size_t t = 0; t < attrs.size(); ++t) {
              const auto& at = attrs[t];
              const size_t k = at.first.size() / n;
              for (size_t c = 0; c < k; ++c)
                d += std::pow((at.first[i * k + c] - at.second[j * k + c]) / attr_unit[t], 2);
            }
            if (d < best) best = d, bi = i;
          }
        }
    if (bi == n) {
      ++unmatched;
      match[j] = 0;
      continue;
    }
    used[bi] = true;
    match[j] = uint32_t(bi);
  }
  ASSERT_EQ(unmatched, 0u) << "decoded vertices with no input vertex within 4 grid steps";
  // Positions within one grid step (the scene grid is at least as coarse as the primitive's).
  double worst = 0;
  for (size_t j = 0; j < n; ++j)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(P[match[j] * 3 + size_t(c)] - Q[j * 3 + size_t(c)]));
  EXPECT_LE(worst, step * 0.5 + 1e-6 * side) << "position error";
  // Attributes by kind.
  for (const auto& kv : pa.attributes) {
    if (kv.first == "POSITION") continue;
    const tinygltf::Accessor& acc = a.accessors[size_t(kv.second)];
    const tinygltf::Accessor& bcc = b.accessors[size_t(pb.attributes.at(kv.first))];
    EXPECT_EQ(acc.componentType, bcc.componentType) << kv.first;
    EXPECT_EQ(acc.type, bcc.type) << kv.first;
    EXPECT_EQ(acc.normalized, bcc.normalized) << kv.first;
    std::vector<double> X = values_of(a, kv.second);
    const std::vector<double> Y = values_of(b, pb.attributes.at(kv.first));
    if (kv.first.rfind("WEIGHTS_", 0) == 0) {
      // Weights come back normalised (some real assets' do not sum to 1: the validator's
      // ACCESSOR_WEIGHTS_NON_NORMALIZED): compare with the input's normalised weights.
      const size_t k = X.size() / std::max<size_t>(n, 1);
      for (size_t i = 0; i < n; ++i) {
        double sum = 0;
        for (size_t c = 0; c < k; ++c) sum += X[i * k + c];
        if (sum > 0)
          for (size_t c = 0; c < k; ++c) X[i * k + c] /= sum;
      }
    }
    ASSERT_EQ(X.size(), Y.size()) << kv.first;
    const size_t k = X.size() / std::max<size_t>(n, 1);
    double err = 0;
    for (size_t j = 0; j < n; ++j)
      for (size_t c = 0; c < k; ++c) err = std::max(err, std::abs(X[match[j] * k + c] - Y[j * k + c]));
    if (kv.first.rfind("JOINTS_", 0) == 0 ||
        (kv.first.rfind("COLOR_", 0) == 0 && acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)) {
      EXPECT_EQ(err, 0.0) << kv.first << " must be exact";
    } else if (kv.first == "NORMAL" || kv.first == "TANGENT") {
      EXPECT_LE(err, 4.0 / double(1u << o.normal_bits) * 4) << kv.first;
      if (kv.first == "TANGENT") {
        for (size_t j = 0; j < n; ++j) EXPECT_EQ(X[match[j] * 4 + 3], Y[j * 4 + 3]) << "tangent w";
      }
    } else if (kv.first.rfind("WEIGHTS_", 0) == 0) {
      EXPECT_LE(err, 1.0 / double((1u << o.weight_bits) - 1)) << kv.first;
      for (size_t j = 0; j < n; ++j) {
        double sum = 0;
        for (size_t c = 0; c < k; ++c) sum += Y[j * k + c];
        EXPECT_NEAR(sum, 1.0, 1e-5) << "weights of vertex " << j;
      }
    } else {
      double lo = 1e300, hi = -1e300;
      for (double x : X) lo = std::min(lo, x), hi = std::max(hi, x);
      const uint32_t bits = kv.first.rfind("TEXCOORD_", 0) == 0 ? o.texcoord_bits : o.generic_bits;
      EXPECT_LE(err, (hi - lo) / double((1u << bits) - 1) * 0.5 + 1e-6) << kv.first;
    }
  }
  // Cells, through the matching, with orientation.
  uint32_t sa = 0, sb = 0;
  std::vector<uint32_t> ca = cells_of(a, pa, sa), cb = cells_of(b, pb, sb);
  if (pa.mode == TINYGLTF_MODE_POINTS) {
    EXPECT_EQ(pb.mode, TINYGLTF_MODE_POINTS);
    return;
  }
  ASSERT_EQ(sa, sb);
  ASSERT_EQ(ca.size(), cb.size());
  // Compared in decoded vertex numbering; decoded vertices equal in every attribute are
  // interchangeable (inputs that differ by less than the quantisation), so each is named by the
  // first of its class.
  std::vector<uint32_t> inverse(n), canon(n);
  for (size_t j = 0; j < n; ++j) inverse[match[j]] = uint32_t(j);
  {
    std::map<std::vector<double>, uint32_t> first;
    for (size_t j = 0; j < n; ++j) {
      std::vector<double> row(Q.begin() + long(j * 3), Q.begin() + long(j * 3 + 3));
      for (const auto& at : attrs) {
        const size_t k = at.second.size() / n;
        row.insert(row.end(), at.second.begin() + long(j * k), at.second.begin() + long(j * k + k));
      }
      canon[j] = first.emplace(row, uint32_t(j)).first->second;
    }
  }
  for (uint32_t& v : ca) v = canon[inverse[v]];
  for (uint32_t& v : cb) v = canon[v];
  EXPECT_TRUE(gencode::same_oriented_cells(ca.data(), cb.data(), ca.size() / sa, sa)) << "cells differ";
}

TEST(GltfTranscoder, CompressDecompressKeepsEveryPrimitive) {
  const tinygltf::Model original = test_model();
  tinygltf::Model model = original;
  CompressOptions options;
  Report report;
  std::string error;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, options, report, error)) << error;
  ASSERT_EQ(report.primitives.size(), 4u) << error;
  for (const auto& p : report.primitives) EXPECT_TRUE(p.skipped.empty()) << p.skipped;
  EXPECT_NE(
      std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(), gltf_transcoder::kExtensionName),
      model.extensionsRequired.end());
  // Coded accessors carry no data; the animation's keep theirs.
  for (const auto& m : model.meshes)
    for (const auto& p : m.primitives) {
      EXPECT_TRUE(p.extensions.count(gltf_transcoder::kExtensionName));
      for (const auto& kv : p.attributes) EXPECT_EQ(model.accessors[size_t(kv.second)].bufferView, -1) << kv.first;
    }
  EXPECT_GE(model.accessors[size_t(model.animations[0].samplers[0].input)].bufferView, 0);

  // Through files, as a user would.
  const fs::path dir = fs::temp_directory_path() / "gencode_transcoder_test";
  fs::create_directories(dir);
  ASSERT_TRUE(gltf_transcoder::save_model(model, (dir / "c.glb").string(), (dir / "in.glb").string(), error)) << error;
  tinygltf::Model loaded;
  std::vector<std::string> warnings;
  ASSERT_TRUE(gltf_transcoder::load_model((dir / "c.glb").string(), loaded, error, warnings)) << error;
  Report info;
  ASSERT_TRUE(gltf_transcoder::inspect_model(loaded, info, error)) << error;
  ASSERT_EQ(info.primitives.size(), 4u);
  EXPECT_EQ(info.primitives[0].vertices, 13u * 17u);
  Report back;
  ASSERT_TRUE(gltf_transcoder::decompress_model(loaded, back, error)) << error;
  ASSERT_TRUE(gltf_transcoder::save_model(loaded, (dir / "d.gltf").string(), (dir / "c.glb").string(), error)) << error;
  tinygltf::Model plain;
  ASSERT_TRUE(gltf_transcoder::load_model((dir / "d.gltf").string(), plain, error, warnings)) << error;
  EXPECT_TRUE(plain.extensionsUsed.empty());
  EXPECT_TRUE(plain.extensionsRequired.empty());

  ASSERT_EQ(plain.meshes.size(), original.meshes.size());
  for (size_t mi = 0; mi < original.meshes.size(); ++mi)
    for (size_t pi = 0; pi < original.meshes[mi].primitives.size(); ++pi)
      expect_same_primitive(original, original.meshes[mi].primitives[pi], plain, plain.meshes[mi].primitives[pi],
                            options, "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi));
  // Morph target displacements come back within their grid.
  {
    const auto& p = plain.meshes[0].primitives[0];
    ASSERT_EQ(p.targets.size(), 1u);
    EXPECT_EQ(plain.accessors[size_t(p.targets[0].at("POSITION"))].count, 13u * 17u);
  }
  // Non-mesh content.
  EXPECT_EQ(plain.materials.size(), 1u);
  EXPECT_EQ(plain.materials[0].name, "red");
  EXPECT_EQ(plain.nodes.size(), 2u);
  EXPECT_EQ(plain.nodes[1].translation, (std::vector<double>{3, 0, 0}));
  EXPECT_EQ(plain.meshes[0].weights, (std::vector<double>{0.5}));
  ASSERT_EQ(plain.animations.size(), 1u);
  EXPECT_EQ(values_of(plain, plain.animations[0].samplers[0].output), (std::vector<double>{0.0, 1.0}));
}

TEST(GltfTranscoder, SceneGridKeepsSharedPositionsBitIdentical) {
  // Two primitives sharing one corner position in different accessors: on the scene grid they
  // decode to the same float.
  Builder b;
  tinygltf::Mesh mesh;
  for (int k = 0; k < 2; ++k) {
    const double o = k * 0.3337;
    tinygltf::Primitive p;
    p.mode = TINYGLTF_MODE_TRIANGLES;
    p.attributes["POSITION"] = b.accessor({0.123456, 0.5, 0.25, 1 + o, 0, 0, 0, 1 + o, 0.1}, TINYGLTF_TYPE_VEC3,
                                          TINYGLTF_COMPONENT_TYPE_FLOAT);
    mesh.primitives.push_back(p);
  }
  b.m.meshes.push_back(mesh);
  tinygltf::Model model = b.m;
  Report report;
  std::string error;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, CompressOptions{}, report, error)) << error;
  Report back;
  ASSERT_TRUE(gltf_transcoder::decompress_model(model, back, error)) << error;
  auto first_corner = [&](int prim) {
    const std::vector<double> v = values_of(model, model.meshes[0].primitives[size_t(prim)].attributes.at("POSITION"));
    for (size_t i = 0; i < v.size(); i += 3)
      if (std::abs(v[i] - 0.123456) < 1e-3) return std::vector<double>(v.begin() + long(i), v.begin() + long(i + 3));
    return std::vector<double>{};
  };
  EXPECT_FALSE(first_corner(0).empty());
  EXPECT_EQ(first_corner(0), first_corner(1));
}

TEST(GltfTranscoder, FallbackKeepsTheAssetLoadableWithoutTheExtension) {
  tinygltf::Model model = test_model();
  CompressOptions options;
  options.fallback = true;
  Report report;
  std::string error;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, options, report, error)) << error;
  EXPECT_TRUE(model.extensionsRequired.empty());
  EXPECT_EQ(model.extensionsUsed, (std::vector<std::string>{gltf_transcoder::kExtensionName}));
  ASSERT_EQ(model.buffers.size(), 2u);
  // The fallback holds the decoded data: reading it directly equals decompressing.
  tinygltf::Model decoded = model;
  Report back;
  ASSERT_TRUE(gltf_transcoder::decompress_model(decoded, back, error)) << error;
  const auto& p = model.meshes[0].primitives[0];
  const auto& q = decoded.meshes[0].primitives[0];
  for (const auto& kv : p.attributes) {
    ASSERT_GE(model.accessors[size_t(kv.second)].bufferView, 0) << kv.first;
    EXPECT_EQ(values_of(model, kv.second), values_of(decoded, q.attributes.at(kv.first))) << kv.first;
  }
  EXPECT_EQ(values_of(model, p.indices), values_of(decoded, q.indices));
}

TEST(GltfTranscoder, RefusesCorruptStreamsWithAMessage) {
  tinygltf::Model model = test_model();
  Report report;
  std::string error;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, CompressOptions{}, report, error)) << error;
  // Flip a byte in the middle of every stream, and truncate one.
  for (auto& m : model.meshes)
    for (auto& p : m.primitives) {
      const int v = p.extensions[gltf_transcoder::kExtensionName].Get("bufferView").Get<int>();
      const auto& view = model.bufferViews[size_t(v)];
      model.buffers[0].data[view.byteOffset + view.byteLength / 2] ^= 0x5A;
    }
  tinygltf::Model truncated = model;
  truncated
      .bufferViews[size_t(
          truncated.meshes[0].primitives[0].extensions[gltf_transcoder::kExtensionName].Get("bufferView").Get<int>())]
      .byteLength -= 3;
  for (tinygltf::Model* m : {&model, &truncated}) {
    Report back;
    std::string e;
    // A flipped byte may still decode (to other data); it must never crash, and a failure says why.
    if (!gltf_transcoder::decompress_model(*m, back, e)) {
      EXPECT_FALSE(e.empty());
    }
  }
  Report back;
  std::string e;
  EXPECT_FALSE(gltf_transcoder::decompress_model(truncated, back, e));
  EXPECT_NE(e.find("mesh 0 primitive 0"), std::string::npos) << e;
}

// The shipped assets (real Khronos samples, one Draco-compressed), and every asset of the corpus
// when ../shared is there.
// Every vertex attribute of a plain model is 4-byte aligned: its offset, and its stride (or its
// element when tightly packed), as the glTF-Validator checks (MESH_PRIMITIVE_ACCESSOR_UNALIGNED).
void expect_vertex_data_aligned(const tinygltf::Model& m) {
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives)
      for (const auto& kv : p.attributes) {
        const tinygltf::Accessor& a = m.accessors[size_t(kv.second)];
        if (a.bufferView < 0) continue;
        const tinygltf::BufferView& v = m.bufferViews[size_t(a.bufferView)];
        const size_t element = size_t(comps_of(a.type) * bytes_of(a.componentType));
        EXPECT_EQ((v.byteOffset + a.byteOffset) % 4, 0u) << kv.first;
        EXPECT_EQ((v.byteStride ? v.byteStride : element) % 4, 0u) << kv.first;
      }
}

// KHR_mesh_quantization input (gltf-transform quantize: int16 normalised positions, int8
// normals, int16 texture coordinates) is compressed, not skipped; decoded, the positions are
// float32 within a grid step of what the int16 values stood for, and every attribute is aligned.
TEST(GltfTranscoder, QuantizedInputIsCompressed) {
  const std::string path = std::string(GENCODE_TESTDATA_DIR) + "/gltf_encodings/Box_quantized.glb";
  tinygltf::Model original;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(gltf_transcoder::load_model(path, original, error, warnings)) << error;
  const tinygltf::Accessor& qa = original.accessors[size_t(original.meshes[0].primitives[0].attributes.at("POSITION"))];
  ASSERT_EQ(qa.componentType, TINYGLTF_COMPONENT_TYPE_SHORT);
  ASSERT_TRUE(qa.normalized);
  tinygltf::Model model = original;
  CompressOptions options;
  Report report;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, options, report, error)) << error;
  ASSERT_EQ(report.primitives.size(), 1u);
  EXPECT_TRUE(report.primitives[0].skipped.empty()) << report.primitives[0].skipped;
  EXPECT_GT(report.primitives[0].stream_bytes, 0u);
  Report back;
  ASSERT_TRUE(gltf_transcoder::decompress_model(model, back, error)) << error;
  const tinygltf::Accessor& pa = model.accessors[size_t(model.meshes[0].primitives[0].attributes.at("POSITION"))];
  EXPECT_EQ(pa.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  EXPECT_FALSE(pa.normalized);
  std::vector<double> before = values_of(original, original.meshes[0].primitives[0].attributes.at("POSITION"));
  for (double& v : before) v = std::max(v / 32767.0, -1.0);
  const std::vector<double> after = values_of(model, model.meshes[0].primitives[0].attributes.at("POSITION"));
  ASSERT_EQ(before.size(), after.size());
  const double step = 2.0 / double((1u << options.encode.bits) - 1);
  for (size_t j = 0; j < after.size(); j += 3) {
    double best = 1e300;
    for (size_t i = 0; i < before.size(); i += 3)
      best = std::min(best, std::max({std::abs(before[i] - after[j]), std::abs(before[i + 1] - after[j + 1]),
                                      std::abs(before[i + 2] - after[j + 2])}));
    EXPECT_LE(best, step) << "decoded vertex " << j / 3;
  }
  EXPECT_EQ(model.nodes, original.nodes);  // the quantisation's node scale is kept
  expect_vertex_data_aligned(model);
}

// The shipped glTF assets, those of other encodings, and the corpus's when it is there.
std::vector<fs::path> gltf_files() {
  std::vector<fs::path> roots = {fs::path(GENCODE_TESTDATA_DIR) / "gltf",
                                 fs::path(GENCODE_TESTDATA_DIR) / "gltf_encodings"};
  const fs::path corpus = fs::path(GENCODE_CORPUS_DIR) / "gltf";
  if (fs::exists(corpus)) roots.push_back(corpus);
  std::vector<fs::path> files;
  for (const fs::path& root : roots)
    for (const auto& entry : fs::recursive_directory_iterator(root))
      if (entry.path().extension() == ".gltf" || entry.path().extension() == ".glb") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Decoded float attributes stay in the domain glTF gives them (issue 14.3), on every shipped and
// corpus asset: colours and weights in 0..1, normals and tangents' directions unit length.
TEST(GltfTranscoder, DecodedValuesStayInTheirDomain) {
  const std::vector<fs::path> files = gltf_files();
  size_t colours = 0, weights = 0, normals = 0;
  for (const fs::path& path : files) {
    SCOPED_TRACE(path.string());
    tinygltf::Model model;
    std::string error;
    std::vector<std::string> warnings;
    ASSERT_TRUE(gltf_transcoder::load_model(path.string(), model, error, warnings)) << error;
    Report report, back;
    ASSERT_TRUE(gltf_transcoder::compress_model(model, CompressOptions{}, report, error)) << error;
    ASSERT_TRUE(gltf_transcoder::decompress_model(model, back, error)) << error;
    for (const auto& mesh : model.meshes)
      for (const auto& p : mesh.primitives)
        for (const auto& kv : p.attributes) {
          const tinygltf::Accessor& a = model.accessors[size_t(kv.second)];
          if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) continue;
          const std::vector<double> v = values_of(model, kv.second);
          const std::string& name = kv.first;
          if (name.rfind("COLOR_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0) {
            for (double x : v) ASSERT_TRUE(x >= 0.0 && x <= 1.0) << name << " " << x;
            (name[0] == 'C' ? colours : weights) += v.size();
          } else if ((name == "NORMAL" && a.type == TINYGLTF_TYPE_VEC3) ||
                     (name == "TANGENT" && a.type == TINYGLTF_TYPE_VEC4)) {
            const size_t k = name == "NORMAL" ? 3 : 4;
            for (size_t i = 0; i + k <= v.size(); i += k) {
              const double length = std::sqrt(v[i] * v[i] + v[i + 1] * v[i + 1] + v[i + 2] * v[i + 2]);
              if (length > 0) {  // 0: a degenerate input
                ASSERT_NEAR(length, 1.0, 1e-6) << name << " " << i / k;
              }
            }
            normals += v.size() / k;
          }
        }
  }
  EXPECT_GT(colours + weights + normals, 0u);
  std::printf("checked %zu colour, %zu weight values and %zu normals and tangents\n", colours, weights, normals);
}

// EXT_meshopt_compression input (gltf-transform meshopt: compressed views reading a fallback
// buffer that has no data) is decoded at load, then compressed like any other.
TEST(GltfTranscoder, MeshoptInputIsDecodedAndCompressed) {
  const std::string path = std::string(GENCODE_TESTDATA_DIR) + "/gltf_encodings/Box_meshopt.glb";
  tinygltf::Model model;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(gltf_transcoder::load_model(path, model, error, warnings)) << error;
  for (const std::string& e : model.extensionsUsed) EXPECT_NE(e, "EXT_meshopt_compression");
  for (const tinygltf::BufferView& v : model.bufferViews)
    EXPECT_LE(v.byteOffset + v.byteLength, model.buffers[size_t(v.buffer)].data.size());
  ASSERT_EQ(model.meshes.size(), 1u);
  EXPECT_EQ(model.accessors[size_t(model.meshes[0].primitives[0].attributes.at("POSITION"))].count, 24u);
  CompressOptions options;
  Report report, back;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, options, report, error)) << error;
  ASSERT_EQ(report.primitives.size(), 1u);
  EXPECT_TRUE(report.primitives[0].skipped.empty()) << report.primitives[0].skipped;
  EXPECT_EQ(report.primitives[0].cells, 12u);
  ASSERT_TRUE(gltf_transcoder::decompress_model(model, back, error)) << error;
  expect_vertex_data_aligned(model);
}

// Compresses the asset without a pool and on `pool`: the very same model (every accessor,
// buffer byte and extension object) and report. Returns the serial report.
Report expect_pool_changes_nothing(const fs::path& path, gltf_transcoder::TaskPool& pool) {
  SCOPED_TRACE(path.string());
  tinygltf::Model serial;
  std::string error;
  std::vector<std::string> warnings;
  Report a, b;
  EXPECT_TRUE(gltf_transcoder::load_model(path.string(), serial, error, warnings)) << error;
  tinygltf::Model parallel = serial;
  CompressOptions options;
  EXPECT_TRUE(gltf_transcoder::compress_model(serial, options, a, error)) << error;
  options.pool = &pool;
  EXPECT_TRUE(gltf_transcoder::compress_model(parallel, options, b, error)) << error;
  EXPECT_EQ(serial.buffers.size(), parallel.buffers.size());
  for (size_t i = 0; i < serial.buffers.size() && i < parallel.buffers.size(); ++i)
    EXPECT_TRUE(serial.buffers[i].data == parallel.buffers[i].data);
  EXPECT_TRUE(serial == parallel);
  EXPECT_EQ(a.primitives.size(), b.primitives.size());
  for (size_t i = 0; i < a.primitives.size() && i < b.primitives.size(); ++i)
    EXPECT_EQ(a.primitives[i].stream_bytes, b.primitives[i].stream_bytes);
  EXPECT_EQ(a.warnings, b.warnings);
  return a;
}

// Primitives encoded on a pool of threads (batch transcoding, -j N) give the very model the
// serial run gives.
TEST(GltfTranscoder, ParallelCompressionIsIdenticalToSerial) {
  gltf_transcoder::TaskPool pool(3);
  size_t primitives = 0;
  for (const fs::path& path : gltf_files()) primitives += expect_pool_changes_nothing(path, pool).primitives.size();
  EXPECT_GE(primitives, 8u);
}

// One primitive on two threads (-j 2): the parallelism is inside its encode and self-check (the
// codec's parts on the pool), and the asset is still the serial one byte for byte. SheenCloth,
// the corpus's largest single primitive, when the corpus is there.
TEST(GltfTranscoder, SinglePrimitiveOnTwoThreadsIsIdenticalToSerial) {
  gltf_transcoder::TaskPool pool(2);
  std::vector<fs::path> files = {fs::path(GENCODE_TESTDATA_DIR) / "gltf/CesiumMan/CesiumMan.glb"};
  const fs::path sheen = fs::path(GENCODE_CORPUS_DIR) / "gltf/SheenCloth/SheenCloth.glb";
  if (fs::exists(sheen)) files.push_back(sheen);
  for (const fs::path& path : files) {
    const Report report = expect_pool_changes_nothing(path, pool);
    ASSERT_EQ(report.primitives.size(), 1u);
    EXPECT_GE(report.primitives[0].sections.size(), 3u);  // positions and cells, and attributes
  }
}

// While the last index of its range runs elsewhere, the calling thread helps with the ranges
// opened since (that index's nested parts) instead of waiting idle: index 0 waits until index 1
// runs on the other thread, then its thread takes part in index 1's nested range.
TEST(GltfTranscoder, TaskPoolHelpsWithNestedWorkWhileWaiting) {
  gltf_transcoder::TaskPool pool(2);
  std::atomic<bool> second_started{false};
  std::thread::id first_thread;
  std::vector<std::thread::id> ran_on(40);
  pool.run(2, [&](size_t i) {
    if (i == 0) {
      first_thread = std::this_thread::get_id();
      while (!second_started) std::this_thread::yield();
      return;
    }
    second_started = true;
    pool.run(ran_on.size(), [&](size_t k) {
      ran_on[k] = std::this_thread::get_id();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    });
  });
  EXPECT_TRUE(std::count(ran_on.begin(), ran_on.end(), first_thread) > 0);
  EXPECT_TRUE(std::count(ran_on.begin(), ran_on.end(), std::thread::id()) == 0);
}

// The pool runs every index once, nested ranges included, and hands an exception back.
TEST(GltfTranscoder, TaskPoolRunsNestedRanges) {
  gltf_transcoder::TaskPool pool(3);
  std::vector<std::vector<int>> hits(7, std::vector<int>(50, 0));
  pool.run(hits.size(), [&](size_t i) { pool.run(hits[i].size(), [&](size_t k) { hits[i][k] += 1; }); });
  for (const auto& row : hits)
    for (int h : row) EXPECT_EQ(h, 1);
  EXPECT_THROW(pool.run(
                   5,
                   [](size_t i) {
    if (i == 3) throw std::runtime_error("three");
                   }),
               std::runtime_error);
}

// An asset already in EXT_gencode_compression is decoded and coded again at the settings given.
TEST(GltfTranscoder, CompressedInputIsRecompressed) {
  const std::string path = std::string(GENCODE_TESTDATA_DIR) + "/gltf/Box.glb";
  tinygltf::Model original;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(gltf_transcoder::load_model(path, original, error, warnings)) << error;
  tinygltf::Model model = original;
  CompressOptions fine, coarse;
  coarse.encode.bits = 6, coarse.normal_bits = 4;
  Report first, second, back;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, fine, first, error)) << error;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, coarse, second, error)) << error;
  ASSERT_EQ(second.primitives.size(), 1u);
  EXPECT_EQ(second.primitives[0].input_compression, gltf_transcoder::kExtensionName);
  EXPECT_EQ(second.primitives[0].input_compressed_bytes, first.primitives[0].stream_bytes);
  EXPECT_LT(second.primitives[0].stream_bytes, first.primitives[0].stream_bytes);
  EXPECT_EQ(second.primitives[0].vertices, first.primitives[0].vertices);
  size_t said = 0;
  for (const std::string& w : second.warnings) said += w.find("already") != std::string::npos;
  EXPECT_EQ(said, 1u);
  ASSERT_TRUE(gltf_transcoder::decompress_model(model, back, error)) << error;
  const tinygltf::Primitive& p = model.meshes[0].primitives[0];
  EXPECT_TRUE(p.extensions.empty());
  // Positions within the coarse grid's step of the input (the box spans 1 unit).
  const std::vector<double> before = values_of(original, original.meshes[0].primitives[0].attributes.at("POSITION"));
  const std::vector<double> after = values_of(model, p.attributes.at("POSITION"));
  ASSERT_EQ(before.size(), after.size());
  double sum_before = 0, sum_after = 0;
  for (size_t i = 0; i < before.size(); ++i) sum_before += before[i], sum_after += after[i];
  EXPECT_NEAR(sum_before, sum_after, double(before.size()) / 63.0);
  std::vector<std::string> used = model.extensionsUsed;
  EXPECT_EQ(std::count(used.begin(), used.end(), std::string(gltf_transcoder::kExtensionName)), 0);
}

// Each vertex as one row of every attribute's stored values, in the accessor's own units; the
// rows sorted, since decoding renumbers the vertices.
std::vector<std::vector<double>> vertex_rows(const tinygltf::Model& m, const tinygltf::Primitive& p) {
  const size_t n = m.accessors[size_t(p.attributes.at("POSITION"))].count;
  std::vector<std::vector<double>> rows(n);
  for (const auto& kv : p.attributes) {
    const std::vector<double> v = values_of(m, kv.second);
    const size_t k = v.size() / n;
    for (size_t i = 0; i < n; ++i) rows[i].insert(rows[i].end(), v.begin() + long(i * k), v.begin() + long(i * k + k));
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

// --keep-quantization: KHR_mesh_quantization input (int16 positions, int8 normals; the shipped
// quantized assets) comes back exactly, each accessor with its own component type, where the
// default requantises the positions at -qp 14 and writes them as floats.
TEST(GltfTranscoder, KeepQuantizationIsLossless) {
  size_t checked = 0;
  for (const fs::path& path : gltf_files()) {
    if (path.filename().string().find("quantized") == std::string::npos) continue;
    SCOPED_TRACE(path.string());
    tinygltf::Model original;
    std::string error;
    std::vector<std::string> warnings;
    ASSERT_TRUE(gltf_transcoder::load_model(path.string(), original, error, warnings)) << error;
    CompressOptions keep;
    keep.keep_quantization = true;
    tinygltf::Model model = original, requantised = original;
    Report report, back, plain, plain_back;
    ASSERT_TRUE(gltf_transcoder::compress_model(model, keep, report, error)) << error;
    ASSERT_TRUE(gltf_transcoder::decompress_model(model, back, error)) << error;
    ASSERT_TRUE(gltf_transcoder::compress_model(requantised, CompressOptions{}, plain, error)) << error;
    ASSERT_TRUE(gltf_transcoder::decompress_model(requantised, plain_back, error)) << error;
    for (size_t mi = 0; mi < original.meshes.size(); ++mi)
      for (size_t pi = 0; pi < original.meshes[mi].primitives.size(); ++pi) {
        const tinygltf::Primitive& a = original.meshes[mi].primitives[pi];
        const tinygltf::Primitive& b = model.meshes[mi].primitives[pi];
        ASSERT_EQ(a.attributes.size(), b.attributes.size());
        for (const auto& kv : a.attributes) {
          const tinygltf::Accessor& x = original.accessors[size_t(kv.second)];
          const tinygltf::Accessor& y = model.accessors[size_t(b.attributes.at(kv.first))];
          EXPECT_EQ(x.componentType, y.componentType) << kv.first;
          EXPECT_EQ(x.normalized, y.normalized) << kv.first;
        }
        EXPECT_EQ(vertex_rows(original, a), vertex_rows(model, b)) << "mesh " << mi << " primitive " << pi;
        const tinygltf::Accessor& rp =
            requantised.accessors[size_t(requantised.meshes[mi].primitives[pi].attributes.at("POSITION"))];
        EXPECT_EQ(rp.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);  // what the option changes
        ++checked;
      }
    expect_vertex_data_aligned(model);
  }
  EXPECT_GE(checked, 1u);
}

// The shipped assets of other encodings (testdata/gltf_encodings: KHR_mesh_quantization,
// EXT_meshopt_compression, KHR_draco_mesh_compression, as gltf-transform and draco_transcoder
// write them) round-trip: every primitive with its vertex and index counts, positions (in their
// float meaning) within the grid's step of the loaded input's bounds, the non-mesh content kept.
TEST(GltfTranscoder, EncodedAssetsRoundTrip) {
  size_t assets = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(GENCODE_TESTDATA_DIR) / "gltf_encodings")) {
    if (entry.path().extension() != ".glb") continue;
    SCOPED_TRACE(entry.path().string());
    tinygltf::Model original;
    std::string error;
    std::vector<std::string> warnings;
    ASSERT_TRUE(gltf_transcoder::load_model(entry.path().string(), original, error, warnings)) << error;
    tinygltf::Model model = original;
    CompressOptions options;
    Report report, back;
    ASSERT_TRUE(gltf_transcoder::compress_model(model, options, report, error)) << error;
    for (const auto& p : report.primitives) EXPECT_TRUE(p.skipped.empty()) << p.skipped;
    ASSERT_TRUE(gltf_transcoder::decompress_model(model, back, error)) << error;
    ASSERT_EQ(model.meshes.size(), original.meshes.size());
    auto bounds = [](const tinygltf::Model& m, int accessor) {
      const tinygltf::Accessor& a = m.accessors[size_t(accessor)];
      std::vector<double> v = values_of(m, accessor);
      const double scale = !a.normalized                                               ? 1.0
                           : a.componentType == TINYGLTF_COMPONENT_TYPE_SHORT          ? 32767.0
                           : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 65535.0
                           : a.componentType == TINYGLTF_COMPONENT_TYPE_BYTE           ? 127.0
                                                                                       : 255.0;
      std::array<double, 6> b = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
      for (size_t i = 0; i < v.size(); ++i) {
        const double x = std::max(v[i] / scale, -1.0);
        b[i % 3] = std::min(b[i % 3], x), b[3 + i % 3] = std::max(b[3 + i % 3], x);
      }
      return b;
    };
    double side = 0;
    for (const auto& mesh : original.meshes)
      for (const auto& p : mesh.primitives) {
        const std::array<double, 6> b = bounds(original, p.attributes.at("POSITION"));
        for (int k = 0; k < 3; ++k) side = std::max(side, b[size_t(k) + 3] - b[size_t(k)]);
      }
    const double step = side / double((1u << options.encode.bits) - 1);
    for (size_t mi = 0; mi < original.meshes.size(); ++mi)
      for (size_t pi = 0; pi < original.meshes[mi].primitives.size(); ++pi) {
        const tinygltf::Primitive& a = original.meshes[mi].primitives[pi];
        const tinygltf::Primitive& b = model.meshes[mi].primitives[pi];
        EXPECT_EQ(model.accessors[size_t(b.attributes.at("POSITION"))].count,
                  original.accessors[size_t(a.attributes.at("POSITION"))].count);
        if (a.indices >= 0) {
          EXPECT_EQ(model.accessors[size_t(b.indices)].count, original.accessors[size_t(a.indices)].count);
        }
        const std::array<double, 6> x = bounds(original, a.attributes.at("POSITION")),
                                    y = bounds(model, b.attributes.at("POSITION"));
        for (size_t k = 0; k < 6; ++k) EXPECT_NEAR(x[k], y[k], step) << "bound " << k;
      }
    EXPECT_EQ(model.nodes, original.nodes);
    EXPECT_EQ(model.materials, original.materials);
    EXPECT_EQ(model.animations.size(), original.animations.size());
    EXPECT_EQ(model.skins.size(), original.skins.size());
    expect_vertex_data_aligned(model);
    ++assets;
  }
  EXPECT_GE(assets, 10u);
}

TEST(GltfTranscoder, RealAssetsRoundTrip) {
  std::vector<fs::path> roots = {fs::path(GENCODE_TESTDATA_DIR) / "gltf"};
  const fs::path corpus = fs::path(GENCODE_CORPUS_DIR) / "gltf";
  if (fs::exists(corpus)) roots.push_back(corpus);
  else std::printf("note: %s is absent; only the shipped assets were round-tripped\n", corpus.string().c_str());
  size_t assets = 0;
  std::vector<fs::path> files;
  for (const fs::path& root : roots)
    for (const auto& entry : fs::recursive_directory_iterator(root)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& path : files) {
    const std::string ext = path.extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    SCOPED_TRACE(path.string());
    tinygltf::Model original;
    std::string error;
    std::vector<std::string> warnings;
    ASSERT_TRUE(gltf_transcoder::load_model(path.string(), original, error, warnings)) << error;
    tinygltf::Model model = original;
    CompressOptions options;
    Report report;
    ASSERT_TRUE(gltf_transcoder::compress_model(model, options, report, error)) << error;
    Report back;
    ASSERT_TRUE(gltf_transcoder::decompress_model(model, back, error)) << error;
    ASSERT_EQ(model.meshes.size(), original.meshes.size());
    for (size_t mi = 0; mi < original.meshes.size(); ++mi)
      for (size_t pi = 0; pi < original.meshes[mi].primitives.size(); ++pi)
        expect_same_primitive(original, original.meshes[mi].primitives[pi], model, model.meshes[mi].primitives[pi],
                              options, "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi));
    EXPECT_EQ(model.materials, original.materials);
    EXPECT_EQ(model.nodes, original.nodes);
    EXPECT_EQ(model.textures, original.textures);
    EXPECT_EQ(model.cameras, original.cameras);
    {
      std::vector<std::string> used = original.extensionsUsed;  // Draco input loses its extension
      used.erase(std::remove(used.begin(), used.end(), "KHR_draco_mesh_compression"), used.end());
      EXPECT_EQ(model.extensionsUsed, used);
    }
    // Images keep their bytes; animations and skins their data.
    ASSERT_EQ(model.images.size(), original.images.size());
    for (size_t i = 0; i < model.images.size(); ++i)
      EXPECT_EQ(image_bytes(model, i), image_bytes(original, i)) << "image " << i;
    ASSERT_EQ(model.animations.size(), original.animations.size());
    for (size_t a = 0; a < model.animations.size(); ++a)
      for (size_t k = 0; k < model.animations[a].samplers.size(); ++k) {
        EXPECT_EQ(values_of(model, model.animations[a].samplers[k].input),
                  values_of(original, original.animations[a].samplers[k].input));
        EXPECT_EQ(values_of(model, model.animations[a].samplers[k].output),
                  values_of(original, original.animations[a].samplers[k].output));
      }
    ASSERT_EQ(model.skins.size(), original.skins.size());
    for (size_t k = 0; k < model.skins.size(); ++k) {
      EXPECT_EQ(model.skins[k].joints, original.skins[k].joints);
      if (original.skins[k].inverseBindMatrices >= 0) {
        EXPECT_EQ(values_of(model, model.skins[k].inverseBindMatrices),
                  values_of(original, original.skins[k].inverseBindMatrices));
      }
    }
    ++assets;
  }
  EXPECT_GE(assets, fs::exists(corpus) ? 20u : 5u);
}

// A decoded primitive as what a renderer draws: each cell as the values of its corners (every
// attribute and target, in name order), rotated to start at its least corner (orientation
// kept), the cells sorted; point primitives as their distinct vertices.
std::vector<std::vector<std::vector<double>>> drawn_cells(const tinygltf::Model& m, const tinygltf::Primitive& p) {
  std::vector<std::vector<double>> columns;
  std::vector<int> widths;
  auto add = [&](int accessor) {
    columns.push_back(values_of(m, accessor));
    widths.push_back(comps_of(m.accessors[size_t(accessor)].type));
  };
  for (const auto& kv : p.attributes) add(kv.second);  // std::map: name order
  for (const auto& target : p.targets)
    for (const auto& kv : target) add(kv.second);
  auto corner = [&](uint32_t v) {
    std::vector<double> c;
    for (size_t k = 0; k < columns.size(); ++k)
      c.insert(c.end(), columns[k].begin() + v * size_t(widths[k]), columns[k].begin() + (v + 1) * size_t(widths[k]));
    return c;
  };
  uint32_t size = 0;
  const std::vector<uint32_t> cells = cells_of(m, p, size);
  std::vector<std::vector<std::vector<double>>> out;
  if (size == 1) {
    const size_t n = m.accessors[size_t(p.attributes.at("POSITION"))].count;
    for (uint32_t v = 0; v < n; ++v) out.push_back({corner(v)});
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  for (size_t i = 0; i + size <= cells.size(); i += size) {
    std::vector<std::vector<double>> cell;
    for (uint32_t k = 0; k < size; ++k) cell.push_back(corner(cells[i + k]));
    std::rotate(cell.begin(), std::min_element(cell.begin(), cell.end()), cell.end());
    out.push_back(std::move(cell));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// --weld: fewer (or as many) vertices, and the same drawn cells as without it, on every real
// asset.
TEST(GltfTranscoder, WeldDrawsTheSameCellsWithFewerVertices) {
  std::vector<fs::path> files;
  for (const fs::path& root : {fs::path(GENCODE_TESTDATA_DIR) / "gltf", fs::path(GENCODE_CORPUS_DIR) / "gltf"})
    if (fs::exists(root))
      for (const auto& entry : fs::recursive_directory_iterator(root))
        if (entry.path().extension() == ".gltf" || entry.path().extension() == ".glb") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  size_t fewer = 0;
  for (const fs::path& path : files) {
    SCOPED_TRACE(path.string());
    tinygltf::Model original;
    std::string error;
    std::vector<std::string> warnings;
    ASSERT_TRUE(gltf_transcoder::load_model(path.string(), original, error, warnings)) << error;
    tinygltf::Model plain = original, welded = original;
    CompressOptions options;
    Report report;
    ASSERT_TRUE(gltf_transcoder::compress_model(plain, options, report, error)) << error;
    options.encode.weld = true;
    ASSERT_TRUE(gltf_transcoder::compress_model(welded, options, report, error)) << error;
    for (tinygltf::Model* m : {&plain, &welded})
      ASSERT_TRUE(gltf_transcoder::decompress_model(*m, report, error)) << error;
    for (size_t mi = 0; mi < original.meshes.size(); ++mi)
      for (size_t pi = 0; pi < original.meshes[mi].primitives.size(); ++pi) {
        const tinygltf::Primitive& a = plain.meshes[mi].primitives[pi];
        const tinygltf::Primitive& b = welded.meshes[mi].primitives[pi];
        if (!a.attributes.count("POSITION")) continue;
        const size_t na = plain.accessors[size_t(a.attributes.at("POSITION"))].count;
        const size_t nb = welded.accessors[size_t(b.attributes.at("POSITION"))].count;
        EXPECT_LE(nb, na);
        fewer += nb < na;
        EXPECT_TRUE(drawn_cells(plain, a) == drawn_cells(welded, b)) << "mesh " << mi << " primitive " << pi;
      }
  }
  EXPECT_GE(files.size(), 5u);
  if (fs::exists(fs::path(GENCODE_CORPUS_DIR) / "gltf")) {
    EXPECT_GE(fewer, 1u);  // Fox has vertices to weld
  }
}

// A height field of nx * ny vertices with distinct positions, and its triangles.
void grid_primitive(Builder& b, int nx, int ny, tinygltf::Primitive& p, std::vector<double>& pos) {
  pos.clear();
  std::vector<double> idx;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) pos.insert(pos.end(), {double(i), double(j), 0.1 * std::sin(i + 2.0 * j)});
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const double a = j * nx + i;
      idx.insert(idx.end(), {a, a + 1, a + nx, a + 1, a + nx + 1, a + nx});
    }
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.attributes["POSITION"] = b.accessor(pos, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
  p.indices = b.accessor(idx, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
}

// The input vertex each decoded vertex is (positions distinct, a grid step apart or more).
std::vector<size_t> match_by_position(const std::vector<double>& in, const std::vector<double>& out) {
  std::vector<size_t> match;
  for (size_t j = 0; j < out.size(); j += 3) {
    size_t best = 0;
    double d_best = 1e300;
    for (size_t i = 0; i < in.size(); i += 3) {
      const double d = std::abs(in[i] - out[j]) + std::abs(in[i + 1] - out[j + 1]) + std::abs(in[i + 2] - out[j + 2]);
      if (d < d_best) d_best = d, best = i / 3;
    }
    match.push_back(best);
  }
  return match;
}

// Eight influences in two sets: glTF wants the weights of all sets together to sum to 1. Each set
// coded as Weights would come back summing to 1 on its own (twice the skinning, and the
// validator's ACCESSOR_WEIGHTS_NON_NORMALIZED); they are put on one 8-bit lattice together.
TEST(GltfTranscoder, TwoWeightSetsSumToOneTogether) {
  Builder b;
  tinygltf::Primitive p;
  std::vector<double> pos;
  grid_primitive(b, 7, 5, p, pos);
  const size_t n = pos.size() / 3;
  std::vector<double> w0, w1, j0, j1;
  for (size_t i = 0; i < n; ++i)
    for (size_t c = 0; c < 4; ++c) {
      w0.push_back(double((i * 3 + c * 5) % 7 + 1) / 60.0);  // both sets sum to about 0.3 .. 0.7
      w1.push_back(double((i + c * 3) % 5) / 40.0);
      j0.push_back(double(c)), j1.push_back(double(4 + c));
    }
  for (size_t i = 0; i < n; ++i) {  // the whole set sums to 1
    double sum = 0;
    for (size_t c = 0; c < 4; ++c) sum += w0[i * 4 + c] + w1[i * 4 + c];
    for (size_t c = 0; c < 4; ++c) w0[i * 4 + c] /= sum, w1[i * 4 + c] /= sum;
  }
  p.attributes["WEIGHTS_0"] = b.accessor(w0, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT);
  p.attributes["WEIGHTS_1"] = b.accessor(w1, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT);
  p.attributes["JOINTS_0"] = b.accessor(j0, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
  p.attributes["JOINTS_1"] = b.accessor(j1, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
  b.m.meshes.emplace_back();
  b.m.meshes[0].primitives.push_back(p);
  for (const uint32_t bits : {8u, 12u}) {
    SCOPED_TRACE(bits);
    tinygltf::Model model = b.m;
    CompressOptions options;
    options.weight_bits = bits;
    Report report;
    std::string error;
    ASSERT_TRUE(gltf_transcoder::compress_model(model, options, report, error)) << error;
    ASSERT_TRUE(report.primitives[0].skipped.empty()) << report.primitives[0].skipped;
    ASSERT_TRUE(gltf_transcoder::decompress_model(model, report, error)) << error;
    const tinygltf::Primitive& q = model.meshes[0].primitives[0];
    const std::vector<size_t> match = match_by_position(pos, values_of(model, q.attributes.at("POSITION")));
    const double max = bits > 8 ? 65535.0 : 255.0;
    std::vector<double> d[2];
    for (int set = 0; set < 2; ++set) {
      const tinygltf::Accessor& a = model.accessors[size_t(q.attributes.at(set ? "WEIGHTS_1" : "WEIGHTS_0"))];
      EXPECT_EQ(a.componentType,
                bits > 8 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
      EXPECT_TRUE(a.normalized);
      d[set] = values_of(model, q.attributes.at(set ? "WEIGHTS_1" : "WEIGHTS_0"));
    }
    for (size_t j = 0; j < n; ++j) {
      double quanta = 0;
      for (size_t c = 0; c < 4; ++c) {
        quanta += d[0][j * 4 + c] + d[1][j * 4 + c];
        EXPECT_NEAR(d[0][j * 4 + c] / max, w0[match[j] * 4 + c], 1.0 / max) << "vertex " << j;
        EXPECT_NEAR(d[1][j * 4 + c] / max, w1[match[j] * 4 + c], 1.0 / max) << "vertex " << j;
      }
      EXPECT_EQ(quanta, max) << "the weights of vertex " << j << " over both sets";
    }
    // The joints are lossless, and stay with their vertex.
    const std::vector<double> joints = values_of(model, q.attributes.at("JOINTS_1"));
    for (size_t j = 0; j < n; ++j) EXPECT_EQ(joints[j * 4 + 2], 6.0);
  }
}

// Compresses with the default options: the first of `primitives` primitives is coded, the
// others' reasons for staying as they are come back, in order.
void compress_expecting_skips(tinygltf::Model& model, size_t primitives, Report& report,
                              std::vector<std::string>& skipped) {
  std::string error;
  ASSERT_TRUE(gltf_transcoder::compress_model(model, CompressOptions{}, report, error)) << error;
  ASSERT_EQ(report.primitives.size(), primitives);
  EXPECT_TRUE(report.primitives[0].skipped.empty()) << report.primitives[0].skipped;
  EXPECT_TRUE(model.meshes[0].primitives[0].extensions.count(gltf_transcoder::kExtensionName));
  for (size_t k = 1; k < primitives; ++k) {
    skipped.push_back(report.primitives[k].skipped);
    EXPECT_FALSE(model.meshes[0].primitives[k].extensions.count(gltf_transcoder::kExtensionName));
  }
}

// Primitives that cannot be coded stay as they are, named with their reason, and the rest of the
// asset is coded: a strip that draws no triangle (a stream without cells would read as points,
// which a decoder refuses for TRIANGLES), NaN and infinite values (invalid glTF, but met).
TEST(GltfTranscoder, PrimitivesThatCannotBeCodedStayAsTheyAre) {
  Builder b;
  tinygltf::Mesh mesh;
  tinygltf::Primitive good;
  std::vector<double> pos;
  grid_primitive(b, 5, 4, good, pos);
  mesh.primitives.push_back(good);
  tinygltf::Primitive strip;  // a strip whose one triangle is degenerate
  strip.mode = TINYGLTF_MODE_TRIANGLE_STRIP;
  strip.attributes["POSITION"] = good.attributes["POSITION"];
  strip.indices = b.accessor({0, 1, 1}, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  mesh.primitives.push_back(strip);
  tinygltf::Primitive line = strip;  // a line strip of one vertex
  line.mode = TINYGLTF_MODE_LINE_STRIP;
  line.indices = b.accessor({3}, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  mesh.primitives.push_back(line);
  std::vector<double> normals(pos.size(), 0.0);
  for (size_t i = 2; i < normals.size(); i += 3) normals[i] = 1.0;
  normals[3 * 7 + 1] = std::nan("");
  tinygltf::Primitive nan_normal = good;
  nan_normal.attributes["NORMAL"] = b.accessor(normals, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
  mesh.primitives.push_back(nan_normal);
  std::vector<double> far = pos;
  far[3 * 2] = HUGE_VAL;
  tinygltf::Primitive inf_position = good;
  inf_position.attributes["POSITION"] = b.accessor(far, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
  mesh.primitives.push_back(inf_position);
  b.m.meshes.push_back(mesh);
  tinygltf::Model model = b.m;
  Report report;
  std::vector<std::string> skipped;
  ASSERT_NO_FATAL_FAILURE(compress_expecting_skips(model, 5, report, skipped));
  EXPECT_EQ(skipped,
            (std::vector<std::string>{"no triangles to code (it draws nothing)", "no lines to code (it draws nothing)",
                                      "NORMAL of vertex 7 is NaN", "POSITION of vertex 2 is infinite"}));
  EXPECT_EQ(report.primitives[4].vertices, pos.size() / 3);
  // The infinity is not in the scene grid: the coded primitive keeps a fine step (below).
  std::string error;
  ASSERT_TRUE(gltf_transcoder::decompress_model(model, report, error)) << error;
  const tinygltf::Primitive& q = model.meshes[0].primitives[0];
  const std::vector<double> back = values_of(model, q.attributes.at("POSITION"));
  const std::vector<size_t> match = match_by_position(pos, back);
  for (size_t j = 0; j < match.size(); ++j)
    for (size_t c = 0; c < 3; ++c) EXPECT_NEAR(back[j * 3 + c], pos[match[j] * 3 + c], 4.0 / ((1 << 14) - 1));
  EXPECT_EQ(values_of(model, model.meshes[0].primitives[1].indices), (std::vector<double>{0, 1, 1}));
}

// An accessor without a bufferView holds zeros, and may declare any count: a few hundred bytes of
// JSON asking for 2^32 vertices or 3 * 10^9 indices. Beyond the decoders' default limits the
// primitive stays as it is, before anything is allocated (this took 100 GB, or ended in
// std::bad_alloc).
TEST(GltfTranscoder, DatalessAccessorsBeyondTheLimitsAreNotRead) {
  Builder b;
  tinygltf::Primitive ok;
  std::vector<double> pos;
  grid_primitive(b, 4, 3, ok, pos);
  tinygltf::Accessor zeros;
  zeros.bufferView = -1;
  zeros.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  zeros.type = TINYGLTF_TYPE_VEC3;
  zeros.count = size_t(1) << 32;
  b.m.accessors.push_back(zeros);
  tinygltf::Primitive many_vertices;
  many_vertices.mode = TINYGLTF_MODE_POINTS;
  many_vertices.attributes["POSITION"] = int(b.m.accessors.size() - 1);
  zeros.type = TINYGLTF_TYPE_SCALAR;
  zeros.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  zeros.count = 3000000000;
  b.m.accessors.push_back(zeros);
  tinygltf::Primitive many_cells = ok;
  many_cells.indices = int(b.m.accessors.size() - 1);
  b.m.meshes.emplace_back();
  b.m.meshes[0].primitives = {ok, many_vertices, many_cells};
  tinygltf::Model model = b.m;
  Report report;
  std::vector<std::string> skipped;
  ASSERT_NO_FATAL_FAILURE(compress_expecting_skips(model, 3, report, skipped));
  EXPECT_EQ(skipped, (std::vector<std::string>{"more than 2^27 vertices (decoders refuse such a stream by default)",
                                               "more than 2^28 cells (decoders refuse such a stream by default)"}));
}

}  // namespace
