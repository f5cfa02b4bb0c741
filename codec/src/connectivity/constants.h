// The connectivity stage's normative bounds (the spec's "Connectivity section" names each): the
// encoder and every decoder must use the same numbers, so they live in one place.
#pragma once

#include <cstdint>

namespace gencode {
namespace connectivity {

// Cells of 2 .. 17 vertices (cell dimension 1 .. 16, at most the ambient dimension).
constexpr uint32_t kMaxCellSize = 17;
// |range index| beyond this is corrupt.
constexpr int64_t kMaxRangeDelta = int64_t(1) << 20;
// Ranks in a range are below this: it bounds the decoder's work per cell. The encoder names an
// apex of a larger rank by its raw index instead.
constexpr uint32_t kMaxRank = 4096;
// The near list: the kNearCount valid candidates nearest to the face's barycentre, ordered by
// the prior. Most apexes are in it (first, for a good prior), and then cost neither range nor
// rank: only their place in the list.
constexpr uint32_t kNearCount = 8;
// The Delaunay prior's search visits at most this many vertices beyond the near list.
constexpr uint32_t kDelaunayVisits = 512;
// The Delaunay prior's models of the near list's first place: five by the gap between the first
// two entries' circumcentre heights, and one for lists without two entries beyond the face.
constexpr uint32_t kTieRows = 6;
// Range steps are in 2^-16 octaves (kOctave of them an octave), at most 2^20.
constexpr int64_t kOctave = int64_t(1) << 16;
constexpr uint32_t kMaxRangeStep = 1u << 20;

}  // namespace connectivity
}  // namespace gencode
