#include "atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

namespace gencode::io {
namespace {

// "dir/.name.tmp-XXXXXX" for "dir/name": beside the target, so that the rename stays within
// one file system, and hidden, so that a half-written file is never taken for an output.
std::string temporary_pattern(const std::string& target) {
  const size_t slash = target.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string() : target.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? target : target.substr(slash + 1);
  return dir + "." + name + ".tmp-XXXXXX";
}

}  // namespace

AtomicFile::~AtomicFile() {
  if (committed_ || !opened_) return;
  file_.reset();
  std::remove(temp_.c_str());
}

bool AtomicFile::open() {
  std::string pattern = temporary_pattern(path_);
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) return ok_ = false, reason_ = std::string("cannot create: ") + std::strerror(errno), false;
  temp_ = name.data();
  opened_ = true;
  // mkstemp makes the file private (0600); an output gets the permissions a new file would.
  const mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  file_.reset(fdopen(fd, "wb"));
  if (!file_) {
    ::close(fd);
    return ok_ = false, reason_ = std::string("cannot create: ") + std::strerror(errno), false;
  }
  return true;
}

bool AtomicFile::write(const void* data, size_t size) {
  if (ok_ && !opened_) open();
  if (ok_ && size && std::fwrite(data, 1, size, file_.get()) != size)
    ok_ = false, reason_ = std::string("cannot write: ") + std::strerror(errno);
  return ok_;
}

bool AtomicFile::commit(std::string& error) {
  write(nullptr, 0);  // an empty output is still a file
  if (ok_ && std::fclose(file_.release()) != 0)
    ok_ = false, reason_ = std::string("cannot write: ") + std::strerror(errno);
  if (ok_ && std::rename(temp_.c_str(), path_.c_str()) != 0)
    ok_ = false, reason_ = std::string("cannot replace it: ") + std::strerror(errno);
  if (!ok_) return error = path_ + ": " + reason_, false;
  committed_ = true;
  return true;
}

bool write_file_atomically(const std::string& path, const void* data, size_t size, std::string& error) {
  AtomicFile file(path);
  file.write(data, size);
  return file.commit(error);
}

std::string temporary_folder_beside(const std::string& target, std::string& error) {
  std::string pattern = temporary_pattern(target);
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (!mkdtemp(name.data())) return error = target + ": cannot create: " + std::strerror(errno), std::string();
  return name.data();
}

}  // namespace gencode::io
