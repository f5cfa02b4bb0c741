#!/usr/bin/env bash
# Quick start, step 2: install what is missing, build, run the whole test suite: the unit and
# round-trip tests (Release), the same tests under AddressSanitizer + UndefinedBehaviorSanitizer,
# and the libFuzzer targets for a bounded time. Uses ../shared/corpus when it is there.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
fuzz_seconds=${GENCODE_FUZZ_SECONDS:-60}
scripts/install_deps.sh

echo "== Release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

echo "== ASan + UBSan build and tests"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DGENCODE_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

echo "== libFuzzer (clang), ${fuzz_seconds}s per target"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DGENCODE_FUZZ=ON -DGENCODE_TOOLS=OFF -DGENCODE_TESTS=OFF >/dev/null
cmake --build build-fuzz -j"$jobs"
work=$(mktemp -d)
cp codec/fuzz/seeds/* "$work/"
build-fuzz/codec/fuzz_decode -max_total_time="$fuzz_seconds" -rss_limit_mb=2048 -timeout=10 \
  -print_final_stats=1 "$work" 2>&1 | tail -n 12
echo "== all tests passed"
