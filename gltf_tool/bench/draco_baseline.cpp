// Draco baseline: see draco_baseline.h.
//
// How the decoded geometry is checked against the input. Draco reorders points (kd-tree) and
// vertices (edgebreaker), so there is no index correspondence to compare by. Instead every point is
// given its cell on Draco's own quantisation grid: for the input, with Draco's quantiser and the
// grid parameters Draco derives from the very attribute it encodes (AttributeQuantizationTransform::
// ComputeParameters, i.e. per-axis float32 minimum and the largest bbox side), so the cell is the one
// Draco puts the point in; for the decoded positions, by rounding (p - min) / step, which is exact
// because they lie on the grid. Points are then paired by cell, and the reported error is the
// largest per-coordinate difference between a decoded position (as decoded, not recomputed) and the
// float64 input it is paired with. If a point finds no partner in its own cell (only possible if our
// cell differs from Draco's at a rounding tie) the 26 neighbouring cells are searched for the
// nearest free partner; a point with no partner there means Draco lost or moved it, which fails.
//  - Point clouds: the pairing is one-to-one (the decoded cloud must be a permutation).
//  - Meshes: Draco may weld, drop unreferenced and split non-manifold vertices, so the pairing is
//    "nearest in either direction": each decoded vertex to the nearest input vertex and each
//    referenced input vertex to the nearest decoded vertex. The triangles are compared as multisets
//    of cell triples (rotated to a canonical start, winding kept).
#include "draco_baseline.h"
#include "bench_clock.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <iterator>
#include <limits>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "draco/attributes/attribute_quantization_transform.h"
#include "draco/compression/config/compression_shared.h"
#include "draco/compression/decode.h"
#include "draco/compression/encode.h"
#include "draco/core/decoder_buffer.h"
#include "draco/core/encoder_buffer.h"
#include "draco/core/quantization_utils.h"
#include "draco/mesh/mesh.h"
#include "draco/point_cloud/point_cloud.h"
#include "draco/point_cloud/point_cloud_builder.h"

namespace gencode::baseline {
namespace {

double ms_since(double t0) { return gencode::bench::cpu_ms() - t0; }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

DracoResult fail(std::string msg) {
  DracoResult r;
  r.error = std::move(msg);
  return r;
}

// Checks shared by both entry points; returns an error message or "".
std::string check_common(const double* xyz, size_t n, int bits, int cl, int repeats) {
  if (xyz == nullptr || n == 0) return "no points";
  // Draco indexes points with uint32 and counts corners in int32 in places; stay well inside.
  if (n > static_cast<size_t>(std::numeric_limits<int32_t>::max() / 4)) return "too many points";
  // Draco's AttributeQuantizationTransform accepts 1..30 bits.
  if (bits < 1 || bits > 30) return "quantisation bits must be in 1..30";
  if (cl < 0 || cl > 10) return "compression level must be in 0..10";
  if (repeats < 1) return "repeats must be >= 1";
  const double fmax = std::numeric_limits<float>::max();
  for (size_t i = 0; i < 3 * n; ++i) {
    // NaN fails both comparisons; values beyond float range cannot be converted for Draco.
    if (!(std::fabs(xyz[i]) <= fmax)) return "non-finite or out-of-float-range coordinate";
  }
  return "";
}

std::vector<float> to_float(const double* xyz, size_t n) {
  std::vector<float> f(3 * n);
  for (size_t i = 0; i < 3 * n; ++i) f[i] = static_cast<float>(xyz[i]);
  return f;
}

// ---- Draco's quantisation grid and cell matching --------------------------------------------

struct Key {
  std::array<int32_t, 3> v;
  bool operator==(const Key& o) const { return v == o.v; }
  bool operator<(const Key& o) const { return v < o.v; }
};

struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (int32_t c : k.v) {
      h ^= static_cast<uint32_t>(c);
      h *= 0xFF51AFD7ED558CCDull;
      h ^= h >> 32;
    }
    return static_cast<size_t>(h);
  }
};

struct Grid {
  float min[3] = {0, 0, 0};
  float range = 0;
  double step = 0;  // range / (2^bits - 1): one quantisation step
  draco::Quantizer quantizer;
};

