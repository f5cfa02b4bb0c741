// The encoder's view of the input cells (Algorithm 1's "for each cell incident to tau"): the
// regular cells (distinct vertices), the irregular rest, and for every face the regular cells
// that contain it; the seeds' order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "connectivity/face_table.h"

namespace gencode {
namespace connectivity {

struct Incidence {
  std::vector<uint32_t> regular, irregular;
  FaceTable faces;
  std::vector<uint32_t> offsets, incident;
  std::vector<std::pair<uint32_t, uint32_t>> seed_order;  // (smallest vertex, regular cell)
  bool at_most_two = true;                                // no face in more than two cells
};

// cells: cell_count * cell_size vertex indices.
void build_incidence(const uint32_t* cells, size_t cell_count, uint32_t cell_size, Incidence& in);

}  // namespace connectivity
}  // namespace gencode
