// The encoder's independent parts go through EncodeOptions::parallel_for when the caller gave
// one (the glTF tool's thread pool), else run in turn here: the library itself starts no
// thread, so it builds and runs the same way without threads (the WebAssembly build).
#pragma once

#include <cstddef>
#include <functional>

#include "gencode.h"

namespace gencode {

inline void run_parts(const ParallelFor& parallel_for, size_t count, const std::function<void(size_t)>& part) {
  if (parallel_for && count > 1) {
    parallel_for(count, part);
    return;
  }
  for (size_t i = 0; i < count; ++i) part(i);
}

}  // namespace gencode
