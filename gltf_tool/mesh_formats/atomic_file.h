// Writes that cannot lose data: every output of the tools (mesh files, streams, glTF and its
// buffers, reports) is written under a temporary name beside its target and renamed into place
// only once every write and the close have succeeded. A failure at any step, or an object that
// goes away without commit(), leaves the target as it was and no temporary behind; compressing
// a file onto itself replaces it only with a complete output.
#pragma once

#include <cstddef>
#include <string>

#include "files.h"

namespace gencode::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path) : path_(std::move(path)) {}
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Appends to the temporary, created at the first call; false once anything has failed.
  bool write(const void* data, size_t size);
  // Closes the temporary (checked: a full disk shows here) and renames it onto the target;
  // false with a message naming the target and the step that failed.
  bool commit(std::string& error);

 private:
  bool open();
  std::string path_, temp_, reason_;
  File file_;
  bool ok_ = true, opened_ = false, committed_ = false;
};

// The whole of `data` as the file `path`, that way.
bool write_file_atomically(const std::string& path, const void* data, size_t size, std::string& error);

// A temporary folder beside `target` (for writers that make several files, such as a .gltf
// and its buffers): empty, with the reason in `error`, when it cannot be made.
std::string temporary_folder_beside(const std::string& target, std::string& error);

}  // namespace gencode::io
