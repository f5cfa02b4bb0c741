#include "mesh_io.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <system_error>

namespace gencode::io {
namespace {

// Polygon offsets and indices are uint32, so no count in any file may exceed this.
constexpr uint64_t kMaxCount = std::numeric_limits<uint32_t>::max();
// Distinct ignored keywords reported per file: a hostile file could otherwise make thousands.
constexpr size_t kMaxIgnoredKeywords = 16;

// ---------------------------------------------------------------------------------------------
// Files

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

bool read_file(const std::string& path, std::string& data, std::string& error) {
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
      data[used++] = char(probe);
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

// A file being written. Writers append text to `text` and call spill() after each record: once
// the text holds kChunk bytes it goes to the file, so an output is never held whole (a binary
// PLY of 10^7 triangles is 170 MB) and the same buffer pages are written over (each new page
// costs a fault; the whole-file buffer was a sixth of the pages of a `gencode decode` of horse).
// The file is created at the first spill or at finish(): a writer that refuses before its first
// kChunk bytes leaves no file behind.
class Output {
 public:
  static constexpr size_t kChunk = size_t(1) << 18;
  explicit Output(std::string path) : path_(std::move(path)) { text.reserve(kChunk + 4096); }
  std::string text;
  void spill() {
    if (text.size() >= kChunk) flush();
  }
  // Writes what is left and closes the file; false (and `error`) when any step failed.
  bool finish(std::string& error) {
    flush();
    if (file_) ok_ = (std::fclose(file_.release()) == 0) && ok_;  // fclose flushes: a full disk shows here
    if (!ok_) error = path_ + (opened_ ? ": cannot write: " : ": cannot create: ") + reason_;
    return ok_;
  }

 private:
  void flush() {
    if (ok_ && !file_) {
      file_.reset(std::fopen(path_.c_str(), "wb"));
      opened_ = bool(file_);
      if (!file_) ok_ = false, reason_ = std::strerror(errno);
    }
    if (ok_ && std::fwrite(text.data(), 1, text.size(), file_.get()) != text.size())
      ok_ = false, reason_ = std::strerror(errno);
    text.clear();
  }
  std::string path_, reason_;
  File file_;
  bool ok_ = true, opened_ = false;
};

bool file_exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

// Sets the message and gives false, so that a refusal fits one return statement.
bool refuse(std::string& message, std::string why) {
  message = std::move(why);
  return false;
}

char lower(char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

// Extension of the file name (not of a directory), without the dot, as spelled.
std::string_view extension_of(std::string_view path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

// The companion file (.node <-> .ele); an all-uppercase extension keeps its case.
std::string sibling(const std::string& path, const char* ext) {
  std::string_view old = extension_of(path);
  std::string result = path.substr(0, path.size() - old.size());
  bool upper =
      !old.empty() && std::all_of(old.begin(), old.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
  for (const char* e = ext; *e; ++e) result += upper ? char(*e - 'a' + 'A') : *e;
  return result;
}

// ---------------------------------------------------------------------------------------------
// Messages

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
    warnings->push_back(name + ":" + std::to_string(line) + ": ignored " + what + " '" +
                        std::string(keyword) + "'");
  }
};

// ---------------------------------------------------------------------------------------------
// Text scanning

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool is_separator(char c) { return is_blank(c) || c == '\n' || c == '#'; }

struct Cursor {
  const char* p;
  const char* end;
  size_t line = 1;

  Cursor(std::string_view data) : p(data.data()), end(data.data() + data.size()) {}

  size_t remaining() const { return size_t(end - p); }
  void skip_blanks() {
    while (p < end && is_blank(*p)) ++p;
  }
  // End of the current record: newline, comment or end of data.
  bool at_line_end() {
    skip_blanks();
    return p == end || *p == '\n' || *p == '#';
  }
  void next_line() {
    if (p >= end) return;
    const void* nl = std::memchr(p, '\n', size_t(end - p));
    if (nl) {
      p = static_cast<const char*>(nl) + 1;
      ++line;
    } else {
      p = end;
    }
  }
  // Moves to the next token across lines and comments; false at the end of the data.
  bool next_token() {
    for (;;) {
      skip_blanks();
      if (p == end) return false;
      if (*p == '\n') {
        ++p;
        ++line;
      } else if (*p == '#') {
        next_line();
      } else {
        return true;
      }
    }
  }
  // Moves to the first line with content (skipping blank and comment lines); false at the end.
  bool next_record() {
    for (;;) {
      if (p >= end) return false;
      if (!at_line_end()) return true;
      next_line();
    }
  }
  std::string_view word() {
    const char* begin = p;
    while (p < end && !is_separator(*p)) ++p;
    return {begin, size_t(p - begin)};
  }
  // The token at p, for messages; the cursor does not move.
  std::string token() const {
    const char* q = p;
    while (q < end && !is_separator(*q) && q - p < 40) ++q;
    return std::string(p, size_t(q - p));
  }
};

enum class Parse { ok, missing, bad, not_finite };

// from_chars takes no leading '+', which some writers emit.
const char* skip_plus(const char* p, const char* end) {
  return (p + 1 < end && *p == '+' && p[1] != '-' && p[1] != '+') ? p + 1 : p;
}

// Reads a number from the current line.
Parse parse_double(Cursor& c, double& value) {
  if (c.at_line_end()) return Parse::missing;
  double v;
  auto r = std::from_chars(skip_plus(c.p, c.end), c.end, v);
  if (r.ec != std::errc() || (r.ptr != c.end && !is_separator(*r.ptr))) return Parse::bad;
  if (!std::isfinite(v)) return Parse::not_finite;
  c.p = r.ptr;
  value = v;
  return Parse::ok;
}

Parse parse_int(Cursor& c, int64_t& value) {
  if (c.at_line_end()) return Parse::missing;
  int64_t v;
  auto r = std::from_chars(skip_plus(c.p, c.end), c.end, v);
  if (r.ec != std::errc() || (r.ptr != c.end && !is_separator(*r.ptr))) return Parse::bad;
  c.p = r.ptr;
  value = v;
  return Parse::ok;
}

// Token-stream variants for formats whose records may span lines (Medit, PLY ascii, headers).
Parse next_double(Cursor& c, double& value) {
  if (!c.next_token()) return Parse::missing;
  return parse_double(c, value);
}
Parse next_int(Cursor& c, int64_t& value) {
  if (!c.next_token()) return Parse::missing;
  return parse_int(c, value);
}

bool parse_failure(Reader& r, const Cursor& c, Parse status, const std::string& what) {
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
bool parse_count(Reader& r, Cursor& c, Parse status, const int64_t& value, const std::string& what,
                 uint64_t& count) {
  if (status != Parse::ok) return parse_failure(r, c, status, what);
  if (value < 0) return r.fail(c.line, what + " " + std::to_string(value) + " is negative");
  if (uint64_t(value) > kMaxCount)
    return r.fail(c.line, what + " " + std::to_string(value) + " is too large");
  count = uint64_t(value);
  return true;
}

// Text records need at least two bytes per number ("0 "), so a header may not promise more
// records than the bytes left can hold; this is what keeps reserve() honest.
bool check_room(Reader& r, const Cursor& c, uint64_t records, uint64_t numbers_per_record,
                const std::string& what) {
  uint64_t room = uint64_t(c.remaining()) / 2 + 1;
  if (numbers_per_record && records > room / numbers_per_record)
    return r.fail(c.line, "header declares " + std::to_string(records) + " " + what + " but only " +
                              std::to_string(c.remaining()) + " bytes follow");
  return true;
}

bool push_polygon_end(Reader& r, size_t line, Mesh& m) {
  if (m.polygon_vertices.size() > kMaxCount) return r.fail(line, "too many polygon vertices");
  if (m.polygon_offsets.empty()) m.polygon_offsets.push_back(0);
  m.polygon_offsets.push_back(uint32_t(m.polygon_vertices.size()));
  return true;
}

// ---------------------------------------------------------------------------------------------
// OBJ

bool read_obj(std::string_view data, Reader& r, Mesh& m) {
  Cursor c(data);
  m.dimension = 3;
  // Positive indices may point forward (some writers emit faces first); the largest such index
  // is checked once all vertices are known.
  uint64_t forward_max = 0;
  size_t forward_line = 0;

  // Parses one `f`/`l` vertex reference (`i`, `i/t`, `i//n`, `i/t/n`) into a 0-based index.
  auto parse_ref = [&](uint32_t& index) -> bool {
    int64_t value;
    auto res = std::from_chars(skip_plus(c.p, c.end), c.end, value);
    const char* q = res.ptr;
    if (res.ec != std::errc() || (q != c.end && *q != '/' && !is_separator(*q)))
      return r.fail(c.line, "'" + c.token() + "' is not a valid vertex reference");
    uint64_t count = m.positions.size() / 3;
    uint64_t v;
    if (value > 0) {
      v = uint64_t(value) - 1;
      if (v >= kMaxCount) return r.fail(c.line, "vertex index " + std::to_string(value) + " is too large");
      if (v >= count && v >= forward_max) {
        forward_max = v;
        forward_line = c.line;
      }
    } else if (value < 0) {
      if (uint64_t(-(value + 1)) >= count)  // -(value+1) avoids negating INT64_MIN
        return r.fail(c.line,
                      "relative vertex index " + std::to_string(value) + " points before the first vertex");
      v = count - uint64_t(-(value + 1)) - 1;
    } else {
      return r.fail(c.line, "vertex index 0 (OBJ indices start at 1)");
    }
    while (q < c.end && !is_separator(*q)) ++q;  // texture and normal indices are not kept
    c.p = q;
    index = uint32_t(v);
    return true;
  };

  for (; c.p < c.end; c.next_line()) {
    if (c.at_line_end()) continue;
    const char* keyword_start = c.p;
    std::string_view keyword = c.word();
    if (keyword == "v") {
      for (int i = 0; i < 3; ++i) {
        double x;
        Parse s = parse_double(c, x);
        if (s != Parse::ok) return parse_failure(r, c, s, "vertex coordinate");
        m.positions.push_back(x);
      }
      // A 4th value (w) or vertex colours may follow; neither is kept.
    } else if (keyword == "f") {
      size_t first = m.polygon_vertices.size();
      while (!c.at_line_end()) {
        uint32_t v;
        if (!parse_ref(v)) return false;
        m.polygon_vertices.push_back(v);
      }
      size_t n = m.polygon_vertices.size() - first;
      if (n < 3) return r.fail(c.line, "face has " + std::to_string(n) + " vertices; at least 3 are needed");
      if (!push_polygon_end(r, c.line, m)) return false;
    } else if (keyword == "l") {
      size_t n = 0;
      uint32_t previous = 0;
      while (!c.at_line_end()) {
        uint32_t v;
        if (!parse_ref(v)) return false;
        if (n++ > 0) {
          m.edges.push_back(previous);
          m.edges.push_back(v);
        }
        previous = v;
      }
      if (n < 2) return r.fail(c.line, "line has " + std::to_string(n) + " vertices; at least 2 are needed");
    } else if (keyword == "vn" || keyword == "vt" || keyword == "vp" || keyword == "g" || keyword == "o" ||
               keyword == "s" || keyword == "usemtl" || keyword == "mtllib") {
      // Attributes and grouping: not part of the geometry this tool compresses.
    } else {
      r.warn_ignored(c.line, std::string_view(keyword_start, keyword.size()), "statement");
    }
  }
  uint64_t count = m.positions.size() / 3;
  if (forward_line && forward_max >= count)
    return r.fail(forward_line, "vertex index " + std::to_string(forward_max + 1) +
                                    " is out of range: the file has " + std::to_string(count) + " vertices");
  return true;
}

// ---------------------------------------------------------------------------------------------
// OFF

bool read_off(std::string_view data, Reader& r, Mesh& m) {
  Cursor c(data);
  if (!c.next_token()) return r.fail(1, "empty file");
  uint32_t dimension = 3;
  Cursor peek_keyword = c;
  std::string_view keyword = peek_keyword.word();
  bool has_keyword = keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF";
  // Some writers leave the keyword out and start with the counts.
  if (!has_keyword && !(keyword[0] >= '0' && keyword[0] <= '9'))
    return r.fail(c.line, "not an OFF file: '" + std::string(keyword) + "'");
  if (has_keyword) {
    c = peek_keyword;
    // Geomview's [ST][C][N][4][n]OFF: only 4 and n change what is stored per vertex.
    std::string_view prefix = keyword.substr(0, keyword.size() - 3);
    if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
    if (!prefix.empty() && prefix[0] == 'C') prefix.remove_prefix(1);
    if (!prefix.empty() && prefix[0] == 'N') prefix.remove_prefix(1);
    bool homogeneous = !prefix.empty() && prefix[0] == '4';
    if (homogeneous) prefix.remove_prefix(1);
    bool any_dimension = !prefix.empty() && prefix[0] == 'n';
    if (any_dimension) prefix.remove_prefix(1);
    if (!prefix.empty()) return r.fail(c.line, "unknown OFF keyword '" + std::string(keyword) + "'");
    if (!c.at_line_end()) {
      Cursor peek = c;
      if (peek.word() == "BINARY") return r.fail(c.line, "binary OFF is not supported");
    }
    if (any_dimension) {
      int64_t d;
      Parse s = next_int(c, d);
      if (s != Parse::ok) return parse_failure(r, c, s, "dimension");
      if (d < 1 || d > int64_t(kMaxDimension))
        return r.fail(c.line,
                      "dimension " + std::to_string(d) + " is not in 1.." + std::to_string(kMaxDimension));
      dimension = uint32_t(d);
    }
    if (homogeneous) ++dimension;
    if (dimension > kMaxDimension)
      return r.fail(c.line, "dimension " + std::to_string(dimension) + " is more than " +
                                std::to_string(kMaxDimension));
  }
  int64_t value;
  uint64_t vertex_count, face_count;
  if (!parse_count(r, c, next_int(c, value), value, "vertex count", vertex_count)) return false;
  if (!parse_count(r, c, next_int(c, value), value, "face count", face_count)) return false;
  if (!c.at_line_end()) {  // the edge count is optional and unused
    Parse s = parse_int(c, value);
    if (s != Parse::ok) return parse_failure(r, c, s, "edge count");
  }
  c.next_line();
  if (!check_room(r, c, vertex_count, dimension, "vertices") || !check_room(r, c, face_count, 4, "faces"))
    return false;
  m.dimension = dimension;
  m.positions.reserve(vertex_count * dimension);
  for (uint64_t i = 0; i < vertex_count; ++i, c.next_line()) {
    if (!c.next_record())
      return r.fail(c.line, "file ends after " + std::to_string(i) + " of " + std::to_string(vertex_count) +
                                " vertices");
    for (uint32_t k = 0; k < dimension; ++k) {
      double x;
      Parse s = parse_double(c, x);
      if (s != Parse::ok) return parse_failure(r, c, s, "vertex coordinate");
      m.positions.push_back(x);
    }
  }
  if (face_count) {
    m.polygon_offsets.reserve(face_count + 1);
    m.polygon_vertices.reserve(face_count * 3);
  }
  for (uint64_t i = 0; i < face_count; ++i, c.next_line()) {
    if (!c.next_record())
      return r.fail(c.line,
                    "file ends after " + std::to_string(i) + " of " + std::to_string(face_count) + " faces");
    uint64_t n;
    if (!parse_count(r, c, parse_int(c, value), value, "face size", n)) return false;
    if (n < 3) return r.fail(c.line, "face has " + std::to_string(n) + " vertices; at least 3 are needed");
    for (uint64_t k = 0; k < n; ++k) {
      Parse s = parse_int(c, value);
      if (s != Parse::ok) return parse_failure(r, c, s, "vertex index");
      if (value < 0 || uint64_t(value) >= vertex_count)
        return r.fail(c.line, "vertex index " + std::to_string(value) + " is out of range: the file has " +
                                  std::to_string(vertex_count) + " vertices");
      m.polygon_vertices.push_back(uint32_t(value));
    }
    // Anything after the indices is a face colour.
    if (!push_polygon_end(r, c.line, m)) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyType : uint8_t { none, i8, u8, i16, u16, i32, u32, f32, f64 };

PlyType ply_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::i8;
  if (s == "uchar" || s == "uint8") return PlyType::u8;
  if (s == "short" || s == "int16") return PlyType::i16;
  if (s == "ushort" || s == "uint16") return PlyType::u16;
  if (s == "int" || s == "int32") return PlyType::i32;
  if (s == "uint" || s == "uint32") return PlyType::u32;
  if (s == "float" || s == "float32") return PlyType::f32;
  if (s == "double" || s == "float64") return PlyType::f64;
  return PlyType::none;
}

size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8: return 1;
    case PlyType::i16:
    case PlyType::u16: return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32: return 4;
    case PlyType::f64: return 8;
    default: return 0;
  }
}

bool ply_is_integer(PlyType t) { return t != PlyType::none && t != PlyType::f32 && t != PlyType::f64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::none;        // the value type (of the items, for a list)
  PlyType count_type = PlyType::none;  // none for a scalar
  int slot = -1;                       // what the value is for (see PlyRole), -1 = skipped
};

enum class PlyRole { skip, vertex, face, edge };

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  PlyRole role = PlyRole::skip;
  size_t line = 0;
};

bool host_is_big_endian() {
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

template <typename T>
T load(const unsigned char* p, bool swap) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

struct BinarySource {
  const unsigned char* p;
  const unsigned char* begin;
  const unsigned char* end;
  bool swap;

  std::string where() const { return " (byte " + std::to_string(p - begin) + ")"; }
  size_t remaining() const { return size_t(end - p); }

  double value(PlyType t) {
    switch (t) {
      case PlyType::i8: return load<int8_t>(p, swap);
      case PlyType::u8: return load<uint8_t>(p, swap);
      case PlyType::i16: return load<int16_t>(p, swap);
      case PlyType::u16: return load<uint16_t>(p, swap);
      case PlyType::i32: return load<int32_t>(p, swap);
      case PlyType::u32: return load<uint32_t>(p, swap);
      case PlyType::f32: return load<float>(p, swap);
      default: return load<double>(p, swap);
    }
  }
  Parse scalar(PlyType t, double& v) {
    size_t n = ply_size(t);
    if (remaining() < n) return Parse::missing;
    v = value(t);
    p += n;
    return std::isfinite(v) ? Parse::ok : Parse::not_finite;
  }
  // Integer types only (the header is checked for that), all of which a double holds exactly.
  Parse integer(PlyType t, int64_t& v) {
    double d;
    Parse s = scalar(t, d);
    v = int64_t(d);
    return s;
  }
  Parse skip(PlyType t, uint64_t n) {
    uint64_t size = ply_size(t);
    if (n > remaining() / size) return Parse::missing;
    p += n * size;
    return Parse::ok;
  }
};

struct AsciiSource {
  Cursor c;

  std::string where() const { return " (line " + std::to_string(c.line) + ")"; }
  size_t remaining() const { return c.remaining(); }

  Parse scalar(PlyType, double& v) { return next_double(c, v); }
  Parse integer(PlyType, int64_t& v) { return next_int(c, v); }
  Parse skip(PlyType, uint64_t n) {
    for (uint64_t i = 0; i < n; ++i) {
      if (!c.next_token()) return Parse::missing;
      c.word();
    }
    return Parse::ok;
  }
};

template <typename Source>
bool read_ply_body(Source& src, std::vector<PlyElement>& elements, Reader& r, Mesh& m) {
  for (const PlyElement& e : elements) {
    auto fail = [&](uint64_t i, const std::string& message) {
      return r.fail(e.name + " " + std::to_string(i) + src.where() + ": " + message);
    };
    auto failure = [&](uint64_t i, Parse s, const char* what) {
      if (s == Parse::missing) return fail(i, std::string("data ends where ") + what + " was expected");
      if (s == Parse::not_finite) return fail(i, std::string(what) + " is not finite");
      return fail(i, std::string(what) + " is not a number");
    };
    if (e.properties.empty()) continue;  // nothing stored, however large the count
    if (e.role == PlyRole::vertex) m.positions.reserve(e.count * 3);
    if (e.role == PlyRole::face) {
      m.polygon_offsets.reserve(e.count + 1);
      m.polygon_vertices.reserve(e.count * 3);
    }
    if (e.role == PlyRole::edge) m.edges.reserve(e.count * 2);
    for (uint64_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      int64_t ends[2] = {0, 0};
      for (const PlyProperty& prop : e.properties) {
        if (prop.count_type == PlyType::none) {
          if (prop.slot < 0) {
            Parse s = src.skip(prop.type, 1);
            if (s != Parse::ok) return failure(i, s, "property value");
          } else if (e.role == PlyRole::vertex) {
            Parse s = src.scalar(prop.type, xyz[prop.slot]);
            if (s != Parse::ok) return failure(i, s, "coordinate");
          } else {
            Parse s = src.integer(prop.type, ends[prop.slot]);
            if (s != Parse::ok) return failure(i, s, "vertex index");
          }
          continue;
        }
        int64_t n;
        Parse s = src.integer(prop.count_type, n);
        if (s != Parse::ok) return failure(i, s, "list count");
        if (n < 0) return fail(i, "list count " + std::to_string(n) + " is negative");
        if (prop.slot < 0) {
          s = src.skip(prop.type, uint64_t(n));
          if (s != Parse::ok) return failure(i, s, "list item");
          continue;
        }
        if (n < 3) return fail(i, "face has " + std::to_string(n) + " vertices; at least 3 are needed");
        for (int64_t k = 0; k < n; ++k) {
          int64_t v;
          s = src.integer(prop.type, v);
          if (s != Parse::ok) return failure(i, s, "vertex index");
          if (v < 0 || uint64_t(v) >= kMaxCount)
            return fail(i, "vertex index " + std::to_string(v) + " is out of range");
          m.polygon_vertices.push_back(uint32_t(v));
        }
        if (m.polygon_vertices.size() > kMaxCount) return fail(i, "too many polygon vertices");
        if (m.polygon_offsets.empty()) m.polygon_offsets.push_back(0);
        m.polygon_offsets.push_back(uint32_t(m.polygon_vertices.size()));
      }
      if (e.role == PlyRole::vertex) {
        m.positions.insert(m.positions.end(), xyz, xyz + 3);
      } else if (e.role == PlyRole::edge) {
        for (int64_t v : ends) {
          if (v < 0 || uint64_t(v) >= kMaxCount)
            return fail(i, "vertex index " + std::to_string(v) + " is out of range");
          m.edges.push_back(uint32_t(v));
        }
      }
    }
  }
  return true;
}

bool read_ply(std::string_view data, Reader& r, Mesh& m) {
  Cursor c(data);
  // Header lines are few and short: splitting each into words is not a cost worth avoiding.
  auto header_line = [&](std::vector<std::string_view>& words) -> bool {
    if (c.p >= c.end) return false;
    const char* begin = c.p;
    const void* nl = std::memchr(c.p, '\n', c.remaining());
    const char* stop = nl ? static_cast<const char*>(nl) : c.end;
    c.p = nl ? stop + 1 : c.end;
    words.clear();
    for (const char* q = begin; q < stop;) {
      while (q < stop && is_blank(*q)) ++q;
      const char* w = q;
      while (q < stop && !is_blank(*q)) ++q;
      if (q > w) words.emplace_back(w, size_t(q - w));
    }
    return true;
  };
  std::vector<std::string_view> words;
  if (!header_line(words) || words.size() != 1 || words[0] != "ply")
    return r.fail(1, "not a PLY file (no 'ply' magic)");
  enum { ascii, little, big, unknown } format = unknown;
  std::vector<PlyElement> elements;
  bool ended = false;
  for (size_t line = 2; !ended; ++line) {
    if (!header_line(words)) return r.fail(line, "file ends inside the header (no end_header)");
    c.line = line + 1;
    if (words.empty()) continue;
    std::string_view key = words[0];
    if (key == "format") {
      if (words.size() < 2) return r.fail(line, "format line without a format");
      if (words[1] == "ascii")
        format = ascii;
      else if (words[1] == "binary_little_endian")
        format = little;
      else if (words[1] == "binary_big_endian")
        format = big;
      else
        return r.fail(line, "unknown format '" + std::string(words[1]) + "'");
    } else if (key == "comment" || key == "obj_info") {
    } else if (key == "element") {
      if (words.size() != 3) return r.fail(line, "expected 'element <name> <count>'");
      PlyElement e;
      e.name = std::string(words[1]);
      e.line = line;
      auto res = std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
      if (res.ec != std::errc() || res.ptr != words[2].data() + words[2].size())
        return r.fail(line, "'" + std::string(words[2]) + "' is not a valid element count");
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) return r.fail(line, "property before any element");
      PlyProperty prop;
      if (words.size() == 5 && words[1] == "list") {
        prop.count_type = ply_type(words[2]);
        prop.type = ply_type(words[3]);
        prop.name = std::string(words[4]);
        if (!ply_is_integer(prop.count_type))
          return r.fail(line, "list count type '" + std::string(words[2]) + "' is not an integer type");
        if (prop.type == PlyType::none) return r.fail(line, "unknown type '" + std::string(words[3]) + "'");
      } else if (words.size() == 3) {
        prop.type = ply_type(words[1]);
        prop.name = std::string(words[2]);
        if (prop.type == PlyType::none) return r.fail(line, "unknown type '" + std::string(words[1]) + "'");
      } else {
        return r.fail(line,
                      "expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      elements.back().properties.push_back(std::move(prop));
    } else if (key == "end_header") {
      ended = true;
    } else {
      r.warn_ignored(line, key, "header line");
    }
  }
  if (format == unknown) return r.fail("no format line in the header");

  // Decide what each element is for; everything else is skipped.
  PlyElement* vertex = nullptr;
  PlyElement* face = nullptr;
  PlyElement* edge = nullptr;
  for (PlyElement& e : elements) {
    auto find = [&](const char* name) -> PlyProperty* {
      for (PlyProperty& p : e.properties)
        if (p.name == name) return &p;
      return nullptr;
    };
    if (e.name == "vertex") {
      if (vertex) return r.fail(e.line, "second vertex element");
      const char* names[3] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        PlyProperty* p = find(names[k]);
        if (!p || p->count_type != PlyType::none)
          return r.fail(e.line, std::string("vertex element has no scalar property '") + names[k] + "'");
        p->slot = k;
      }
      if (e.count > kMaxCount) return r.fail(e.line, "too many vertices: " + std::to_string(e.count));
      e.role = PlyRole::vertex;
      vertex = &e;
    } else if (e.name == "face") {
      if (face) return r.fail(e.line, "second face element");
      PlyProperty* p = find("vertex_indices");
      if (!p) p = find("vertex_index");
      if (!p || p->count_type == PlyType::none) {
        r.warn("face element without a vertex_indices list: faces ignored");
        continue;
      }
      if (!ply_is_integer(p->type)) return r.fail(e.line, "face vertex indices are not of an integer type");
      p->slot = 0;
      e.role = PlyRole::face;
      face = &e;
    } else if (e.name == "edge") {
      PlyProperty* a = find("vertex1");
      PlyProperty* b = find("vertex2");
      if (edge || !a || !b || a->count_type != PlyType::none || b->count_type != PlyType::none ||
          !ply_is_integer(a->type) || !ply_is_integer(b->type)) {
        r.warn("edge element ignored (needs integer properties vertex1 and vertex2)");
        continue;
      }
      a->slot = 0;
      b->slot = 1;
      e.role = PlyRole::edge;
      edge = &e;
    } else {
      r.warn("element '" + e.name + "' ignored");
    }
  }
  if (!vertex) return r.fail("no vertex element");

  // Every record takes at least its fixed-size part (binary) or two bytes per value (ascii):
  // checking the counts against that bounds every allocation below by the file size.
  uint64_t remaining = c.remaining();
  uint64_t needed = 0;
  for (const PlyElement& e : elements) {
    uint64_t per_record = 0;
    for (const PlyProperty& p : e.properties)
      per_record += format == ascii ? 2 : ply_size(p.count_type == PlyType::none ? p.type : p.count_type);
    if (per_record && e.count > (remaining + 1) / per_record)
      return r.fail(e.line, "header declares " + std::to_string(e.count) + " " + e.name +
                                " records but only " + std::to_string(remaining) + " bytes follow");
    needed += e.count * per_record;
    if (needed > remaining + 1)
      return r.fail(e.line,
                    "header declares more data than the " + std::to_string(remaining) + " bytes that follow");
  }

  m.dimension = 3;
  bool ok;
  if (format == ascii) {
    AsciiSource src{c};
    ok = read_ply_body(src, elements, r, m);
  } else {
    const auto* base = reinterpret_cast<const unsigned char*>(data.data());
    BinarySource src{base + (c.p - data.data()), base, base + data.size(),
                     (format == big) != host_is_big_endian()};
    ok = read_ply_body(src, elements, r, m);
  }
  if (!ok) return false;

  // The vertex element may follow the faces, so indices are checked once all are read.
  uint64_t count = m.vertex_count();
  for (size_t f = 0; f + 1 < m.polygon_offsets.size(); ++f)
    for (uint32_t k = m.polygon_offsets[f]; k < m.polygon_offsets[f + 1]; ++k)
      if (m.polygon_vertices[k] >= count)
        return r.fail("face " + std::to_string(f) + ": vertex index " +
                      std::to_string(m.polygon_vertices[k]) + " is out of range: the file has " +
                      std::to_string(count) + " vertices");
  for (size_t k = 0; k < m.edges.size(); ++k)
    if (m.edges[k] >= count)
      return r.fail("edge " + std::to_string(k / 2) + ": vertex index " + std::to_string(m.edges[k]) +
                    " is out of range: the file has " + std::to_string(count) + " vertices");
  return true;
}

// ---------------------------------------------------------------------------------------------
// TetGen .node / .ele

// `base` receives the first point id (0 or 1), which the .ele indices are relative to.
bool read_node(std::string_view data, Reader& r, Mesh& m, int64_t& base) {
  Cursor c(data);
  if (!c.next_record())
    return r.fail(c.line, "empty file (expected '<points> <dimension> <attributes> <markers>')");
  int64_t value;
  uint64_t count;
  if (!parse_count(r, c, parse_int(c, value), value, "point count", count)) return false;
  Parse s = parse_int(c, value);
  if (s != Parse::ok) return parse_failure(r, c, s, "dimension");
  if (value < 1 || value > int64_t(kMaxDimension))
    return r.fail(c.line,
                  "dimension " + std::to_string(value) + " is not in 1.." + std::to_string(kMaxDimension));
  uint32_t dimension = uint32_t(value);
  // Attribute and marker counts are optional here; their values sit at the end of each point
  // line, which is ignored anyway.
  for (const char* what : {"attribute count", "marker count"}) {
    if (c.at_line_end()) break;
    uint64_t ignored;
    if (!parse_count(r, c, parse_int(c, value), value, what, ignored)) return false;
  }
  c.next_line();
  if (!check_room(r, c, count, 1 + dimension, "points")) return false;
  m.dimension = dimension;
  m.positions.reserve(count * dimension);
  base = 0;
  for (uint64_t i = 0; i < count; ++i, c.next_line()) {
    if (!c.next_record())
      return r.fail(c.line,
                    "file ends after " + std::to_string(i) + " of " + std::to_string(count) + " points");
    s = parse_int(c, value);
    if (s != Parse::ok) return parse_failure(r, c, s, "point id");
    if (i == 0) {
      if (value != 0 && value != 1)
        return r.fail(c.line, "first point id is " + std::to_string(value) + "; expected 0 or 1");
      base = value;
    } else if (uint64_t(value) != uint64_t(base) + i) {
      // Ids are positions in the list for the .ele; a gap would silently shift every index.
      return r.fail(c.line,
                    "point id " + std::to_string(value) + "; expected " + std::to_string(uint64_t(base) + i));
    }
    for (uint32_t k = 0; k < dimension; ++k) {
      double x;
      s = parse_double(c, x);
      if (s != Parse::ok) return parse_failure(r, c, s, "coordinate");
      m.positions.push_back(x);
    }
  }
  return true;
}

bool read_ele(std::string_view data, Reader& r, Mesh& m, int64_t base) {
  Cursor c(data);
  if (!c.next_record())
    return r.fail(c.line, "empty file (expected '<cells> <nodes per cell> <attributes>')");
  int64_t value;
  uint64_t count;
  if (!parse_count(r, c, parse_int(c, value), value, "cell count", count)) return false;
  Parse s = parse_int(c, value);
  if (s != Parse::ok) return parse_failure(r, c, s, "nodes per cell");
  if (value < 1 || value > int64_t(kMaxSimplexSize))
    return r.fail(c.line, "nodes per cell " + std::to_string(value) + " is not in 1.." +
                              std::to_string(kMaxSimplexSize));
  uint32_t size = uint32_t(value);
  c.next_line();
  if (!check_room(r, c, count, 1 + size, "cells")) return false;
  uint64_t vertex_count = m.vertex_count();
  m.simplex_size = size;
  m.simplices.reserve(count * size);
  for (uint64_t i = 0; i < count; ++i, c.next_line()) {
    if (!c.next_record())
      return r.fail(c.line,
                    "file ends after " + std::to_string(i) + " of " + std::to_string(count) + " cells");
    s = parse_int(c, value);  // the cell id: cells are taken in file order
    if (s != Parse::ok) return parse_failure(r, c, s, "cell id");
    for (uint32_t k = 0; k < size; ++k) {
      s = parse_int(c, value);
      if (s != Parse::ok) return parse_failure(r, c, s, "vertex index");
      // Compare before subtracting: value - base could overflow for hostile values.
      if (value < base || uint64_t(value - base) >= vertex_count)
        return r.fail(c.line, "vertex index " + std::to_string(value) +
                                  " is out of range: the points have ids " + std::to_string(base) + ".." +
                                  std::to_string(int64_t(vertex_count) + base - 1));
      m.simplices.push_back(uint32_t(value - base));
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Medit .mesh (ASCII)

bool read_medit(std::string_view data, Reader& r, Mesh& m) {
  Cursor c(data);
  uint32_t dimension = 0;
  bool have_vertices = false, ended = false;
  uint64_t vertex_count = 0;
  std::vector<uint32_t> cells[5];  // by size: [2] edges, [3] triangles, [4] tetrahedra
  struct Section {
    const char* keyword;
    uint32_t size;
    bool quad;
  };
  const Section sections[] = {
      {"Edges", 2, false}, {"Triangles", 3, false}, {"Quadrilaterals", 4, true}, {"Tetrahedra", 4, false}};
  int64_t value;
  while (!ended && c.next_token()) {
    size_t line = c.line;
    std::string_view keyword = c.word();
    const Section* section = nullptr;
    for (const Section& s : sections)
      if (iequals(keyword, s.keyword)) section = &s;
    if (iequals(keyword, "MeshVersionFormatted")) {
      Parse s = next_int(c, value);
      if (s != Parse::ok) return parse_failure(r, c, s, "version");
    } else if (iequals(keyword, "Dimension")) {
      Parse s = next_int(c, value);
      if (s != Parse::ok) return parse_failure(r, c, s, "dimension");
      if (value != 2 && value != 3)
        return r.fail(c.line, "dimension " + std::to_string(value) + " is not 2 or 3");
      if (have_vertices && uint32_t(value) != dimension) return r.fail(line, "Dimension after Vertices");
      dimension = uint32_t(value);
    } else if (iequals(keyword, "Vertices")) {
      if (!dimension) return r.fail(line, "Vertices before Dimension");
      if (have_vertices) return r.fail(line, "second Vertices section");
      if (!parse_count(r, c, next_int(c, value), value, "vertex count", vertex_count)) return false;
      if (!check_room(r, c, vertex_count, dimension + 1, "vertices")) return false;
      m.positions.reserve(vertex_count * dimension);
      for (uint64_t i = 0; i < vertex_count; ++i) {
        for (uint32_t k = 0; k < dimension; ++k) {
          double x;
          Parse s = next_double(c, x);
          if (s != Parse::ok) return parse_failure(r, c, s, "coordinate of vertex " + std::to_string(i + 1));
          m.positions.push_back(x);
        }
        Parse s = next_int(c, value);  // the reference (colour / region) is not kept
        if (s != Parse::ok) return parse_failure(r, c, s, "reference of vertex " + std::to_string(i + 1));
      }
      have_vertices = true;
    } else if (section) {
      // Checking indices as they come needs the vertex count; Medit writers put Vertices first.
      if (!have_vertices) return r.fail(line, std::string(section->keyword) + " before Vertices");
      uint64_t count;
      if (!parse_count(r, c, next_int(c, value), value, std::string(section->keyword) + " count", count))
        return false;
      if (!check_room(r, c, count, section->size + 1, section->keyword)) return false;
      std::vector<uint32_t>& out = section->quad ? m.polygon_vertices : cells[section->size];
      out.reserve(out.size() + count * section->size);
      for (uint64_t i = 0; i < count; ++i) {
        for (uint32_t k = 0; k < section->size; ++k) {
          Parse s = next_int(c, value);
          if (s != Parse::ok) return parse_failure(r, c, s, "vertex index");
          if (value < 1 || uint64_t(value) > vertex_count)
            return r.fail(c.line, "vertex index " + std::to_string(value) + " is out of range 1.." +
                                      std::to_string(vertex_count));
          out.push_back(uint32_t(value - 1));
        }
        if (section->quad && !push_polygon_end(r, c.line, m)) return false;
        Parse s = next_int(c, value);
        if (s != Parse::ok) return parse_failure(r, c, s, "reference");
      }
    } else if (iequals(keyword, "End")) {
      ended = true;
    } else {
      // Every Medit value is a number, so an unknown section ends at the next word.
      if (!(keyword.size() && ((keyword[0] >= '0' && keyword[0] <= '9') || keyword[0] == '-' ||
                               keyword[0] == '+' || keyword[0] == '.')))
        r.warn_ignored(line, keyword, "section");
      else
        return r.fail(line, "number '" + std::string(keyword) + "' outside any section");
      while (c.next_token()) {
        char ch = *c.p;
        if (!((ch >= '0' && ch <= '9') || ch == '-' || ch == '+' || ch == '.')) break;
        c.word();
      }
    }
  }
  if (!dimension) return r.fail("no Dimension");
  if (!ended) r.warn("no End keyword");
  m.dimension = dimension;
  const char* names[5] = {"", "", "edges", "triangles", "tetrahedra"};
  for (uint32_t size = 4; size >= 2; --size) {
    if (cells[size].empty()) continue;
    if (m.simplex_size == 0) {
      m.simplex_size = size;
      m.simplices = std::move(cells[size]);
    } else {
      r.warn("ignored " + std::to_string(cells[size].size() / size) + " " + names[size] + " (kept the " +
             std::to_string(m.simplex_count()) + " " + names[m.simplex_size] + ")");
    }
  }
  return true;
}

bool read_by_format(std::string_view data, std::string_view format, Reader& r, Mesh& m) {
  int64_t base;
  if (iequals(format, "obj")) return read_obj(data, r, m);
  if (iequals(format, "off")) return read_off(data, r, m);
  if (iequals(format, "ply")) return read_ply(data, r, m);
  if (iequals(format, "node")) return read_node(data, r, m, base);
  if (iequals(format, "mesh")) return read_medit(data, r, m);
  return r.fail("unknown mesh format '" + std::string(format) + "'");
}

// ---------------------------------------------------------------------------------------------
// Writing

void put(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that parses back exactly
  out.append(buf, r.ptr);
}

void put(std::string& out, uint64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void put_vertex(std::string& out, const Mesh& m, size_t i) {
  for (uint32_t k = 0; k < m.dimension; ++k) {
    if (k) out += ' ';
    put(out, m.positions[i * m.dimension + k]);
  }
}

// Faces for OBJ/OFF/PLY: the polygons, then triangles held as simplices.
template <typename F>
void for_each_face(const Mesh& m, F&& f) {
  for (size_t i = 0; i < m.polygon_count(); ++i)
    f(&m.polygon_vertices[m.polygon_offsets[i]], size_t(m.polygon_offsets[i + 1] - m.polygon_offsets[i]));
  if (m.simplex_size == 3)
    for (size_t i = 0; i < m.simplex_count(); ++i) f(&m.simplices[i * 3], size_t(3));
}

size_t face_count(const Mesh& m) { return m.polygon_count() + (m.simplex_size == 3 ? m.simplex_count() : 0); }

bool simplices_are(const Mesh& m, std::initializer_list<uint32_t> sizes) {
  if (m.simplices.empty()) return true;
  return std::find(sizes.begin(), sizes.end(), m.simplex_size) != sizes.end();
}

bool write_obj(const Mesh& m, Output& o, std::string& why) {
  if (m.dimension != 3) return refuse(why, "OBJ holds 3-D positions only");
  if (!simplices_are(m, {2, 3}))
    return refuse(why, "OBJ cannot hold simplices of size " + std::to_string(m.simplex_size));
  std::string& out = o.text;
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    out += "v ";
    put_vertex(out, m, i);
    out += '\n';
    o.spill();
  }
  for_each_face(m, [&](const uint32_t* v, size_t n) {
    out += 'f';
    for (size_t k = 0; k < n; ++k) {
      out += ' ';
      put(out, uint64_t(v[k]) + 1);
    }
    out += '\n';
    o.spill();
  });
  // Consecutive edges sharing an end become one polyline: the reader splits it back into the
  // same pairs in the same order.
  std::vector<uint32_t> pairs = m.edges;
  if (m.simplex_size == 2) pairs.insert(pairs.end(), m.simplices.begin(), m.simplices.end());
  for (size_t i = 0; i < pairs.size(); i += 2) {
    out += "l ";
    put(out, uint64_t(pairs[i]) + 1);
    out += ' ';
    put(out, uint64_t(pairs[i + 1]) + 1);
    while (i + 2 < pairs.size() && pairs[i + 2] == pairs[i + 1]) {
      i += 2;
      out += ' ';
      put(out, uint64_t(pairs[i + 1]) + 1);
    }
    out += '\n';
    o.spill();
  }
  return true;
}

bool write_off(const Mesh& m, Output& o, std::string& why) {
  if (!m.edges.empty() || !simplices_are(m, {3})) return refuse(why, "OFF holds faces only");
  std::string& out = o.text;
  if (m.dimension == 3) {
    out += "OFF\n";
  } else {
    out += "nOFF\n";
    put(out, uint64_t(m.dimension));
    out += '\n';
  }
  put(out, uint64_t(m.vertex_count()));
  out += ' ';
  put(out, uint64_t(face_count(m)));
  out += " 0\n";
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    put_vertex(out, m, i);
    out += '\n';
    o.spill();
  }
  for_each_face(m, [&](const uint32_t* v, size_t n) {
    put(out, uint64_t(n));
    for (size_t k = 0; k < n; ++k) {
      out += ' ';
      put(out, uint64_t(v[k]));
    }
    out += '\n';
    o.spill();
  });
  return true;
}

template <typename T>
char* put_le_at(char* p, T v) {
  std::memcpy(p, &v, sizeof(T));
  if (host_is_big_endian()) std::reverse(p, p + sizeof(T));
  return p + sizeof(T);
}


bool write_ply(const Mesh& m, Output& o, std::string& why, bool double_precision) {
  if (m.dimension != 3) return refuse(why, "PLY holds 3-D positions only");
  if (!simplices_are(m, {2, 3}))
    return refuse(why, "PLY cannot hold simplices of size " + std::to_string(m.simplex_size));
  if (!double_precision)
    for (size_t i = 0; i < m.positions.size(); ++i)
      if (std::fabs(m.positions[i]) > double(std::numeric_limits<float>::max()))
        return refuse(why,
                      "coordinate " + std::to_string(i) + " does not fit a float32 (write double precision)");
  size_t faces = face_count(m);
  size_t largest = 0;
  for_each_face(m, [&](const uint32_t*, size_t n) { largest = std::max(largest, n); });
  std::vector<uint32_t> pairs = m.edges;
  if (m.simplex_size == 2) pairs.insert(pairs.end(), m.simplices.begin(), m.simplices.end());
  // int is what most readers expect for indices; uint only when int cannot count that far.
  const char* index_type = m.vertex_count() > size_t(std::numeric_limits<int32_t>::max()) ? "uint" : "int";
  std::string& out = o.text;
  out += "ply\nformat binary_little_endian 1.0\nelement vertex ";
  put(out, uint64_t(m.vertex_count()));
  const char* coordinate = double_precision ? "double" : "float";
  for (const char* axis : {"x", "y", "z"}) out += std::string("\nproperty ") + coordinate + " " + axis;
  if (faces) {
    out += "\nelement face ";
    put(out, uint64_t(faces));
    out += std::string("\nproperty list ") + (largest > 255 ? "uint " : "uchar ") + index_type +
           " vertex_indices";
  }
  if (!pairs.empty()) {
    out += "\nelement edge ";
    put(out, uint64_t(pairs.size() / 2));
    out += std::string("\nproperty ") + index_type + " vertex1\nproperty " + index_type + " vertex2";
  }
  out += "\nend_header\n";
  // Values are written through a pointer into room made for a batch of coordinates or indices,
  // or for one face: one append call per value measured 8% of a whole `gencode decode` of horse.
  // room(n) makes n more bytes at the end of the text and points p at them; done() keeps the
  // text up to p and spills.
  char* p = nullptr;
  auto room = [&](size_t n) {
    const size_t at = out.size();
    out.resize(at + n);
    p = &out[at];
  };
  auto done = [&] {
    out.resize(size_t(p - out.data()));
    o.spill();
  };
  constexpr size_t kBatch = 4096;
  for (size_t i = 0; i < m.positions.size(); i += kBatch) {
    const size_t end = std::min(m.positions.size(), i + kBatch);
    room((end - i) * (double_precision ? 8 : 4));
    for (size_t j = i; j < end; ++j)
      p = double_precision ? put_le_at(p, m.positions[j]) : put_le_at(p, float(m.positions[j]));
    done();
  }
  for_each_face(m, [&](const uint32_t* v, size_t n) {  // room for this face alone: polygons can be large
    room((largest > 255 ? 4 : 1) + 4 * n);
    p = largest > 255 ? put_le_at(p, uint32_t(n)) : put_le_at(p, uint8_t(n));
    for (size_t k = 0; k < n; ++k) p = put_le_at(p, v[k]);
    done();
  });
  for (size_t i = 0; i < pairs.size(); i += kBatch) {
    const size_t end = std::min(pairs.size(), i + kBatch);
    room((end - i) * 4);
    for (size_t j = i; j < end; ++j) p = put_le_at(p, pairs[j]);
    done();
  }
  return true;
}

// The cells a .ele can hold: one fixed size, one kind.
bool ele_cells(const Mesh& m, std::vector<uint32_t>& cells, uint32_t& size, std::string& why) {
  int kinds = !m.simplices.empty() + (m.polygon_count() > 0) + !m.edges.empty();
  if (kinds > 1)
    return refuse(why, ".ele holds one kind of cell; the mesh has several (simplices, polygons, edges)");
  size = 0;
  if (!m.simplices.empty()) {
    size = m.simplex_size;
    cells = m.simplices;
  } else if (m.polygon_count()) {
    size = m.polygon_offsets[1] - m.polygon_offsets[0];
    for (size_t i = 1; i < m.polygon_count(); ++i)
      if (m.polygon_offsets[i + 1] - m.polygon_offsets[i] != size)
        return refuse(why, ".ele needs cells of one size; polygon " + std::to_string(i) + " has " +
                               std::to_string(m.polygon_offsets[i + 1] - m.polygon_offsets[i]) +
                               " vertices, polygon 0 has " + std::to_string(size));
    cells = m.polygon_vertices;
  } else if (!m.edges.empty()) {
    size = 2;
    cells = m.edges;
  }
  if (size > kMaxSimplexSize)
    return refuse(why, ".ele cells of " + std::to_string(size) + " vertices are too large");
  return true;
}

bool write_tetgen(const std::string& path, const Mesh& m, std::string& error, bool ele_path) {
  std::string node_path = ele_path ? sibling(path, "node") : path;
  std::string ele_path_name = ele_path ? path : sibling(path, "ele");
  std::vector<uint32_t> cells;
  uint32_t size;
  std::string why;
  if (!ele_cells(m, cells, size, why)) return refuse(error, path + ": " + why);
  if (ele_path && cells.empty()) return refuse(error, path + ": the mesh has no cells for a .ele");
  Output node(node_path);
  std::string& out = node.text;
  put(out, uint64_t(m.vertex_count()));
  out += ' ';
  put(out, uint64_t(m.dimension));
  out += " 0 0\n";
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    put(out, uint64_t(i));
    out += ' ';
    put_vertex(out, m, i);
    out += '\n';
    node.spill();
  }
  if (!node.finish(error)) return false;
  if (cells.empty()) {
    if (file_exists(ele_path_name) && std::remove(ele_path_name.c_str()) != 0)
      return refuse(error, ele_path_name + ": cannot remove the stale .ele: " + std::strerror(errno));
    return true;
  }
  Output ele(ele_path_name);
  std::string& text = ele.text;
  size_t count = cells.size() / size;
  put(text, uint64_t(count));
  text += ' ';
  put(text, uint64_t(size));
  text += " 0\n";
  for (size_t i = 0; i < count; ++i) {
    put(text, uint64_t(i));
    for (uint32_t k = 0; k < size; ++k) {
      text += ' ';
      put(text, uint64_t(cells[i * size + k]));
    }
    text += '\n';
    ele.spill();
  }
  return ele.finish(error);
}

bool write_medit(const Mesh& m, Output& o, std::string& why) {
  if (m.dimension != 3) return refuse(why, "Medit output is 3-D only");
  if (!simplices_are(m, {2, 3, 4}))
    return refuse(why, "Medit cannot hold simplices of size " + std::to_string(m.simplex_size));
  std::vector<uint32_t> by_size[5];  // [2] Edges, [3] Triangles, [4] Quadrilaterals
  by_size[2] = m.edges;
  for (size_t i = 0; i < m.polygon_count(); ++i) {
    uint32_t n = m.polygon_offsets[i + 1] - m.polygon_offsets[i];
    if (n != 3 && n != 4)
      return refuse(why, "Medit holds triangles and quadrilaterals only; polygon " + std::to_string(i) +
                             " has " + std::to_string(n) + " vertices");
    by_size[n].insert(by_size[n].end(), m.polygon_vertices.begin() + m.polygon_offsets[i],
                      m.polygon_vertices.begin() + m.polygon_offsets[i + 1]);
  }
  // Simplices go before polygon triangles so that a triangle mesh keeps its order.
  if (m.simplex_size == 2 || m.simplex_size == 3)
    by_size[m.simplex_size].insert(by_size[m.simplex_size].begin(), m.simplices.begin(), m.simplices.end());
  std::string& out = o.text;
  out += "MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n";
  put(out, uint64_t(m.vertex_count()));
  out += '\n';
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    put_vertex(out, m, i);
    out += " 0\n";
    o.spill();
  }
  auto section = [&](const char* keyword, const std::vector<uint32_t>& cells, uint32_t size) {
    if (cells.empty()) return;
    out += '\n';
    out += keyword;
    out += '\n';
    put(out, uint64_t(cells.size() / size));
    out += '\n';
    for (size_t i = 0; i < cells.size(); i += size) {
      for (uint32_t k = 0; k < size; ++k) {
        put(out, uint64_t(cells[i + k]) + 1);
        out += ' ';
      }
      out += "0\n";
      o.spill();
    }
  };
  section("Edges", by_size[2], 2);
  section("Triangles", by_size[3], 3);
  section("Quadrilaterals", by_size[4], 4);
  if (m.simplex_size == 4) section("Tetrahedra", m.simplices, 4);
  out += "\nEnd\n";
  return true;
}

bool validate_impl(const Mesh& m, std::string& error) {
  if (m.dimension < 1 || m.dimension > kMaxDimension)
    return refuse(
        error, "dimension " + std::to_string(m.dimension) + " is not in 1.." + std::to_string(kMaxDimension));
  if (m.positions.size() % m.dimension)
    return refuse(error,
                  std::to_string(m.positions.size()) + " coordinates are not a multiple of the dimension");
  size_t n = m.vertex_count();
  if (n > kMaxCount) return refuse(error, "too many vertices");
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (!std::isfinite(m.positions[i]))
      return refuse(error,
                    "vertex " + std::to_string(i / m.dimension) + " has a coordinate that is not finite");
  auto index_error = [&](const char* what, size_t i, uint32_t v) {
    error = std::string(what) + " " + std::to_string(i) + " refers to vertex " + std::to_string(v) + " of " +
            std::to_string(n);
    return false;
  };
  if (m.polygon_offsets.empty()) {
    if (!m.polygon_vertices.empty()) return refuse(error, "polygon vertices without polygon offsets");
  } else {
    if (m.polygon_offsets[0] != 0) return refuse(error, "polygon offsets do not start at 0");
    if (m.polygon_offsets.back() != m.polygon_vertices.size())
      return refuse(error, "the last polygon offset is not the number of polygon vertices");
    for (size_t i = 0; i + 1 < m.polygon_offsets.size(); ++i) {
      if (m.polygon_offsets[i + 1] < m.polygon_offsets[i] ||
          m.polygon_offsets[i + 1] - m.polygon_offsets[i] < 3)
        return refuse(error, "polygon " + std::to_string(i) + " has fewer than 3 vertices");
      for (uint32_t k = m.polygon_offsets[i]; k < m.polygon_offsets[i + 1]; ++k)
        if (m.polygon_vertices[k] >= n) return index_error("polygon", i, m.polygon_vertices[k]);
    }
  }
  if (m.edges.size() % 2) return refuse(error, "odd number of edge indices");
  for (size_t i = 0; i < m.edges.size(); ++i)
    if (m.edges[i] >= n) return index_error("edge", i / 2, m.edges[i]);
  if (!m.simplices.empty()) {
    if (m.simplex_size < 1 || m.simplex_size > kMaxSimplexSize)
      return refuse(error, "simplex size " + std::to_string(m.simplex_size) + " is not in 1.." +
                               std::to_string(kMaxSimplexSize));
    if (m.simplices.size() % m.simplex_size)
      return refuse(error, "simplex indices are not a multiple of the simplex size");
    for (size_t i = 0; i < m.simplices.size(); ++i)
      if (m.simplices[i] >= n) return index_error("simplex", i / m.simplex_size, m.simplices[i]);
  }
  return true;
}

bool write_impl(const std::string& path, const Mesh& m, std::string& error, bool double_precision) {
  if (!validate_impl(m, error)) return refuse(error, path + ": " + error);
  std::string_view ext = extension_of(path);
  if (iequals(ext, "node") || iequals(ext, "ele")) return write_tetgen(path, m, error, iequals(ext, "ele"));
  Output out(path);
  std::string why;
  bool ok;
  if (iequals(ext, "obj"))
    ok = write_obj(m, out, why);
  else if (iequals(ext, "off"))
    ok = write_off(m, out, why);
  else if (iequals(ext, "ply"))
    ok = write_ply(m, out, why, double_precision);
  else if (iequals(ext, "mesh"))
    ok = write_medit(m, out, why);
  else
    return refuse(error, path + ": unknown mesh format '" + std::string(ext) + "'");
  if (!ok) return refuse(error, path + ": " + why);
  return out.finish(error);
}

bool read_impl(const std::string& path, Mesh& mesh, std::string& error, std::vector<std::string>* warnings) {
  std::string_view ext = extension_of(path);
  Mesh m;
  std::string data;
  if (iequals(ext, "node") || iequals(ext, "ele")) {
    std::string node_path = iequals(ext, "ele") ? sibling(path, "node") : path;
    std::string ele_path = iequals(ext, "ele") ? path : sibling(path, "ele");
    if (!read_file(node_path, data, error)) return false;
    Reader node_reader{node_path, error, warnings, {}};
    int64_t base;
    if (!read_node(data, node_reader, m, base)) return false;
    if (iequals(ext, "ele") || file_exists(ele_path)) {
      if (!read_file(ele_path, data, error)) return false;
      Reader ele_reader{ele_path, error, warnings, {}};
      if (!read_ele(data, ele_reader, m, base)) return false;
    }
  } else {
    Reader r{path, error, warnings, {}};
    if (!iequals(ext, "obj") && !iequals(ext, "off") && !iequals(ext, "ply") && !iequals(ext, "mesh"))
      return r.fail("unknown mesh format '" + std::string(ext) +
                    "' (expected .obj .off .ply .node .ele .mesh)");
    if (!read_file(path, data, error)) return false;
    if (!read_by_format(data, ext, r, m)) return false;
  }
  mesh = std::move(m);
  return true;
}

size_t fan_triangulate(Mesh& m, size_t split) {
  size_t triangles = 0;
  for (size_t i = 0; i < m.polygon_count(); ++i)
    triangles += std::max<size_t>(m.polygon_offsets[i + 1] - m.polygon_offsets[i], 2) - 2;
  if (triangles * 3 > kMaxCount) return 0;  // offsets would overflow
  std::vector<uint32_t> offsets, vertices;
  offsets.reserve(triangles + 1);
  vertices.reserve(triangles * 3);
  offsets.push_back(0);
  for (size_t i = 0; i < m.polygon_count(); ++i) {
    const uint32_t* v = m.polygon_vertices.data() + m.polygon_offsets[i];
    uint32_t n = m.polygon_offsets[i + 1] - m.polygon_offsets[i];
    for (uint32_t k = 1; k + 1 < n; ++k) {
      vertices.insert(vertices.end(), {v[0], v[k], v[k + 1]});
      offsets.push_back(uint32_t(vertices.size()));
    }
  }
  m.polygon_offsets = std::move(offsets);
  m.polygon_vertices = std::move(vertices);
  return split;
}

}  // namespace

bool read_mesh(const std::string& path, Mesh& mesh, std::string& error, std::vector<std::string>* warnings) {
  error.clear();
  try {
    return read_impl(path, mesh, error, warnings);
  } catch (const std::bad_alloc&) {
    error = path + ": out of memory";
  } catch (const std::exception& e) {
    error = path + ": " + e.what();
  }
  return false;
}

bool read_mesh_from_memory(std::string_view data, std::string_view format, const std::string& name,
                           Mesh& mesh, std::string& error, std::vector<std::string>* warnings) {
  error.clear();
  try {
    Reader r{name, error, warnings, {}};
    Mesh m;
    if (!read_by_format(data, format, r, m)) return false;
    mesh = std::move(m);
    return true;
  } catch (const std::bad_alloc&) {
    error = name + ": out of memory";
  } catch (const std::exception& e) {
    error = name + ": " + e.what();
  }
  return false;
}

bool write_mesh(const std::string& path, const Mesh& mesh, std::string& error, bool double_precision) {
  error.clear();
  try {
    return write_impl(path, mesh, error, double_precision);
  } catch (const std::bad_alloc&) {
    error = path + ": out of memory";
  } catch (const std::exception& e) {
    error = path + ": " + e.what();
  }
  return false;
}

bool validate_mesh(const Mesh& m, std::string& error) {
  try {
    return validate_impl(m, error);
  } catch (const std::bad_alloc&) {
    error = "out of memory";
  }
  return false;
}

size_t triangulate_polygons(Mesh& m) {
  // Inconsistent offsets would make the fan walk out of bounds: such a mesh is left alone.
  if (m.polygon_offsets.empty() || m.polygon_offsets[0] != 0 ||
      m.polygon_offsets.back() != m.polygon_vertices.size())
    return 0;
  size_t split = 0;
  for (size_t i = 0; i < m.polygon_count(); ++i) {
    if (m.polygon_offsets[i + 1] < m.polygon_offsets[i]) return 0;
    split += m.polygon_offsets[i + 1] - m.polygon_offsets[i] > 3;
  }
  if (!split) return 0;
  try {
    return fan_triangulate(m, split);
  } catch (const std::bad_alloc&) {
    return 0;  // the mesh is untouched: the new arrays replace the old ones only at the end
  }
}

}  // namespace gencode::io

namespace gencode::io {

void simplicial_cells(const Mesh& mesh, uint32_t& cell_size, std::vector<uint32_t>& cells,
                      std::vector<std::string>& notes) {
  cells.clear();
  cell_size = 0;
  const size_t edge_count = mesh.edges.size() / 2;
  if (mesh.simplex_size > 0 && !mesh.simplices.empty()) {
    cell_size = mesh.simplex_size;
    cells = mesh.simplices;
    if (mesh.polygon_count() > 0) notes.push_back(std::to_string(mesh.polygon_count()) + " polygons dropped beside the simplices");
  } else if (mesh.polygon_count() > 0) {
    Mesh tri = mesh;
    const size_t split = triangulate_polygons(tri);
    if (split > 0)
      notes.push_back(std::to_string(split) + " polygons with more than 3 vertices triangulated (fans)");
    cell_size = 3;
    cells = tri.polygon_vertices;
  } else if (edge_count > 0) {
    cell_size = 2;
    cells = mesh.edges;
    return;
  }
  if (cell_size > 0 && edge_count > 0)
    notes.push_back(std::to_string(edge_count) + " edges dropped beside the higher-dimensional cells");
}

}  // namespace gencode::io
