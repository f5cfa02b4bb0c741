#include "message.h"

namespace gencode {

Status failure(std::initializer_list<MessagePart> parts) {
  std::string text;
  for (const MessagePart& p : parts) {
    if (p.text != nullptr) {
      text += p.text;
      continue;
    }
    char digits[21];
    char* end = digits + sizeof digits;
    char* d = end;
    uint64_t m = p.magnitude;
    do {
      *--d = char('0' + m % 10);
      m /= 10;
    } while (m != 0);
    if (p.negative) text += '-';
    text.append(d, size_t(end - d));
  }
  return Status::failure(std::move(text));
}

Status failure(const char* text) { return Status::failure(text); }

}  // namespace gencode
