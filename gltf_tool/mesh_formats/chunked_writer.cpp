#include "chunked_writer.h"

namespace gencode::io {

bool ChunkedWriter::finish(std::string& error) {
  flush();
  return file_.commit(error);
}

void ChunkedWriter::flush() {
  file_.write(text.data(), text.size());
  text.clear();
}

}  // namespace gencode::io
