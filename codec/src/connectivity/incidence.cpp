#include "connectivity/incidence.h"

#include <algorithm>

#include "connectivity/constants.h"
#include "connectivity/tuples.h"

namespace gencode {
namespace connectivity {

void build_incidence(const uint32_t* cells, size_t cell_count, uint32_t cell_size, Incidence& in) {
  const uint32_t k = cell_size - 1;
  for (uint32_t c = 0; c < cell_count; ++c)
    (has_repeated_vertex(cells + size_t(c) * cell_size, cell_size) ? in.irregular : in.regular).push_back(c);
  in.faces.reset(k, in.regular.size() * cell_size / 2 + 16);
  std::vector<uint32_t> face_of(in.regular.size() * cell_size);
  uint32_t face[kMaxCellSize], sorted[kMaxCellSize];
  for (size_t r = 0; r < in.regular.size(); ++r) {
    const uint32_t* cell = cells + size_t(in.regular[r]) * cell_size;
    for (uint32_t i = 0; i <= k; ++i) {
      for (uint32_t j = 0, o = 0; j <= k; ++j)
        if (j != i) face[o++] = cell[j];
      bool created;
      face_of[r * cell_size + i] = in.faces.find_or_insert(face, sorted, created);
    }
  }
  in.offsets.assign(in.faces.size() + 1, 0);
  in.incident.resize(face_of.size());
  for (uint32_t f : face_of) ++in.offsets[f + 1];
  for (size_t f = 0; f < in.faces.size(); ++f) {
    in.at_most_two &= in.offsets[f + 1] <= 2;
    in.offsets[f + 1] += in.offsets[f];
  }
  std::vector<uint32_t> fill(in.offsets.begin(), in.offsets.end() - 1);
  for (size_t e = 0; e < face_of.size(); ++e) in.incident[fill[face_of[e]]++] = uint32_t(e / cell_size);
  in.seed_order.resize(in.regular.size());
  for (size_t r = 0; r < in.regular.size(); ++r) {
    const uint32_t* cell = cells + size_t(in.regular[r]) * cell_size;
    in.seed_order[r] = {*std::min_element(cell, cell + cell_size), uint32_t(r)};
  }
  std::sort(in.seed_order.begin(), in.seed_order.end());
}

}  // namespace connectivity
}  // namespace gencode
