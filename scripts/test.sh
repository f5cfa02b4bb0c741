#!/usr/bin/env bash
# Quick start, step 2: install what is missing, build, run the whole test suite: the unit and
# round-trip tests (Release, with g++ and with clang: the checked-in conformance streams pin the
# decoder's output on both), the same tests under AddressSanitizer + UndefinedBehaviorSanitizer,
# and the libFuzzer targets for a bounded time. Uses ../shared/corpus when it is there.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
fuzz_seconds=${GENCODE_FUZZ_SECONDS:-60}
scripts/install_deps.sh

echo "== the sources follow .clang-format"
clang-format --dry-run --Werror $(git ls-files 'codec/*.cpp' 'codec/*.h' 'gltf_tool/*.cpp' 'gltf_tool/*.h' \
  'conformance/*.cpp' 'web/src/cpp/*.cpp')

echo "== Release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

# == web: the WebAssembly decoder (web/build.sh: Debian's Emscripten, the codec's own sources),
# checked against the native `gencode` of the Release build above; the three.js plugin and the
# glTF-Transform extension on every corpus asset, rendered in headless Chromium (web/README.md).
echo "== web: WebAssembly decoder, three.js plugin, glTF-Transform, headless Chromium"
web/build.sh "$PWD/build-wasm"
GENCODE="$(find "$PWD/build" -name gencode -type f -perm -u+x | sort | head -n 1)"
(cd web && GENCODE="$GENCODE" node --test test/*.test.js)
# == end web

echo "== clang Release build and tests (the conformance streams decode bit for bit alike)"
CC=clang CXX=clang++ cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build-clang -j"$jobs"
ctest --test-dir build-clang --output-on-failure -j"$jobs"
echo "-- g++ and clang encoders write the same streams (both methods)"
same_work=$(mktemp -d)
for f in testdata/surfaces/*.obj testdata/reconstructable/*.obj ../shared/corpus/surfaces/horse.obj; do
  [ -f "$f" ] || continue
  for method in classic mixed; do
    build/gltf_tool/gencode encode "$f" "$same_work/gcc.gnc" --method "$method" --quiet
    build-clang/gltf_tool/gencode encode "$f" "$same_work/clang.gnc" --method "$method" --quiet
    cmp "$same_work/gcc.gnc" "$same_work/clang.gnc" || { echo "g++ and clang streams differ: $f ($method)"; exit 1; }
  done
done
rm -rf "$same_work"

echo "== decoder coverage: every decoder line (and the caps' outcomes) run by some fixture (conformance/coverage/)"
cmake -S . -B build-cov -DGENCODE_COVERAGE=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build-cov -j"$jobs" --target gencode
ctest --test-dir build-cov -R decoder_coverage --output-on-failure

echo "== ASan + UBSan build and tests"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DGENCODE_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

echo "== libFuzzer (clang), ${fuzz_seconds}s per target"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DGENCODE_FUZZ=ON -DGENCODE_TOOLS=OFF -DGENCODE_TESTS=OFF >/dev/null
cmake --build build-fuzz -j"$jobs"
work=$(mktemp -d)
mkdir -p "$work/decode" "$work/mesh_io" "$work/gltf_decompress"
# Seeds named by their path: fixture names repeat across the fixture directories.
for f in conformance/streams/*/*.gnc conformance/attributes/*/*.gnc; do cp "$f" "$work/decode/$(echo "$f" | tr / _)"; done
# glTF binding seeds: control bytes (triangles, u16 indices, the stream's vertex and triangle
# counts where they fit, float attributes, ids 0 1 2), then a conformance stream.
for f in conformance/attributes/valid/*.gnc; do
  { printf '\000\000\030\000\000\000\014\020'; cat "$f"; } >"$work/gltf_decompress/$(basename "$f")"
done
# Mesh reader seeds: the format selector byte (obj off ply node mesh = 0..4), then the file.
i=0
for f in testdata/formats/*; do
  case "$f" in *.obj) s=0;; *.off) s=1;; *.ply) s=2;; *.node) s=3;; *.mesh) s=4;; *) continue;; esac
  { printf "\\$(printf '%03o' "$s")"; cat "$f"; } >"$work/mesh_io/seed$i"
  i=$((i + 1))
done
for target in decode mesh_io gltf_decompress; do
  echo "-- fuzz_$target"
  build-fuzz/fuzz_"$target" -max_total_time="$fuzz_seconds" -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 "$work/$target" 2>&1 | tail -n 4
done
echo "== all tests passed"
