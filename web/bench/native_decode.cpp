// The native side of web/bench/bench.js: decodes each stream file in process, R times, with
// gencode::read_stream_info + gencode::decode_into into buffers allocated once (positions,
// cells, every attribute: what the WebAssembly module's gc_decode does), and prints one line per
// file: "PATH MEDIAN_MS MIN_MS".
//   native_decode R FILE...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "gencode.h"

int main(int argc, char** argv) {
  if (argc < 3) return std::fprintf(stderr, "usage: native_decode REPEATS FILE...\n"), 2;
  const int repeats = std::max(1, std::atoi(argv[1]));
  for (int f = 2; f < argc; ++f) {
    std::ifstream in(argv[f], std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<double> ms;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      gencode::StreamInfo info;
      gencode::Status st = gencode::read_stream_info(bytes.data(), bytes.size(), info);
      if (!st) return std::fprintf(stderr, "%s: %s\n", argv[f], st.message.c_str()), 1;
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
      st = gencode::decode_into(bytes.data(), bytes.size(), targets);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (!st) return std::fprintf(stderr, "%s: %s\n", argv[f], st.message.c_str()), 1;
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%s %.4f %.4f\n", argv[f], ms[ms.size() / 2], ms[0]);
  }
  return 0;
}
