// Whole-file reading and the path helpers the formats share (extensions, the .node/.ele pair).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace gencode::io {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// Reads the whole file into `data`; false with a message naming the file otherwise.
bool read_file(const std::string& path, std::string& data, std::string& error);
bool read_file(const std::string& path, std::vector<uint8_t>& data, std::string& error);

bool file_exists(const std::string& path);

// Extension of the file name (not of a directory), without the dot, as spelled.
std::string_view extension_of(std::string_view path);

// The companion file (.node <-> .ele); an all-uppercase extension keeps its case.
std::string sibling(const std::string& path, const char* ext);

}  // namespace gencode::io
