// Binary32 values inside binary64 ones: which doubles a 4-byte grid field can hold exactly, and
// the nearest such values below and above. Used by the grid choice (quantization.cpp) and by
// the writers of grid fields (stream_format.cpp, attribute_coder.cpp).
#pragma once

#include <cfloat>
#include <cmath>

namespace gencode {

// Finite and exactly a binary32 value (checked for range first: converting an out-of-range
// double to float is undefined).
inline bool fits_binary32(double v) {
  return std::isfinite(v) && std::fabs(v) <= double(FLT_MAX) && double(float(v)) == v;
}

// The largest binary32 value <= v, or NaN when there is none (|v| beyond FLT_MAX, NaN).
inline double binary32_at_or_below(double v) {
  if (!(std::fabs(v) <= double(FLT_MAX))) return NAN;
  float f = float(v);
  if (double(f) > v) f = std::nextafter(f, -INFINITY);
  return std::isfinite(f) ? double(f) : NAN;
}

// The smallest binary32 value >= v, or NaN when there is none.
inline double binary32_at_or_above(double v) {
  if (!(std::fabs(v) <= double(FLT_MAX))) return NAN;
  float f = float(v);
  if (double(f) < v) f = std::nextafter(f, INFINITY);
  return std::isfinite(f) ? double(f) : NAN;
}

}  // namespace gencode