// The grid Draco itself uses when it quantises `att` with `bits` bits (same library call the
// encoder makes, so bbox, range and the range == 0 fallback all agree).
bool make_grid(const draco::PointAttribute& att, int bits, Grid* g, std::string* err) {
  draco::AttributeQuantizationTransform t;
  if (!t.ComputeParameters(att, bits)) {
    *err = "Draco could not compute quantisation parameters";
    return false;
  }
  for (int c = 0; c < 3; ++c) g->min[c] = t.min_value(c);
  g->range = t.range();
  if (!std::isfinite(g->range) || !(g->range > 0)) {
    *err = "coordinate range too large for float32 quantisation";
    return false;
  }
  const int32_t max_q = static_cast<int32_t>((uint32_t{1} << bits) - 1);
  g->quantizer.Init(g->range, max_q);
  g->step = static_cast<double>(g->range) / max_q;
  return true;
}

// The cell Draco assigns to an input position: same float arithmetic as
// AttributeQuantizationTransform (value - min, then Quantizer).
Key input_key(const Grid& g, const float* p) {
  Key k;
  for (int c = 0; c < 3; ++c) k.v[c] = g.quantizer.QuantizeFloat(p[c] - g.min[c]);
  return k;
}

// The cell of a decoded (dequantised) position. It sits on the grid up to float rounding, so
// rounding in double recovers the integer exactly.
Key decoded_key(const Grid& g, const float* p) {
  Key k;
  for (int c = 0; c < 3; ++c) {
    double q = std::round((static_cast<double>(p[c]) - g.min[c]) / g.step);
    q = std::min(std::max(q, -2e9), 2e9);  // only guards a corrupt decode against UB
    k.v[c] = static_cast<int32_t>(q);
  }
  return k;
}

double cheb_steps(const Grid& g, const float* decoded, const double* input) {
  double d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::fabs(static_cast<double>(decoded[c]) - input[c]));
  return d / g.step;
}

using CellMap = std::unordered_map<Key, std::vector<uint32_t>, KeyHash>;

// Nearest entry (Chebyshev, in steps) of `cells` in the 27 cells around `k` to the point `p`;
// `dist(idx)` gives the distance of entry idx. Returns false if all those cells are empty.
template <typename DistFn>
bool nearest_in_cells(const CellMap& cells, const Key& k, DistFn dist, uint32_t* best_idx, double* best_d,
                      Key* best_cell, size_t* best_slot) {
  bool found = false;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const Key c{{k.v[0] + dx, k.v[1] + dy, k.v[2] + dz}};
        const auto it = cells.find(c);
        if (it == cells.end()) continue;
        for (size_t s = 0; s < it->second.size(); ++s) {
          const double d = dist(it->second[s]);
          if (!found || d < *best_d) {
            found = true;
            *best_d = d;
            *best_idx = it->second[s];
            *best_cell = c;
            *best_slot = s;
          }
        }
      }
  return found;
}

// Positions of all points of a decoded geometry, as float32 xyz.
bool decoded_positions(const draco::PointCloud& pc, std::vector<float>* out, std::string* err) {
  const draco::PointAttribute* att = pc.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (att == nullptr || att->num_components() != 3) {
    *err = "decoded geometry has no 3-component position attribute";
    return false;
  }
  out->resize(3 * static_cast<size_t>(pc.num_points()));
  for (uint32_t i = 0; i < pc.num_points(); ++i) {
    if (!att->ConvertValue<float>(att->mapped_index(draco::PointIndex(i)), 3, &(*out)[3 * i])) {
      *err = "cannot read decoded positions";
      return false;
    }
  }
  return true;
}

