#!/usr/bin/env bash
# Builds the WebAssembly decoder with Debian's Emscripten (apt-get install emscripten) into
# web/dist/gencode_decoder.wasm (the full module) and web/dist/gencode_core.wasm (the core
# module: no classic connectivity decoder, see CMakeLists.txt), and prints their sizes (raw and brotli).
#   web/build.sh [BUILD_DIR]        (default: build-wasm at the repository's root)
# Environment: GENCODE_WASM_OPT (the full module's, default -O2: as fast as -O3 here, and smaller),
# GENCODE_WASM_CORE_OPT (the core module's compile options, a ;-list; default in CMakeLists.txt),
# GENCODE_WASM_SIMD (ON/OFF, default OFF).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../build-wasm}"
# Debian's emcc runs under the machine's node, which may not search Debian's node modules.
export NODE_PATH="${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs"
opt="${GENCODE_WASM_OPT:--O2}"
simd="${GENCODE_WASM_SIMD:-OFF}"
# Unset: back to CMakeLists.txt's default (the cache would keep an earlier run's value).
core_opt=(-UGENCODE_WASM_CORE_OPT)
if [ -n "${GENCODE_WASM_CORE_OPT:-}" ]; then core_opt=("-DGENCODE_WASM_CORE_OPT=$GENCODE_WASM_CORE_OPT"); fi
emcmake cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "-DGENCODE_WASM_OPT=$opt" \
  "-DGENCODE_WASM_SIMD=$simd" "${core_opt[@]}" -DCMAKE_CROSSCOMPILING_EMULATOR=node -Wno-dev >/dev/null
cmake --build "$build" -j"$(nproc)"
mkdir -p "$here/dist"
for m in gencode_decoder gencode_core; do
  cp "$build/$m.wasm" "$here/dist/$m.wasm"
  raw=$(stat -c %s "$here/dist/$m.wasm")
  if command -v brotli >/dev/null; then
    echo "web/dist/$m.wasm: $raw bytes, $(brotli -c -q 11 "$here/dist/$m.wasm" | wc -c) brotli"
  else
    echo "web/dist/$m.wasm: $raw bytes"
  fi
done
if command -v brotli >/dev/null; then
  glue=$(brotli -c -q 11 "$here/src/gencode.js" | wc -c)
  line="src/gencode.js: $glue brotli"
  # What a page's bundler ships: the glue minified (terser, a devDependency), when installed.
  if [ -f "$here/node_modules/terser/bin/terser" ]; then
    min=$(node "$here/node_modules/terser/bin/terser" "$here/src/gencode.js" --module -c -m | brotli -c -q 11 | wc -c)
    line="$line, $min brotli minified (terser -c -m)"
  fi
  echo "$line"
fi
