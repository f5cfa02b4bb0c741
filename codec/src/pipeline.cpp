// The pipeline: the public API's implementation (gencode.h). Quantise, code the stages (the
// geometry: kdtree_coder; the cells: connectivity/; or both at once: mixed/; the attributes:
// attribute_coder), let the container (stream_format) frame their sections; and the reverse:
// the container's frame, each stage's own section header, each stage's decoding.
#include "gencode.h"

#include <algorithm>
#include <cmath>

#include "attribute_coder.h"
#include "attribute_traversal.h"
#include "connectivity/coder.h"
#include "dequantize.h"
#include "exact/int128.h"
#include "kdtree_coder.h"
#include "large_table.h"
#include "message.h"
#include "mixed/mixed_coder.h"
#include "parallel_for.h"
#include "stream_format.h"
#include "weld.h"

namespace gencode {

namespace {
// The first section byte names the geometry method, so that later methods fit the same type.
constexpr uint8_t kGeometryKdTree = 0;
}  // namespace

uint32_t range_step_for_base(double base) {
  if (!(base > 1.0) || !(base <= 256.0)) return 0;
  const double s = std::round(131072.0 * std::log2(base));
  return s >= 1.0 && s <= double(1u << 20) ? uint32_t(s) : 0;
}

Status encode_points(const double* coords, size_t vertex_count, uint32_t dimension, const EncodeOptions& options,
                     EncodeResult& result) {
  return encode_mesh(coords, vertex_count, dimension, 0, nullptr, 0, options, result);
}

Status encode_mesh(const double* coords, size_t vertex_count, uint32_t dimension, uint32_t cell_size,
                   const uint32_t* cells, size_t cell_count, const EncodeOptions& options, EncodeResult& result) {
  MeshInput mesh;
  mesh.coords = coords;
  mesh.vertex_count = vertex_count;
  mesh.dimension = dimension;
  mesh.cell_size = cell_size;
  mesh.cells = cells;
  mesh.cell_count = cell_count;
  return encode(mesh, options, result);
}

namespace {

// The classic method: every position by the kd-tree (kd_order and kd_bytes: that pass, done
// already), then the cells from the decoded geometry. decoded receives the grid points in
// decoded order; decoded_cells the cells as the decoder returns them (when want_cells).
void encode_classic(const Quantization& grid, const std::vector<uint32_t>& q, size_t vertex_count, uint32_t cell_size,
                    const uint32_t* cells, size_t cell_count, const EncodeOptions& options, bool want_cells,
                    std::vector<uint32_t>&& kd_order, std::vector<uint8_t>&& kd_bytes,
                    std::vector<SectionPayload>& sections, EncodeResult& result, std::vector<uint32_t>& decoded,
                    std::vector<uint32_t>& decoded_cells) {
  const uint32_t dimension = grid.dimension;
  const ConnectivityOptions& connectivity = options.connectivity;
  sections.assign(1, SectionPayload{uint32_t(SectionType::Geometry), std::move(kd_bytes)});
  result.order = std::move(kd_order);
  result.geometry_bytes = sections[0].bytes.size();
  // Later stages see what the decoder sees: grid points in decoded order.
  std::vector<uint32_t> decoded_index;
  if (cell_count > 0 || want_cells) {
    decoded.resize(vertex_count * dimension);
    decoded_index.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) {
      const uint32_t src = result.order[i];
      decoded_index[src] = uint32_t(i);
      std::copy(q.begin() + size_t(src) * dimension, q.begin() + size_t(src + 1) * dimension,
                decoded.begin() + i * dimension);
    }
  }
  if (cell_count > 0) {
    std::vector<uint32_t> renumbered(cell_count * cell_size);
    for (size_t i = 0; i < renumbered.size(); ++i) renumbered[i] = decoded_index[cells[i]];
    sections.push_back({uint32_t(SectionType::Connectivity), {}});
    // The attributes are predicted in the traversal of the cells in DECODING order: the
    // connectivity encoder reports it (what the decoder will output), when there are attributes.
    connectivity_encode(grid, decoded.data(), vertex_count, cell_size, renumbered.data(), cell_count, connectivity,
                        sections[1].bytes, !want_cells ? nullptr : &decoded_cells);
    result.connectivity_bytes = sections[1].bytes.size();
  }
  result.method = Method::Classic;
}

}  // namespace

