#include "files.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace gencode::io {

namespace {
// Text (std::string) and bytes (std::vector<uint8_t>) alike.
template <typename Bytes>
bool read_whole_file(const std::string& path, Bytes& data, std::string& error) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  data.clear();
  // The size from ftell is only a hint (it is wrong for pipes and for files that change), so
  // read until fread stops, probing one byte before growing to avoid zero-filling a second copy.
  if (std::fseek(f.get(), 0, SEEK_END) == 0) {
    long size = std::ftell(f.get());
    if (size > 0) data.resize(size_t(size));
    std::rewind(f.get());
  }
  size_t used = 0;
  for (;;) {
    if (used == data.size()) {
      int probe = std::fgetc(f.get());
      if (probe == EOF) break;
      data.resize(std::max<size_t>(4096, data.size() * 2));
      data[used++] = typename Bytes::value_type(probe);
    }
    size_t got = std::fread(&data[used], 1, data.size() - used, f.get());
    used += got;
    if (got == 0) break;
  }
  if (std::ferror(f.get())) {
    error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  data.resize(used);
  return true;
}
}  // namespace

bool read_file(const std::string& path, std::string& data, std::string& error) {
  return read_whole_file(path, data, error);
}

bool read_file(const std::string& path, std::vector<uint8_t>& data, std::string& error) {
  return read_whole_file(path, data, error);
}

bool file_exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string_view extension_of(std::string_view path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

std::string sibling(const std::string& path, const char* ext) {
  std::string_view old = extension_of(path);
  std::string result = path.substr(0, path.size() - old.size());
  bool upper = !old.empty() && std::all_of(old.begin(), old.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
  for (const char* e = ext; *e; ++e) result += upper ? char(*e - 'a' + 'A') : *e;
  return result;
}

}  // namespace gencode::io
