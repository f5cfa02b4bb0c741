// PLY: ascii and binary of both byte orders in, binary little-endian out; vertex x y z, faces
// as vertex_indices lists, edges as vertex1 vertex2.
#include "formats.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "chunked_writer.h"
#include "reader.h"
#include "write_helpers.h"

namespace gencode::io {

namespace {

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

template <typename T>
char* put_le_at(char* p, T v) {
  std::memcpy(p, &v, sizeof(T));
  if (host_is_big_endian()) std::reverse(p, p + sizeof(T));
  return p + sizeof(T);
}

}  // namespace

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
      if (words[1] == "ascii") format = ascii;
      else if (words[1] == "binary_little_endian") format = little;
      else if (words[1] == "binary_big_endian") format = big;
      else return r.fail(line, "unknown format '" + std::string(words[1]) + "'");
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
        return r.fail(line, "expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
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
      return r.fail(e.line, "header declares " + std::to_string(e.count) + " " + e.name + " records but only " +
                                std::to_string(remaining) + " bytes follow");
    needed += e.count * per_record;
    if (needed > remaining + 1)
      return r.fail(e.line, "header declares more data than the " + std::to_string(remaining) + " bytes that follow");
  }

  m.dimension = 3;
  bool ok;
  if (format == ascii) {
    AsciiSource src{c};
    ok = read_ply_body(src, elements, r, m);
  } else {
    const auto* base = reinterpret_cast<const unsigned char*>(data.data());
    BinarySource src{base + (c.p - data.data()), base, base + data.size(), (format == big) != host_is_big_endian()};
    ok = read_ply_body(src, elements, r, m);
  }
  if (!ok) return false;

  // The vertex element may follow the faces, so indices are checked once all are read.
  uint64_t count = m.vertex_count();
  for (size_t f = 0; f + 1 < m.polygon_offsets.size(); ++f)
    for (uint32_t k = m.polygon_offsets[f]; k < m.polygon_offsets[f + 1]; ++k)
      if (m.polygon_vertices[k] >= count)
        return r.fail("face " + std::to_string(f) + ": vertex index " + std::to_string(m.polygon_vertices[k]) +
                      " is out of range: the file has " + std::to_string(count) + " vertices");
  for (size_t k = 0; k < m.edges.size(); ++k)
    if (m.edges[k] >= count)
      return r.fail("edge " + std::to_string(k / 2) + ": vertex index " + std::to_string(m.edges[k]) +
                    " is out of range: the file has " + std::to_string(count) + " vertices");
  return true;
}

bool write_ply(const Mesh& m, ChunkedWriter& o, std::string& why, bool double_precision) {
  if (m.dimension != 3) return refuse(why, "PLY holds 3-D positions only");
  if (!simplices_are(m, {2, 3}))
    return refuse(why, "PLY cannot hold simplices of size " + std::to_string(m.simplex_size));
  if (!double_precision)
    for (size_t i = 0; i < m.positions.size(); ++i)
      if (std::fabs(m.positions[i]) > double(std::numeric_limits<float>::max()))
        return refuse(why, "coordinate " + std::to_string(i) + " does not fit a float32 (write double precision)");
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
    out += std::string("\nproperty list ") + (largest > 255 ? "uint " : "uchar ") + index_type + " vertex_indices";
  }
  if (!pairs.empty()) {
    out += "\nelement edge ";
    put(out, uint64_t(pairs.size() / 2));
    out += std::string("\nproperty ") + index_type + " vertex1\nproperty " + index_type + " vertex2";
  }
  out += "\nend_header\n";
  // Values are written through a pointer into room made for a batch of coordinates or indices,
  // or for one face: a string append per value costs more than the value's bytes.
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

}  // namespace gencode::io
