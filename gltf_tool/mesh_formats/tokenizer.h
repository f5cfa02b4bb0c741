// The text scanning every text reader shares: a cursor over the file's bytes that knows its line
// (for messages), numbers parsed in place with from_chars (no copies, no locale), and the
// token-stream variants for formats whose records span lines. Inline: the readers' inner loops
// are these calls, one per number.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>

namespace gencode::io {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_separator(char c) { return is_blank(c) || c == '\n' || c == '#'; }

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
inline const char* skip_plus(const char* p, const char* end) {
  return (p + 1 < end && *p == '+' && p[1] != '-' && p[1] != '+') ? p + 1 : p;
}

// Reads a number from the current line.
inline Parse parse_double(Cursor& c, double& value) {
  if (c.at_line_end()) return Parse::missing;
  double v;
  auto r = std::from_chars(skip_plus(c.p, c.end), c.end, v);
  if (r.ec != std::errc() || (r.ptr != c.end && !is_separator(*r.ptr))) return Parse::bad;
  if (!std::isfinite(v)) return Parse::not_finite;
  c.p = r.ptr;
  value = v;
  return Parse::ok;
}

inline Parse parse_int(Cursor& c, int64_t& value) {
  if (c.at_line_end()) return Parse::missing;
  int64_t v;
  auto r = std::from_chars(skip_plus(c.p, c.end), c.end, v);
  if (r.ec != std::errc() || (r.ptr != c.end && !is_separator(*r.ptr))) return Parse::bad;
  c.p = r.ptr;
  value = v;
  return Parse::ok;
}

// Token-stream variants for formats whose records may span lines (Medit, PLY ascii, headers).
inline Parse next_double(Cursor& c, double& value) {
  if (!c.next_token()) return Parse::missing;
  return parse_double(c, value);
}
inline Parse next_int(Cursor& c, int64_t& value) {
  if (!c.next_token()) return Parse::missing;
  return parse_int(c, value);
}

inline char lower(char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; }

inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

}  // namespace gencode::io
