#include "chunked_writer.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace gencode::io {

bool ChunkedWriter::finish(std::string& error) {
  flush();
  if (file_) ok_ = (std::fclose(file_.release()) == 0) && ok_;  // fclose flushes: a full disk shows here
  if (!ok_) error = path_ + (opened_ ? ": cannot write: " : ": cannot create: ") + reason_;
  return ok_;
}

void ChunkedWriter::flush() {
  if (ok_ && !file_) {
    file_.reset(std::fopen(path_.c_str(), "wb"));
    opened_ = bool(file_);
    if (!file_) ok_ = false, reason_ = std::strerror(errno);
  }
  if (ok_ && std::fwrite(text.data(), 1, text.size(), file_.get()) != text.size())
    ok_ = false, reason_ = std::strerror(errno);
  text.clear();
}

}  // namespace gencode::io