// One-to-one pairing of input points and decoded points by cell; sets the max error.
bool match_points(const Grid& g, const double* xyz, const std::vector<float>& in_f, size_t n,
                  const std::vector<float>& dec, double* max_err, std::string* err) {
  const size_t m = dec.size() / 3;
  if (m != n) {
    *err = "decoded " + std::to_string(m) + " points, expected " + std::to_string(n);
    return false;
  }
  std::vector<std::pair<Key, uint32_t>> a(n), b(m);
  for (size_t i = 0; i < n; ++i) a[i] = {input_key(g, &in_f[3 * i]), static_cast<uint32_t>(i)};
  for (size_t j = 0; j < m; ++j) b[j] = {decoded_key(g, &dec[3 * j]), static_cast<uint32_t>(j)};
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());

  double worst = 0;
  std::vector<uint32_t> left_in;
  CellMap left_dec;
  size_t i = 0, j = 0;
  while (i < n || j < m) {
    if (j == m || (i < n && a[i].first < b[j].first)) {
      left_in.push_back(a[i++].second);
    } else if (i == n || b[j].first < a[i].first) {
      left_dec[b[j].first].push_back(b[j].second);
      ++j;
    } else {
      worst = std::max(worst, cheb_steps(g, &dec[3 * b[j].second], &xyz[3 * a[i].second]));
      ++i, ++j;
    }
  }
  // Leftovers: only rounding-tie disagreements should get here; pair each with the nearest free
  // decoded point next door.
  for (uint32_t pi : left_in) {
    const double* p = &xyz[3 * pi];
    uint32_t idx = 0;
    double d = 0;
    Key cell{};
    size_t slot = 0;
    const auto dist = [&](uint32_t q) { return cheb_steps(g, &dec[3 * q], p); };
    if (!nearest_in_cells(left_dec, input_key(g, &in_f[3 * pi]), dist, &idx, &d, &cell, &slot)) {
      *err = "input point " + std::to_string(pi) + " has no decoded point within one cell";
      return false;
    }
    worst = std::max(worst, d);
    std::vector<uint32_t>& v = left_dec[cell];
    v[slot] = v.back();
    v.pop_back();
  }
  *max_err = worst;
  return true;
}

// ---- encoding / decoding with timing ---------------------------------------------------------

draco::Status encode(draco::Encoder* e, const draco::PointCloud& g, draco::EncoderBuffer* b) {
  return e->EncodePointCloudToBuffer(g, b);
}
draco::Status encode(draco::Encoder* e, const draco::Mesh& g, draco::EncoderBuffer* b) {
  return e->EncodeMeshToBuffer(g, b);
}
draco::StatusOr<std::unique_ptr<draco::PointCloud>> decode(draco::Decoder* d, draco::DecoderBuffer* b,
                                                           const draco::PointCloud*) {
  return d->DecodePointCloudFromBuffer(b);
}
draco::StatusOr<std::unique_ptr<draco::Mesh>> decode(draco::Decoder* d, draco::DecoderBuffer* b, const draco::Mesh*) {
  return d->DecodeMeshFromBuffer(b);
}

// Encodes `geom` `repeats` times (timing only the Encode call, which is what draco_encoder's own
// "ms to encode" covers too) and decodes the stream `repeats` times; keeps the last decode.
// `method` < 0 leaves the method choice to Draco, as the CLI does.
template <typename Geometry>
bool run_codec(const Geometry& geom, int bits, int cl, int method, int repeats, DracoResult* r,
               std::unique_ptr<Geometry>* decoded) {
  std::vector<double> enc_ms, dec_ms;
  std::vector<char> stream;
  for (int k = 0; k < repeats; ++k) {
    draco::Encoder enc;
    enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
    enc.SetSpeedOptions(10 - cl, 10 - cl);
    if (method >= 0) enc.SetEncodingMethod(method);
    draco::EncoderBuffer buf;
    const double t0 = gencode::bench::cpu_ms();
    const draco::Status s = encode(&enc, geom, &buf);
    enc_ms.push_back(ms_since(t0));
    if (!s.ok()) {
      r->error = "Draco encode failed: " + s.error_msg_string();
      return false;
    }
    if (k == 0) {
      stream.assign(buf.data(), buf.data() + buf.size());
    } else if (buf.size() != stream.size() || std::memcmp(buf.data(), stream.data(), buf.size()) != 0) {
      // Draco is deterministic; a different stream would make the size and timings meaningless.
      r->error = "Draco produced different streams for the same input";
      return false;
    }
  }
  for (int k = 0; k < repeats; ++k) {
    draco::DecoderBuffer in;
    in.Init(stream.data(), stream.size());
    draco::Decoder dec;
    const double t0 = gencode::bench::cpu_ms();
    auto res = decode(&dec, &in, static_cast<const Geometry*>(nullptr));
    dec_ms.push_back(ms_since(t0));
    if (!res.ok()) {
      r->error = "Draco decode failed: " + res.status().error_msg_string();
      return false;
    }
    *decoded = std::move(res).value();
  }
  if (!*decoded) {
    r->error = "Draco decode returned no geometry";
    return false;
  }
  r->bytes = stream.size();
  r->encode_ms = median(enc_ms);
  r->decode_ms = median(dec_ms);
  return true;
}

