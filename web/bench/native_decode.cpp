// The native side of web/bench/bench.js: decodes each stream file in process with
// gencode::read_stream_info + gencode::decode_into (given that info) into freshly allocated buffers (positions,
// cells, every attribute: what the WebAssembly module's gc_decode fills, and what a native
// caller allocates), and prints one line per file: "PATH MEDIAN_MS MIN_MS", the time of one
// decode. Times are the process's CPU time (CLOCK_PROCESS_CPUTIME_ID), not wall-clock time: the
// machine is shared, and a process that waits for a core does not run up CPU time. A run decodes
// its file `batch` times, the batch chosen so that a run lasts at least BATCH_MS (a tiny stream
// decodes in microseconds: one decode is below the clock's useful resolution and the loop's
// noise); the figures are over R runs.
//   native_decode R BATCH_MS FILE...
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "gencode.h"

namespace {
double cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

bool decode_once(const std::vector<uint8_t>& bytes, const char* name) {
  gencode::StreamInfo info;
  gencode::Status st = gencode::read_stream_info(bytes.data(), bytes.size(), info);
  if (!st) return std::fprintf(stderr, "%s: %s\n", name, st.message.c_str()), false;
  std::vector<float> positions(size_t(info.vertex_count) * info.grid.dimension);
  std::vector<uint32_t> cells(size_t(info.cell_count) * info.cell_size);
  std::vector<std::vector<uint8_t>> attributes;
  gencode::DecodeTargets targets;
  targets.positions = positions.data();
  targets.cells = cells.empty() ? nullptr : cells.data();
  for (const gencode::AttributeInfo& a : info.attributes) {
    attributes.emplace_back(size_t(a.output_bytes));
    targets.attribute_outputs.push_back(attributes.back().data());
  }
  st = gencode::decode_into(bytes.data(), info, targets);  // the header read once, as the wasm module does
  if (!st) return std::fprintf(stderr, "%s: %s\n", name, st.message.c_str()), false;
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return std::fprintf(stderr, "usage: native_decode REPEATS BATCH_MS FILE...\n"), 2;
  const int repeats = std::max(1, std::atoi(argv[1]));
  const double batch_ms = std::atof(argv[2]);
  for (int f = 3; f < argc; ++f) {
    std::ifstream in(argv[f], std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The batch: doubled until a run lasts batch_ms (also the warm-up).
    long batch = 1;
    for (;;) {
      const double t0 = cpu_ms();
      for (long k = 0; k < batch; ++k)
        if (!decode_once(bytes, argv[f])) return 1;
      if (cpu_ms() - t0 >= batch_ms || batch >= (1L << 20)) break;
      batch *= 2;
    }
    std::vector<double> ms;
    for (int r = 0; r < repeats; ++r) {
      const double t0 = cpu_ms();
      for (long k = 0; k < batch; ++k) decode_once(bytes, argv[f]);
      ms.push_back((cpu_ms() - t0) / double(batch));
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%s %.5f %.5f\n", argv[f], ms[ms.size() / 2], ms[0]);
  }
  return 0;
}
