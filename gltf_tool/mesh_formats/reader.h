// What every reader shares: messages that name the file and the line (or element), one warning
// per ignored keyword, and header counts checked against the bytes that follow before anything
// is allocated for them (every file is untrusted).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_io.h"
#include "tokenizer.h"

namespace gencode::io {

// Polygon offsets and indices are uint32, so no count in any file may exceed this.
constexpr uint64_t kMaxCount = std::numeric_limits<uint32_t>::max();
// Distinct ignored keywords reported per file: a hostile file could otherwise make thousands.
constexpr size_t kMaxIgnoredKeywords = 16;

// Sets the message and gives false, so that a refusal fits one return statement.
inline bool refuse(std::string& message, std::string why) {
  message = std::move(why);
  return false;
}

struct Reader {
  const std::string& name;
  std::string& error;
  std::vector<std::string>* warnings;
  std::vector<std::string> ignored;  // keywords already warned about

  bool fail(size_t line, const std::string& message) {
    error = name + ":" + std::to_string(line) + ": " + message;
    return false;
  }
  bool fail(const std::string& message) {
    error = name + ": " + message;
    return false;
  }
  void warn(const std::string& message) {
    if (warnings) warnings->push_back(name + ": " + message);
  }
  // Warns once per keyword, so a file full of one unsupported statement gives one message.
  void warn_ignored(size_t line, std::string_view keyword, const char* what) {
    if (!warnings || ignored.size() >= kMaxIgnoredKeywords) return;
    for (const std::string& k : ignored)
      if (k == keyword) return;
    ignored.emplace_back(keyword);
    warnings->push_back(name + ":" + std::to_string(line) + ": ignored " + what + " '" + std::string(keyword) + "'");
  }
};

inline bool parse_failure(Reader& r, const Cursor& c, Parse status, const std::string& what) {
  switch (status) {
    case Parse::missing:
      return r.fail(c.line, c.p == c.end ? "file ends where " + what + " was expected" : "missing " + what);
    case Parse::not_finite: return r.fail(c.line, what + " '" + c.token() + "' is not finite");
    default: return r.fail(c.line, "'" + c.token() + "' is not a valid " + what);
  }
}

// A header count as an index-sized number.
// `value` is a reference because callers parse in the same call's arguments, whose order of
// evaluation is unspecified: only the body is sure to see the parsed value.
inline bool parse_count(Reader& r, Cursor& c, Parse status, const int64_t& value, const std::string& what,
                        uint64_t& count) {
  if (status != Parse::ok) return parse_failure(r, c, status, what);
  if (value < 0) return r.fail(c.line, what + " " + std::to_string(value) + " is negative");
  if (uint64_t(value) > kMaxCount) return r.fail(c.line, what + " " + std::to_string(value) + " is too large");
  count = uint64_t(value);
  return true;
}

// Text records need at least two bytes per number ("0 "), so a header may not promise more
// records than the bytes left can hold; this is what keeps reserve() honest.
inline bool check_room(Reader& r, const Cursor& c, uint64_t records, uint64_t numbers_per_record,
                       const std::string& what) {
  uint64_t room = uint64_t(c.remaining()) / 2 + 1;
  if (numbers_per_record && records > room / numbers_per_record)
    return r.fail(c.line, "header declares " + std::to_string(records) + " " + what + " but only " +
                              std::to_string(c.remaining()) + " bytes follow");
  return true;
}

inline bool push_polygon_end(Reader& r, size_t line, Mesh& m) {
  if (m.polygon_vertices.size() > kMaxCount) return r.fail(line, "too many polygon vertices");
  if (m.polygon_offsets.empty()) m.polygon_offsets.push_back(0);
  m.polygon_offsets.push_back(uint32_t(m.polygon_vertices.size()));
  return true;
}

}  // namespace gencode::io
