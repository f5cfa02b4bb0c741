// Public API of the codec: quantise, code the stages, assemble the stream; and the reverse.
#include "gencode.h"

#include <algorithm>

#include "connectivity_coder.h"
#include "dequantize.h"
#include "kdtree_coder.h"
#include "stream_format.h"

namespace gencode {

namespace {
// The first section byte names the geometry method, so that later methods fit the same type.
constexpr uint8_t kGeometryKdTree = 0;
}  // namespace

Status encode_points(const double* coords, size_t vertex_count, uint32_t dimension,
                     const EncodeOptions& options, EncodeResult& result) {
  return encode_mesh(coords, vertex_count, dimension, 0, nullptr, 0, options, result);
}

Status encode_mesh(const double* coords, size_t vertex_count, uint32_t dimension, uint32_t cell_size,
                   const uint32_t* cells, size_t cell_count, const EncodeOptions& options,
                   EncodeResult& result) {
  MeshInput mesh;
  mesh.coords = coords;
  mesh.vertex_count = vertex_count;
  mesh.dimension = dimension;
  mesh.cell_size = cell_size;
  mesh.cells = cells;
  mesh.cell_count = cell_count;
  return encode(mesh, options, result);
}

Status encode(const MeshInput& mesh, const EncodeOptions& options, EncodeResult& result) {
  result = EncodeResult{};
  const double* coords = mesh.coords;
  const size_t vertex_count = mesh.vertex_count;
  const uint32_t dimension = mesh.dimension;
  const uint32_t cell_size = mesh.cell_size;
  const uint32_t* cells = mesh.cells;
  const size_t cell_count = mesh.cell_count;
  if (coords == nullptr && vertex_count > 0) return Status::failure("null coordinates");
  if (cell_count > 0) {
    if (cells == nullptr) return Status::failure("null cells");
    if (cell_size < 2 || cell_size > dimension + 1 || cell_size > 17)
      return Status::failure("cells of " + std::to_string(cell_size) + " vertices cannot be coded in dimension " +
                             std::to_string(dimension) + " (2 .. dimension + 1, at most 17)");
    if (cell_count > 0xFFFFFFFFull / cell_size) return Status::failure("too many cells");
    for (size_t i = 0; i < cell_count * cell_size; ++i)
      if (cells[i] >= vertex_count)
        return Status::failure("cell " + std::to_string(i / cell_size) + " refers to vertex " +
                               std::to_string(cells[i]) + " of " + std::to_string(vertex_count));
  }
  if (options.range_precision > 2) return Status::failure("range precision must be 0, 1 or 2");
  if (options.prior > 1) return Status::failure("prior must be 0 (distance) or 1 (circumradius)");
  if (options.context_levels > 255)
    return Status::failure("context_levels " + std::to_string(options.context_levels) + " exceeds 255");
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
    st = quantize(coords, vertex_count, dimension, options.bits, grid, q);
  }
  if (!st) return st;
  if (!mesh.attributes.empty()) return Status::failure("attribute coding is not built yet");
  std::vector<SectionPayload> sections(1);
  sections[0].type = uint32_t(SectionType::Geometry);
  sections[0].bytes.push_back(kGeometryKdTree);
  kdtree_encode(grid, q.data(), vertex_count, options.context_levels, result.order, sections[0].bytes);
  result.geometry_bytes = sections[0].bytes.size();
  if (cell_count > 0) {
    // The connectivity stage sees what the decoder sees: grid points in decoded order.
    std::vector<uint32_t> decoded(vertex_count * dimension), decoded_index(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) {
      const uint32_t src = result.order[i];
      decoded_index[src] = uint32_t(i);
      std::copy(q.begin() + size_t(src) * dimension, q.begin() + size_t(src + 1) * dimension,
                decoded.begin() + i * dimension);
    }
    std::vector<uint32_t> renumbered(cell_count * cell_size);
    for (size_t i = 0; i < renumbered.size(); ++i) renumbered[i] = decoded_index[cells[i]];
    sections.push_back({uint32_t(SectionType::Connectivity), {}});
    connectivity_encode(grid, decoded.data(), vertex_count, cell_size, renumbered.data(), cell_count,
                        ConnectivityOptions{options.range_precision, options.prior}, sections[1].bytes);
    result.connectivity_bytes = sections[1].bytes.size();
  }
  write_stream(grid, vertex_count, sections, result.stream);
  return Status::success();
}

Status read_stream_info(const uint8_t* data, size_t size, StreamInfo& info, const Limits& limits) {
  return parse_stream(data, size, limits, info);
}

Status decode_points(const uint8_t* data, size_t size, uint32_t* grid_coords, float* positions,
                     const Limits& limits) {
  StreamInfo info;
  Status st = parse_stream(data, size, limits, info);
  if (!st) return st;
  const SectionInfo* geometry = nullptr;
  for (const SectionInfo& s : info.sections)
    if (s.type == uint32_t(SectionType::Geometry)) geometry = &s;
  const uint8_t* payload = data + geometry->offset;
  if (geometry->size < 1) return Status::failure("empty geometry section");
  if (payload[0] != kGeometryKdTree)
    return Status::failure("unknown geometry method " + std::to_string(payload[0]));
  const uint32_t d = info.grid.dimension;
  std::vector<uint32_t> own;
  uint32_t* q = grid_coords;
  if (q == nullptr) {
    own.resize(info.vertex_count * d);
    q = own.data();
  }
  st = kdtree_decode(info.grid, info.vertex_count, payload + 1, size_t(geometry->size - 1), q);
  if (!st) return st;
  if (positions != nullptr)
    for (size_t i = 0; i < info.vertex_count; ++i)
      for (uint32_t a = 0; a < d; ++a) positions[i * d + a] = float(dequantize_value(info.grid.origin[a], info.grid.step, q[i * d + a]));
  return Status::success();
}

Status decode(const uint8_t* data, size_t size, DecodedPoints& out, const Limits& limits) {
  out = DecodedPoints{};
  Status st = parse_stream(data, size, limits, out.info);
  if (!st) return st;
  const size_t values = out.info.vertex_count * out.info.grid.dimension;
  out.grid_coords.resize(values);
  out.positions.resize(values);
  st = decode_points(data, size, out.grid_coords.data(), out.positions.data(), limits);
  if (!st) return st;
  for (const SectionInfo& s : out.info.sections)
    if (s.type == uint32_t(SectionType::Connectivity)) {
      st = connectivity_decode(out.info.grid, out.grid_coords.data(), out.info.vertex_count, data + s.offset,
                               size_t(s.size), limits, out.cell_size, out.cells);
      if (!st) return st;
    }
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

using u128 = unsigned __int128;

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