Status encode(const MeshInput& mesh, const EncodeOptions& options, EncodeResult& result) {
  result = EncodeResult{};
  const double* coords = mesh.coords;
  const size_t vertex_count = mesh.vertex_count;
  const uint32_t dimension = mesh.dimension;
  const uint32_t cell_size = mesh.cell_size;
  const uint32_t* cells = mesh.cells;
  const size_t cell_count = mesh.cell_count;
  if (coords == nullptr && vertex_count > 0) return failure("null coordinates");
  if (cell_count > 0) {
    if (cells == nullptr) return failure("null cells");
    if (cell_size < 2 || cell_size > dimension + 1 || cell_size > connectivity::kMaxCellSize)
      return failure({"cells of ", cell_size, " vertices cannot be coded in dimension ", dimension,
                      " (2 .. dimension + 1, at most 17)"});
    if (cell_count > 0xFFFFFFFFull / cell_size) return failure("too many cells");
    for (size_t i = 0; i < cell_count * cell_size; ++i)
      if (cells[i] >= vertex_count)
        return failure({"cell ", i / cell_size, " refers to vertex ", cells[i], " of ", vertex_count});
  }
  const ConnectivityOptions& connectivity = options.connectivity;
  if (connectivity.range_precision > 2) return failure("range precision must be 0, 1 or 2");
  if (uint32_t(connectivity.range_kind) > 1) return failure("range kind must be 0 (distance) or 1 (circumradius)");
  if (connectivity.range_step > (1u << 20)) return failure({"range step ", connectivity.range_step, " exceeds 2^20"});
  if (uint32_t(connectivity.prior) > 4)
    return failure("prior must be 0 (distance), 1 (circumradius), 2 (aspect ratio), 3 (volume) or 4 (Delaunay)");
  if (uint32_t(options.method) > uint32_t(Method::Mixed)) return failure("method must be auto, classic or mixed");
  if (options.context_levels > 255) return failure({"context_levels ", options.context_levels, " exceeds 255"});
  Quantization grid;
  std::vector<uint32_t> q;
  Status st;
  if (options.grid_step > 0.0) {
    grid.dimension = dimension;
    grid.bits = options.bits;
    grid.origin = options.grid_origin;
    grid.step = options.grid_step;
    st = quantize_on_grid(coords, vertex_count, grid, q);
  } else {
    st = quantize(coords, vertex_count, dimension, options.bits, grid, q, options.binary32_grids);
  }
  if (!st) return st;
  for (size_t i = 0; i < mesh.attributes.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (mesh.attributes[i].id == mesh.attributes[j].id)
        return failure({"two attributes have the id ", mesh.attributes[i].id});
  if (mesh.attributes.size() + 2 > kMaxSections) return failure("too many attributes");
  for (const AttributeInput& in : mesh.attributes) {
    if (in.components < 1 || in.components > 16) return failure({"attribute ", in.id, ": components must be 1..16"});
    if (in.values == nullptr && vertex_count > 0) return failure({"attribute ", in.id, ": null values"});
    // Checked here, in input order, so that the message names the caller's vertex (the
    // attribute coder sees the values in decoded order).
    for (size_t i = 0; i < vertex_count * in.components; ++i)
      if (!std::isfinite(in.values[i]))
        return failure({"attribute ", in.id, ": vertex ", i / in.components, " has a ",
                        std::isnan(in.values[i]) ? "NaN" : "infinite", " value (component ", i % in.components, ")"});
  }
  if (options.weld) return encode_welded(mesh, options, grid, q, result);
  // Positions and cells: by the classic method (kd-tree, then the cells from the geometry),
  // the mixed method (one front for both), or both and the smaller.
  const bool mixed_possible = cell_count > 0 && mixed_supports(dimension, cell_size);
  const bool try_mixed = mixed_possible && options.method != Method::Classic;
  bool try_classic = !mixed_possible || options.method != Method::Mixed;
  std::vector<SectionPayload> sections, mixed_sections;
  std::vector<uint32_t> decoded, decoded_cells, mixed_order, mixed_cells;
  const bool want_cells = !mesh.attributes.empty();
  // The first passes of both methods read only the grid points, so they may run at once: the
  // mixed front, and the classic kd-tree. The classic stream is at least its kd-tree section:
  // when that alone is no smaller than the mixed section, the classic connectivity (its costly
  // part) is not coded at all.
  std::vector<uint32_t> kd_order;
  std::vector<uint8_t> kd_bytes;
  uint32_t mixed_minor = kVersionMinorMixed;
  if (try_mixed) mixed_sections.push_back({uint32_t(SectionType::Mixed), {}});
  run_parts(options.parallel_for, 2, [&](size_t part) {
    if (part == 0 && try_mixed)
      mixed_encode(grid, q.data(), vertex_count, cells, cell_count,
                   {options.axis_residuals, options.magnitude_contexts, options.surface_points},
                   mixed_sections[0].bytes, mixed_order, mixed_cells, mixed_minor);
    if (part == 1 && try_classic) {
      kd_bytes.assign(1, kGeometryKdTree);
      kdtree_encode(grid, q.data(), vertex_count, options.context_levels, kd_order, kd_bytes);
    }
  });
  if (try_classic && try_mixed && kd_bytes.size() >= mixed_sections[0].bytes.size()) try_classic = false;
  if (try_classic) {
    encode_classic(grid, q, vertex_count, cell_size, cells, cell_count, options, want_cells, std::move(kd_order),
                   std::move(kd_bytes), sections, result, decoded, decoded_cells);
  }
  size_t classic_bytes = 0;
  for (const SectionPayload& s : sections) classic_bytes += s.bytes.size();
  if (try_mixed && (!try_classic || mixed_sections[0].bytes.size() < classic_bytes)) {
    sections = std::move(mixed_sections);
    result.method = Method::Mixed;
    result.order = std::move(mixed_order);
    result.geometry_bytes = sections[0].bytes.size();
    result.connectivity_bytes = 0;
    decoded_cells = std::move(mixed_cells);
    decoded.assign(vertex_count * dimension, 0);
    for (size_t i = 0; i < vertex_count; ++i)
      std::copy(q.begin() + size_t(result.order[i]) * dimension, q.begin() + size_t(result.order[i] + 1) * dimension,
                decoded.begin() + i * dimension);
  }
  StreamLayout layout;
  if (result.method == Method::Mixed) layout.version_minor = mixed_minor;
  if (!mesh.attributes.empty()) {
    AttributeTopology topology;
    topology.build(vertex_count, cell_size, decoded_cells.data(), cell_count, decoded.data(), dimension);
    const AttributeContext ctx{&grid, decoded.data(), &topology};
    // Each attribute is its own section, coded from the shared context: all at once.
    const size_t count = mesh.attributes.size();
    std::vector<std::vector<uint8_t>> coded(count);
    std::vector<Status> statuses(count);
    std::vector<char> used_binary32(count, 0);
    run_parts(options.parallel_for, count, [&](size_t k) {
      const AttributeInput& in = mesh.attributes[k];
      std::vector<double> permuted(vertex_count * in.components);
      for (size_t i = 0; i < vertex_count; ++i)
        std::copy(in.values + size_t(result.order[i]) * in.components,
                  in.values + size_t(result.order[i] + 1) * in.components, permuted.begin() + i * in.components);
      bool binary32 = false;
      statuses[k] =
          encode_attribute(ctx, in, permuted.data(), options.binary32_grids, coded[k], binary32, options.parallel_for);
      used_binary32[k] = binary32;
    });
    for (size_t k = 0; k < count; ++k) {
      if (!statuses[k]) return statuses[k];
      if (used_binary32[k]) layout.version_minor = std::max(layout.version_minor, kVersionMinorBinary32Grid);
      result.attribute_bytes.push_back(coded[k].size());
      sections.push_back({uint32_t(SectionType::Attribute), std::move(coded[k])});
    }
  }
  layout.checksum = options.checksum;
  layout.binary32_grid = options.binary32_grids;
  write_stream(grid, vertex_count, sections, result.stream, layout);
  return Status::success();
}

namespace {

// Each stage reads its own sections' headers, once the container has framed the sections: the
// cells (from the connectivity or the mixed section) and the attributes, into the stream info.
Status read_stage_headers(const uint8_t* data, const Limits& limits, StreamInfo& info) {
  for (const SectionInfo& s : info.sections) {
    if (s.type != uint32_t(SectionType::Connectivity)) continue;
    ConnectivityHeader h;
    const Status st =
        connectivity_read_header(data + s.offset, size_t(s.size), info.grid.dimension, info.vertex_count, limits, h);
    if (!st) return st;
    info.cell_size = h.cell_size;
    info.cell_count = h.cell_count;
  }
  for (const SectionInfo& s : info.sections) {
    if (s.type != uint32_t(SectionType::Mixed)) continue;
    if (info.grid.dimension != 3) return failure("mixed section: the grid must have 3 dimensions");
    MixedHeader h;
    Status st = mixed_read_header(data + s.offset, size_t(s.size), info.vertex_count, limits, h);
    if (!st) return st;
    info.cell_size = h.cell_count > 0 ? h.cell_size : 0;
    info.cell_count = h.cell_count;
    info.surface_points = h.surface_points;
  }
  uint64_t attribute_bytes = 0;
  for (uint32_t i = 0; i < info.sections.size(); ++i) {
    const SectionInfo& s = info.sections[i];
    if (s.type != uint32_t(SectionType::Attribute)) continue;
    AttributeHeader h;
    Status st = parse_attribute_header(data + s.offset, size_t(s.size), info.cell_size, info.grid.dimension, h);
    if (!st) return failure({"section ", i, ": ", st.message});
    for (const AttributeInfo& other : info.attributes)
      if (other.id == h.info.id) return failure({"two attribute sections have the id ", h.info.id});
    h.info.section = i;
    // < 2^32 vertices x 16 components x 4 bytes: no overflow.
    h.info.output_bytes = info.vertex_count * h.info.components * component_type_size(h.info.type);
    attribute_bytes += h.info.output_bytes;
    if (attribute_bytes > limits.max_attribute_bytes)
      return failure(
          {"the attributes decode to more than the decoder's limit of ", limits.max_attribute_bytes, " bytes"});
    info.attributes.push_back(h.info);
  }
  return Status::success();
}

}  // namespace

Status read_stream_info(const uint8_t* data, size_t size, StreamInfo& info, const Limits& limits) {
  const Status st = parse_stream(data, size, limits, info);  // the container: header and section table
  if (!st) return st;
  return read_stage_headers(data, limits, info);
}

namespace {

void dequantize_all(const StreamInfo& info, const uint32_t* q, float* positions) {
  if (positions == nullptr) return;
  const uint32_t d = info.grid.dimension;
  for (size_t i = 0; i < info.vertex_count; ++i)
    for (uint32_t a = 0; a < d; ++a)
      positions[i * d + a] = float(dequantize_value(info.grid.origin[a], info.grid.step, q[i * d + a]));
}

const SectionInfo* find_section(const StreamInfo& info, SectionType type) {
  for (const SectionInfo& s : info.sections)
    if (s.type == uint32_t(type)) return &s;
  return nullptr;
}

// The mixed section: positions and cells together (cells may be null when unwanted).
Status decode_mixed(const StreamInfo& info, const uint8_t* data, const Limits& limits, uint32_t* q, float* positions,
                    uint32_t* cells) {
  const SectionInfo* mixed = find_section(info, SectionType::Mixed);
  Status st = mixed_decode(info.grid, info.vertex_count, data + mixed->offset, size_t(mixed->size), limits, q, cells);
  if (!st) return st;
  dequantize_all(info, q, positions);
  return Status::success();
}

Status decode_geometry(const StreamInfo& info, const uint8_t* data, const Limits& limits, uint32_t* q,
                       float* positions) {
  if (info.method == Method::Mixed) return decode_mixed(info, data, limits, q, positions, nullptr);
  const SectionInfo* geometry = find_section(info, SectionType::Geometry);
  const uint8_t* payload = data + geometry->offset;
  if (geometry->size < 1) return failure("empty geometry section");
  if (payload[0] != kGeometryKdTree) return failure({"unknown geometry method ", payload[0]});
  Status st = kdtree_decode(info.grid, info.vertex_count, payload + 1, size_t(geometry->size - 1), q);
  if (!st) return st;
  dequantize_all(info, q, positions);
  return Status::success();
}

Status decode_attributes(const StreamInfo& info, const uint8_t* data, const uint32_t* q, const uint32_t* cells,
                         uint32_t cell_size, size_t cell_count, const std::vector<void*>& attribute_outputs) {
  AttributeTopology topology;
  topology.build(info.vertex_count, cell_size, cells, cell_size ? cell_count : 0, q, info.grid.dimension);
  const AttributeContext ctx{&info.grid, q, &topology};
  for (size_t i = 0; i < info.attributes.size() && i < attribute_outputs.size(); ++i) {
    if (attribute_outputs[i] == nullptr) continue;
    const SectionInfo& s = info.sections[info.attributes[i].section];
    Status st = decode_attribute(ctx, data + s.offset, size_t(s.size), attribute_outputs[i]);
    if (!st) return st;
  }
  return Status::success();
}

Status decode_mixed_sections(const StreamInfo& info, const uint8_t* data, const Limits& limits, uint32_t* q,
                             float* positions, std::vector<uint32_t>* cells_out, uint32_t* cells_target,
                             const std::vector<void*>& attribute_outputs, bool attributes_wanted) {
  const size_t cell_values = size_t(info.cell_count) * info.cell_size;
  std::vector<uint32_t> own_cells;
  uint32_t* cells = cells_target;
  if (cells_out != nullptr) {
    resize_with_huge_pages(*cells_out, cell_values);
    cells = cells_out->data();
  } else if (cells == nullptr && attributes_wanted) {
    own_cells.resize(cell_values);
    cells = own_cells.data();
  }
  Status st = decode_mixed(info, data, limits, q, positions, cells);
  if (!st) {
    if (cells_out != nullptr) cells_out->clear();
    return st;
  }
  if (!attributes_wanted) return Status::success();
  return decode_attributes(info, data, q, cells, info.cell_size, size_t(info.cell_count), attribute_outputs);
}

// Every stage after the header: the outputs that are null are not wanted (the grid coordinates
// and the cells are still decoded into working memory when a later stage needs them).
Status decode_sections(const StreamInfo& info, const uint8_t* data, const Limits& limits, uint32_t* grid_coords,
                       float* positions, std::vector<uint32_t>* cells_out, uint32_t* cells_target,
                       const std::vector<void*>& attribute_outputs) {
  bool attributes_wanted = false;
  for (size_t i = 0; i < info.attributes.size() && i < attribute_outputs.size(); ++i)
    attributes_wanted = attributes_wanted || attribute_outputs[i] != nullptr;
  const bool cells_wanted = cells_out != nullptr || cells_target != nullptr || attributes_wanted;
  std::vector<uint32_t> own;
  uint32_t* q = grid_coords;
  if (q == nullptr) {
    own.resize(info.vertex_count * info.grid.dimension);
    q = own.data();
  }
  if (info.method == Method::Mixed)
    return decode_mixed_sections(info, data, limits, q, positions, cells_out, cells_target, attribute_outputs,
                                 attributes_wanted);
  Status st = decode_geometry(info, data, limits, q, positions);
  if (!st) return st;
  // The cells go straight into the caller's vector or buffer (the target is sized from the
  // header, which read_stream_info read), else into working memory for the attributes.
  std::vector<uint32_t> own_cells;
  const uint32_t* cells = nullptr;
  size_t cell_count = 0;
  uint32_t cell_size = 0;
  if (cells_wanted)
    for (const SectionInfo& s : info.sections)
      if (s.type == uint32_t(SectionType::Connectivity)) {
        const uint8_t* section = data + s.offset;
        if (cells_target != nullptr && cells_out == nullptr) {
          st = connectivity_decode(info.grid, q, info.vertex_count, section, size_t(s.size), limits, cell_size,
                                   cells_target, size_t(info.cell_count) * info.cell_size);
          cells = cells_target;
        } else {
          std::vector<uint32_t>& into = cells_out != nullptr ? *cells_out : own_cells;
          st = connectivity_decode(info.grid, q, info.vertex_count, section, size_t(s.size), limits, cell_size, into);
          cells = into.data();
        }
        if (!st) return st;
        cell_count = size_t(info.cell_count);
      }
  if (!attributes_wanted) return Status::success();
  return decode_attributes(info, data, q, cells, cell_size, cell_count, attribute_outputs);
}

}  // namespace

Status decode_points(const uint8_t* data, size_t size, uint32_t* grid_coords, float* positions, const Limits& limits) {
  StreamInfo info;
  Status st = read_stream_info(data, size, info, limits);
  if (!st) return st;
  std::vector<uint32_t> own;
  if (grid_coords == nullptr) {
    own.resize(info.vertex_count * info.grid.dimension);
    grid_coords = own.data();
  }
  return decode_geometry(info, data, limits, grid_coords, positions);
}

Status decode_into(const uint8_t* data, size_t size, const DecodeTargets& targets, const Limits& limits) {
  StreamInfo info;
  Status st = read_stream_info(data, size, info, limits);
  if (!st) return st;
  return decode_into(data, info, targets, limits);
}

Status decode_into(const uint8_t* data, const StreamInfo& info, const DecodeTargets& targets, const Limits& limits) {
  return decode_sections(info, data, limits, targets.grid_coords, targets.positions, nullptr, targets.cells,
                         targets.attribute_outputs);
}

Status decode(const uint8_t* data, size_t size, DecodedMesh& out, const Limits& limits) {
  out = DecodedMesh{};
  Status st = read_stream_info(data, size, out.info, limits);
  if (!st) return st;
  const size_t values = out.info.vertex_count * out.info.grid.dimension;
  resize_with_huge_pages(out.grid_coords, values);
  resize_with_huge_pages(out.positions, values);
  std::vector<void*> outputs;
  out.attributes.resize(out.info.attributes.size());
  for (size_t i = 0; i < out.attributes.size(); ++i) {
    out.attributes[i].resize(size_t(out.info.attributes[i].output_bytes));
    outputs.push_back(out.attributes[i].data());
  }
  std::vector<uint32_t>* cells = nullptr;
  for (const SectionInfo& s : out.info.sections)
    if (s.type == uint32_t(SectionType::Connectivity) || s.type == uint32_t(SectionType::Mixed)) cells = &out.cells;
  st = decode_sections(out.info, data, limits, out.grid_coords.data(), out.positions.data(), cells, nullptr, outputs);
  if (!st) return st;
  out.cell_size = out.info.cell_size;
  return Status::success();
}

namespace {
// Sorted vertices, then the parity of the sort (or, with a repeated vertex, the tuple itself
// and a marker 2): equal rows exactly for cells equal up to an even permutation.
void canonical_cell(const uint32_t* c, uint32_t size, uint32_t* out) {
  std::copy(c, c + size, out);
  uint32_t parity = 0;
  for (uint32_t i = 0; i < size; ++i)
    for (uint32_t j = 0; j + 1 < size - i; ++j)
      if (out[j] > out[j + 1]) std::swap(out[j], out[j + 1]), parity ^= 1;
  for (uint32_t j = 0; j + 1 < size; ++j)
    if (out[j] == out[j + 1]) {
      std::copy(c, c + size, out);
      out[size] = 2;
      return;
    }
  out[size] = parity;
}

std::vector<uint32_t> canonical_cells(const uint32_t* cells, size_t count, uint32_t size) {
  const uint32_t stride = size + 1;
  std::vector<uint32_t> rows(count * stride), order(count), sorted(count * stride);
  for (size_t c = 0; c < count; ++c) canonical_cell(cells + c * size, size, rows.data() + c * stride);
  for (size_t c = 0; c < count; ++c) order[c] = uint32_t(c);
  std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) {
    return std::lexicographical_compare(rows.begin() + size_t(x) * stride, rows.begin() + size_t(x + 1) * stride,
                                        rows.begin() + size_t(y) * stride, rows.begin() + size_t(y + 1) * stride);
  });
  for (size_t c = 0; c < count; ++c)
    std::copy(rows.begin() + size_t(order[c]) * stride, rows.begin() + size_t(order[c] + 1) * stride,
              sorted.begin() + c * stride);
  return sorted;
}

// Up to three vertices, a canonical row packs into one 128-bit integer: sorting those is a
// plain integer sort (the common case of triangle meshes, several times faster).
std::vector<u128> packed_canonical_cells(const uint32_t* cells, size_t count, uint32_t size) {
  std::vector<u128> rows(count);
  uint32_t row[4] = {0, 0, 0, 0};
  for (size_t c = 0; c < count; ++c) {
    canonical_cell(cells + c * size, size, row);
    rows[c] = u128(row[0]) << 96 | u128(row[1]) << 64 | u128(row[2]) << 32 | row[3];
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}
}  // namespace

bool same_oriented_cells(const uint32_t* a, const uint32_t* b, size_t cell_count, uint32_t cell_size) {
  if (cell_count == 0) return true;
  if (cell_size <= 3)
    return packed_canonical_cells(a, cell_count, cell_size) == packed_canonical_cells(b, cell_count, cell_size);
  return canonical_cells(a, cell_count, cell_size) == canonical_cells(b, cell_count, cell_size);
}

}  // namespace gencode