DracoResult points_impl(const double* xyz, size_t n, int bits, int cl, int repeats) {
  std::string err = check_common(xyz, n, bits, cl, repeats);
  if (!err.empty()) return fail(err);
  const std::vector<float> f = to_float(xyz, n);

  // PointCloudBuilder without deduplication is what Draco's PLY reader produces for a file with
  // no faces, i.e. what `draco_encoder -point_cloud` encodes.
  draco::PointCloudBuilder builder;
  builder.Start(static_cast<uint32_t>(n));
  const int att_id = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  builder.SetAttributeValuesForAllPoints(att_id, f.data(), 3 * sizeof(float));
  std::unique_ptr<draco::PointCloud> pc = builder.Finalize(false);
  if (!pc) return fail("could not build Draco point cloud");

  Grid grid;
  if (!make_grid(*pc->attribute(att_id), bits, &grid, &err)) return fail(err);

  DracoResult r;
  std::unique_ptr<draco::PointCloud> decoded;
  if (!run_codec(*pc, bits, cl, draco::POINT_CLOUD_KD_TREE_ENCODING, repeats, &r, &decoded)) return r;
  r.decoded_points = decoded->num_points();

  std::vector<float> dec;
  if (!decoded_positions(*decoded, &dec, &err) || !match_points(grid, xyz, f, n, dec, &r.max_error_steps, &err)) {
    r.error = err;
    return r;
  }
  r.ok = true;
  return r;
}

