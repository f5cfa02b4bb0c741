// The file a writer fills. Writers append text to `text` and call spill() after each record:
// once the text holds kChunk bytes it goes to the file, so an output is never held whole (a
// binary PLY of 10^7 triangles is 170 MB) and the same buffer pages are written over rather
// than fresh ones touched. The output is an AtomicFile: it replaces the target at finish() only,
// so a writer that refuses or fails midway leaves no file behind.
#pragma once

#include <cstddef>
#include <string>

#include "atomic_file.h"

namespace gencode::io {

class ChunkedWriter {
 public:
  static constexpr size_t kChunk = size_t(1) << 18;
  explicit ChunkedWriter(std::string path) : file_(std::move(path)) { text.reserve(kChunk + 4096); }
  std::string text;
  void spill() {
    if (text.size() >= kChunk) flush();
  }
  // Writes what is left and closes the file; false (and `error`) when any step failed.
  bool finish(std::string& error);

 private:
  void flush();
  AtomicFile file_;
};

}  // namespace gencode::io
