#!/usr/bin/env bash
# The installed tree as an engine meets it: `cmake --install` into a temporary prefix, the
# consumer project (consumer/) configured and built against it with find_package(gencode), its
# glTF decoder run on conformance fixtures (the decoded model, written out, must dump exactly as
# the fixture's .txt says), its stream decoder on a stream fixture (the vertices of the dump),
# and the stream decoder built once more from the pkg-config file alone.
#   install_consumer_test.sh BUILD_DIR SOURCE_DIR [EXTRA_FLAGS]
# EXTRA_FLAGS: compile and link flags the consumer needs to link the installed libraries (a
# sanitizer build's -fsanitize=...).
set -euo pipefail
build=$1 src=$2 extra=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A failing step says which, with the tail of its log (the steps' output goes to logs).
trap 'echo "FAIL: line $LINENO: $BASH_COMMAND"; tail -n 30 "$tmp"/*.log 2>/dev/null' ERR
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log"
for f in bin/gencode include/gencode.h include/gencode/gltf_transcoder.h; do
  [ -e "$prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
cmake -S "$src/gltf_tool/test/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$extra" -DCMAKE_EXE_LINKER_FLAGS="$extra" \
  >"$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/consumer" -j2 >"$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
failed=0
for name in box simple_skin morph_cube_tangents; do
  fixture=$src/conformance/gltf/valid/$name.glb
  "$tmp/consumer/decode_gltf" "$fixture" "$tmp/$name.glb" >"$tmp/$name.out"
  grep -q "mesh 0 primitive 0: [1-9][0-9]* vertices" "$tmp/$name.out" || { echo "FAIL $name: nothing decoded"; failed=1; }
  if "$prefix/bin/gencode" dump "$tmp/$name.glb" | diff -q - "${fixture%.glb}.txt" >/dev/null; then
    echo "ok   $name: decoded by the consumer, dump identical to the fixture's"
  else
    echo "FAIL $name: the consumer's decoded asset differs from the fixture's dump"; failed=1
  fi
done
# The first valid stream fixture, by a glob: `ls | head -n 1` failed now and then under pipefail
# (ls killed by SIGPIPE once head had its line).
streams=("$src"/conformance/streams/valid/*.gnc)
stream=${streams[0]}
check_stream() {  # check_stream DECODER
  if diff -q <("$1" "$stream") <(grep '^v ' "${stream%.gnc}.txt") >/dev/null; then
    echo "ok   $(basename "$1") on $(basename "$stream")"
  else
    echo "FAIL $(basename "$1"): vertices differ from $(basename "${stream%.gnc}.txt")"; failed=1
  fi
}
check_stream "$tmp/consumer/decode_stream"
# pkg-config: the raw-stream decoder from gencode.pc alone.
pcdir=$(dirname "$(find "$prefix" -name gencode.pc | head -n 1)")
# shellcheck disable=SC2046,SC2086
c++ -std=c++17 -O1 $extra "$src/gltf_tool/test/consumer/decode_stream.cpp" -o "$tmp/decode_stream_pc" \
  $(PKG_CONFIG_PATH=$pcdir pkg-config --cflags --libs gencode)
check_stream "$tmp/decode_stream_pc"
PKG_CONFIG_PATH=$pcdir pkg-config --exists gencode-gltf || { echo "FAIL: no gencode-gltf.pc"; failed=1; }
[ "$failed" -eq 0 ] && echo "install consumer: all passed"
exit "$failed"