// Canonical form of a triangle of cells: rotated so the smallest cell comes first (keeps winding).
std::array<Key, 3> canonical(const Key& a, const Key& b, const Key& c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

DracoResult mesh_impl(const double* xyz, size_t n, const uint32_t* tris, size_t nt, int bits, int cl, int repeats) {
  std::string err = check_common(xyz, n, bits, cl, repeats);
  if (!err.empty()) return fail(err);
  if (tris == nullptr || nt == 0) return fail("no triangles");
  if (nt > static_cast<size_t>(std::numeric_limits<int32_t>::max() / 4)) return fail("too many triangles");
  for (size_t k = 0; k < 3 * nt; ++k)
    if (tris[k] >= n) return fail("triangle vertex index out of range");
  const std::vector<float> f = to_float(xyz, n);

  // Built the way Draco's OBJ reader builds a mesh: one point per corner mapped to the vertex's
  // position value, then value deduplication (welds identical float32 positions) and point
  // deduplication (one point per distinct value; unreferenced positions get no point). That makes
  // the stream match `draco_encoder -i mesh.obj` for the same vertices and triangles.
  auto mesh = std::make_unique<draco::Mesh>();
  mesh->set_num_points(static_cast<uint32_t>(3 * nt));
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 3 * sizeof(float), 0);
  const int att_id = mesh->AddAttribute(ga, /*identity_mapping=*/false, static_cast<uint32_t>(n));
  draco::PointAttribute* att = mesh->attribute(att_id);
  for (size_t i = 0; i < n; ++i)
    att->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), &f[3 * i]);
  for (size_t k = 0; k < 3 * nt; ++k)
    att->SetPointMapEntry(draco::PointIndex(static_cast<uint32_t>(k)), draco::AttributeValueIndex(tris[k]));
  mesh->SetNumFaces(nt);
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t c = static_cast<uint32_t>(3 * t);
    mesh->SetFace(draco::FaceIndex(static_cast<uint32_t>(t)),
                  {{draco::PointIndex(c), draco::PointIndex(c + 1), draco::PointIndex(c + 2)}});
  }
  if (!mesh->DeduplicateAttributeValues()) return fail("Draco vertex deduplication failed");
  mesh->DeduplicatePointIds();
  att = mesh->attribute(att_id);  // re-fetch: the dedup calls may have replaced the attribute

  // The grid comes from the attribute as Draco will encode it (after welding; unreferenced
  // positions are still in it and so still count for the bbox, as in the CLI).
  Grid grid;
  if (!make_grid(*att, bits, &grid, &err)) return fail(err);

  DracoResult r;
  std::unique_ptr<draco::Mesh> decoded;
  if (!run_codec(*mesh, bits, cl, -1, repeats, &r, &decoded)) return r;
  r.decoded_points = decoded->num_points();
  r.decoded_faces = decoded->num_faces();

  std::vector<float> dec;
  if (!decoded_positions(*decoded, &dec, &err)) {
    r.error = err;
    return r;
  }
  const size_t m = dec.size() / 3;

  // Positions, both directions (see top of file).
  std::vector<char> referenced(n, 0);
  for (size_t k = 0; k < 3 * nt; ++k) referenced[tris[k]] = 1;
  CellMap in_cells, dec_cells;
  for (size_t i = 0; i < n; ++i)
    if (referenced[i]) in_cells[input_key(grid, &f[3 * i])].push_back(static_cast<uint32_t>(i));
  for (size_t j = 0; j < m; ++j) dec_cells[decoded_key(grid, &dec[3 * j])].push_back(static_cast<uint32_t>(j));
  double worst = 0;
  uint32_t idx = 0;
  double d = 0;
  Key cell{};
  size_t slot = 0;
  for (size_t j = 0; j < m; ++j) {
    const float* q = &dec[3 * j];
    const auto dist = [&](uint32_t i) { return cheb_steps(grid, q, &xyz[3 * i]); };
    if (!nearest_in_cells(in_cells, decoded_key(grid, q), dist, &idx, &d, &cell, &slot)) {
      r.error = "decoded vertex " + std::to_string(j) + " is not near any input vertex";
      return r;
    }
    worst = std::max(worst, d);
  }
  for (size_t i = 0; i < n; ++i) {
    if (!referenced[i]) continue;
    const double* p = &xyz[3 * i];
    const auto dist = [&](uint32_t j) { return cheb_steps(grid, &dec[3 * j], p); };
    if (!nearest_in_cells(dec_cells, input_key(grid, &f[3 * i]), dist, &idx, &d, &cell, &slot)) {
      r.error = "input vertex " + std::to_string(i) + " has no decoded vertex near it";
      return r;
    }
    worst = std::max(worst, d);
  }
  r.max_error_steps = worst;

  // Connectivity: the welded input's triangles against the decoded ones, as cell triples.
  // Triangles with a repeated point are left out on both sides: edgebreaker drops them, the
  // sequential coder (cl 0) keeps them, and they carry no surface either way.
  std::vector<std::array<Key, 3>> want, got;
  std::vector<float> tmp(3);
  const auto in_cell = [&](draco::PointIndex p) {
    att->ConvertValue<float>(att->mapped_index(p), 3, tmp.data());
    return input_key(grid, tmp.data());
  };
  for (uint32_t t = 0; t < mesh->num_faces(); ++t) {
    const draco::Mesh::Face& fc = mesh->face(draco::FaceIndex(t));
    if (fc[0] == fc[1] || fc[1] == fc[2] || fc[2] == fc[0]) continue;
    want.push_back(canonical(in_cell(fc[0]), in_cell(fc[1]), in_cell(fc[2])));
  }
  for (uint32_t t = 0; t < decoded->num_faces(); ++t) {
    const draco::Mesh::Face& fc = decoded->face(draco::FaceIndex(t));
    if (fc[0] == fc[1] || fc[1] == fc[2] || fc[2] == fc[0]) continue;
    Key k[3];
    for (int c = 0; c < 3; ++c) {
      if (fc[c].value() >= m) {
        r.error = "decoded triangle references a missing vertex";
        return r;
      }
      k[c] = decoded_key(grid, &dec[3 * fc[c].value()]);
    }
    got.push_back(canonical(k[0], k[1], k[2]));
  }
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  if (want != got) {
    std::vector<std::array<Key, 3>> diff;
    std::set_symmetric_difference(want.begin(), want.end(), got.begin(), got.end(), std::back_inserter(diff));
    r.error = "decoded triangles differ from the input (" + std::to_string(want.size()) + " expected, " +
              std::to_string(got.size()) + " decoded, " + std::to_string(diff.size()) + " unmatched)";
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace

// The public entry points only add the guarantee that nothing (bad_alloc in particular) escapes.
DracoResult draco_points(const double* xyz, size_t n, int bits, int cl, int repeats) {
  try {
    return points_impl(xyz, n, bits, cl, repeats);
  } catch (const std::exception& e) {
    return fail(std::string("exception: ") + e.what());
  } catch (...) {
    return fail("unknown exception");
  }
}

DracoResult draco_mesh(const double* xyz, size_t n, const uint32_t* triangles, size_t triangle_count, int bits, int cl,
                       int repeats) {
  try {
    return mesh_impl(xyz, n, triangles, triangle_count, bits, cl, repeats);
  } catch (const std::exception& e) {
    return fail(std::string("exception: ") + e.what());
  } catch (...) {
    return fail("unknown exception");
  }
}

}  // namespace gencode::baseline
