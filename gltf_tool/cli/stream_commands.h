// gencode encode / decode / info / dump on mesh files (mesh_formats/) and raw GEncode streams.
// Each takes the parsed options and returns the exit status; messages go to stderr, reports to
// stdout.
#pragma once

#include "options.h"

namespace cli {

int run_encode(const Options& options);  // IN (a mesh file) OUT.gnc
int run_decode(const Options& options);  // IN.gnc OUT (a mesh file)
int run_info(const Options& options);    // IN.gnc
int run_dump(const Options& options);    // IN.gnc, the canonical text (conformance/)

}  // namespace cli
