// Cell tuples: what both passes ask of a cell's vertex list.
#pragma once

#include <cstdint>

#include "connectivity/constants.h"

namespace gencode {
namespace connectivity {

// Parity of the permutation taking tuple a to tuple b (same distinct elements): 0 even.
inline uint32_t permutation_parity(const uint32_t* a, const uint32_t* b, uint32_t n) {
  uint32_t pos[kMaxCellSize];
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j)
      if (b[j] == a[i]) pos[i] = j;
  uint32_t inversions = 0;
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = i + 1; j < n; ++j) inversions += pos[i] > pos[j];
  return inversions & 1;
}

inline bool has_repeated_vertex(const uint32_t* cell, uint32_t size) {
  for (uint32_t i = 0; i < size; ++i)
    for (uint32_t j = i + 1; j < size; ++j)
      if (cell[i] == cell[j]) return true;
  return false;
}

}  // namespace connectivity
}  // namespace gencode
