#!/usr/bin/env bash
# Builds the WebAssembly decoder with Debian's Emscripten (apt-get install emscripten) into
# web/dist/gencode_decoder.wasm, and prints its size (raw and brotli).
#   web/build.sh [BUILD_DIR]        (default: build-wasm at the repository's root)
# Environment: GENCODE_WASM_OPT (default -O2: as fast as -O3 here, and smaller), GENCODE_WASM_SIMD (ON/OFF, default OFF).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../build-wasm}"
# Debian's emcc runs under the machine's node, which may not search Debian's node modules.
export NODE_PATH="${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs"
opt="${GENCODE_WASM_OPT:--O2}"
simd="${GENCODE_WASM_SIMD:-OFF}"
emcmake cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "-DGENCODE_WASM_OPT=$opt" \
  "-DGENCODE_WASM_SIMD=$simd" -DCMAKE_CROSSCOMPILING_EMULATOR=node -Wno-dev >/dev/null
cmake --build "$build" -j"$(nproc)"
mkdir -p "$here/dist"
cp "$build/gencode_decoder.wasm" "$here/dist/gencode_decoder.wasm"
raw=$(stat -c %s "$here/dist/gencode_decoder.wasm")
if command -v brotli >/dev/null; then
  br=$(brotli -c -q 11 "$here/dist/gencode_decoder.wasm" | wc -c)
  glue=$(cat "$here/src/gencode.js" | brotli -c -q 11 | wc -c)
  echo "web/dist/gencode_decoder.wasm: $raw bytes, $br brotli; src/gencode.js: $glue brotli"
else
  echo "web/dist/gencode_decoder.wasm: $raw bytes"
fi
