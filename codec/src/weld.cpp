// The vertex weld (EncodeOptions::weld): one open-addressing hash table over the vertices' keys
// (grid point, then every attribute value's bits), so welding stays linear in the vertex count
// with no allocation per vertex.
#include "weld.h"

#include <cstring>

namespace gencode {

namespace {

uint64_t mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  return h * 0xFF51AFD7ED558CCDull;
}

struct VertexKeys {
  const MeshInput& mesh;
  const std::vector<uint32_t>& q;

  uint64_t hash(size_t v) const {
    uint64_t h = 0;
    for (uint32_t a = 0; a < mesh.dimension; ++a) h = mix(h, q[v * mesh.dimension + a]);
    for (const AttributeInput& in : mesh.attributes)
      for (uint32_t c = 0; c < in.components; ++c) {
        uint64_t bits;
        std::memcpy(&bits, in.values + v * in.components + c, sizeof bits);
        h = mix(h, bits);
      }
    return h;
  }
  bool equal(size_t u, size_t v) const {
    const size_t d = mesh.dimension;
    if (std::memcmp(&q[u * d], &q[v * d], d * sizeof(uint32_t)) != 0) return false;
    for (const AttributeInput& in : mesh.attributes)
      if (std::memcmp(in.values + u * in.components, in.values + v * in.components, in.components * sizeof(double)))
        return false;
    return true;
  }
};

}  // namespace

Status encode_welded(const MeshInput& mesh, const EncodeOptions& options, const Quantization& grid,
                     const std::vector<uint32_t>& grid_coords, EncodeResult& result) {
  const size_t n = mesh.vertex_count;
  constexpr uint32_t kNone = 0xFFFFFFFFu;
  // cls[v]: the first input vertex with v's key (the representative).
  std::vector<uint32_t> cls(n);
  {
    size_t slots = 16;
    while (slots < 2 * n) slots <<= 1;
    std::vector<uint32_t> table(slots, kNone);
    const VertexKeys keys{mesh, grid_coords};
    for (size_t v = 0; v < n; ++v) {
      size_t s = size_t(keys.hash(v)) & (slots - 1);
      while (table[s] != kNone && !keys.equal(table[s], v)) s = (s + 1) & (slots - 1);
      if (table[s] == kNone) table[s] = uint32_t(v);
      cls[v] = table[s];
    }
  }
  // A point set keeps every key; a mesh only the keys a cell uses.
  std::vector<uint8_t> used(n, mesh.cell_count == 0 ? 1 : 0);
  for (size_t i = 0; i < mesh.cell_count * mesh.cell_size; ++i) used[cls[mesh.cells[i]]] = 1;
  std::vector<uint32_t> welded_index(n, kNone), representative;
  for (size_t v = 0; v < n; ++v)
    if (cls[v] == v && used[v])
      welded_index[v] = uint32_t(representative.size()), representative.push_back(uint32_t(v));
  const size_t m = representative.size();

  MeshInput welded;
  welded.dimension = mesh.dimension;
  welded.vertex_count = m;
  welded.cell_size = mesh.cell_size;
  welded.cell_count = mesh.cell_count;
  std::vector<double> coords(m * mesh.dimension);
  for (size_t i = 0; i < m; ++i)
    std::memcpy(&coords[i * mesh.dimension], mesh.coords + size_t(representative[i]) * mesh.dimension,
                mesh.dimension * sizeof(double));
  welded.coords = coords.data();
  std::vector<uint32_t> cells(mesh.cell_count * mesh.cell_size);
  for (size_t i = 0; i < cells.size(); ++i) cells[i] = welded_index[cls[mesh.cells[i]]];
  welded.cells = cells.data();
  std::vector<std::vector<double>> values(mesh.attributes.size());
  for (size_t k = 0; k < mesh.attributes.size(); ++k) {
    const AttributeInput& in = mesh.attributes[k];
    values[k].resize(m * in.components);
    for (size_t i = 0; i < m; ++i)
      std::memcpy(&values[k][i * in.components], in.values + size_t(representative[i]) * in.components,
                  in.components * sizeof(double));
    welded.attributes.push_back(in);
    welded.attributes.back().values = values[k].data();
  }

  // The input's grid, so that the kept vertices decode exactly as they would unwelded.
  EncodeOptions inner = options;
  inner.weld = false;
  inner.grid_origin = grid.origin;
  inner.grid_step = grid.step;
  const Status st = encode(welded, inner, result);
  if (!st) return st;
  std::vector<uint32_t> decoded_index(m);
  for (size_t i = 0; i < m; ++i)
    decoded_index[result.order[i]] = uint32_t(i), result.order[i] = representative[result.order[i]];
  result.vertex_map.assign(n, kDroppedVertex);
  for (size_t v = 0; v < n; ++v)
    if (welded_index[cls[v]] != kNone) result.vertex_map[v] = decoded_index[welded_index[cls[v]]];
  return Status::success();
}

std::vector<uint32_t> cells_as_coded(const uint32_t* cells, size_t index_count, const EncodeResult& result) {
  std::vector<uint32_t> out(cells, cells + index_count);
  if (!result.vertex_map.empty())
    for (uint32_t& v : out) v = result.order[result.vertex_map[v]];
  return out;
}

}  // namespace gencode
