// How the gencode commands end: the exit statuses (0 done, 1 error, 2 usage error) and their
// messages on stderr, the same for every command.
#pragma once

#include <cstdio>
#include <string>

namespace cli {

inline int fail(const std::string& why) {
  std::fprintf(stderr, "gencode: error: %s\n", why.c_str());
  return 1;
}

inline int usage_error(const std::string& why) {
  std::fprintf(stderr, "gencode: %s (see gencode --help)\n", why.c_str());
  return 2;
}

}  // namespace cli
