// The benchmarks' clock: the process's CPU time in milliseconds (std::clock), not wall time.
// The machines the benchmarks run on are shared, and wall time also counts the turns of other
// processes (on a loaded machine several times the work itself); both coders run
// single-threaded in the one process, so their CPU times compare as their speeds do.
#pragma once

#include <ctime>

namespace gencode::bench {

inline double cpu_ms() { return 1000.0 * double(std::clock()) / double(CLOCKS_PER_SEC); }

}  // namespace gencode::bench
