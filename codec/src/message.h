// Error messages built from pieces of text and integers, by one out-of-line function.
//
// Why not std::string's operator+ and std::to_string: every such chain expands, at its call site,
// into a temporary string per piece and the inlined destructor of each, and the decoder has about
// a hundred of them (its refusals of malformed streams). In the WebAssembly build that was a
// third of read_stream_info's code (web/README.md, "Size"); here each refusal is one call with
// an array of pieces. The text is exactly what the operator+ chain gave (integers in decimal).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <type_traits>

#include "gencode.h"

namespace gencode {

// One piece of a message: a NUL-terminated text, or an integer written in decimal.
struct MessagePart {
  const char* text = nullptr;
  uint64_t magnitude = 0;
  bool negative = false;

  MessagePart(const char* t) : text(t) {}                 // NOLINT: implicit, for failure({...})
  MessagePart(const std::string& s) : text(s.c_str()) {}  // NOLINT (the string outlives the call)
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  MessagePart(T v) {  // NOLINT
    if constexpr (std::is_signed_v<T>) {
      negative = v < 0;
      magnitude = negative ? 0 - uint64_t(v) : uint64_t(v);
    } else {
      magnitude = uint64_t(v);
    }
  }
};

// The pieces joined, as a failed Status.
Status failure(std::initializer_list<MessagePart> parts);
// One text, as a failed Status (out of line, for the same reason).
Status failure(const char* text);

}  // namespace gencode
