// The one dequantisation formula, inlined where the library loops over vertices. It lives in
// the library's own translation units because they are compiled with -ffp-contract=off: a
// caller's compiler could otherwise fuse the product and the sum into an FMA and round once.
#pragma once

#include <cstdint>

namespace gencode {

inline double dequantize_value(double origin, double step, uint32_t q) {
  const double scaled = double(q) * step;
  return origin + scaled;
}

}  // namespace gencode
