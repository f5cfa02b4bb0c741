#!/usr/bin/env bash
# Black-box tests of the gencode CLI: exit codes, messages, and encode/decode/info round trips.
# usage: cli_test.sh GENCODE_BINARY TESTDATA_DIR
set -u
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
check() {  # check NAME EXPECTED_STATUS COMMAND...
  local name=$1 want=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL $name: exit $got, wanted $want"; cat "$tmp/out" "$tmp/err"; failures=$((failures + 1))
  else
    echo "ok   $name"
  fi
}
expect_text() {  # expect_text NAME FILE PATTERN
  if ! grep -q -- "$3" "$2"; then echo "FAIL $1: '$3' not in output"; cat "$2"; failures=$((failures + 1)); fi
}

check help 0 "$bin" --help
expect_text help "$tmp/out" "gencode encode"
check no-command 2 "$bin"
check unknown-command 2 "$bin" frobnicate
check unknown-option 2 "$bin" encode "$data/samples/fandisk_points.ply" "$tmp/a.gnc" --frob
expect_text unknown-option "$tmp/err" "unknown option '--frob'"
check bits-too-big 2 "$bin" encode "$data/samples/fandisk_points.ply" "$tmp/a.gnc" --bits 31
expect_text bits-too-big "$tmp/err" "whole number from 1 to 30"
check bits-not-a-number 2 "$bin" encode "$data/samples/fandisk_points.ply" "$tmp/a.gnc" --bits 12x
check bits-missing 2 "$bin" encode "$data/samples/fandisk_points.ply" "$tmp/a.gnc" --bits
check missing-input 1 "$bin" encode "$tmp/nope.ply" "$tmp/a.gnc"
check encode 0 "$bin" encode "$data/samples/fandisk_points.ply" "$tmp/a.gnc" --bits 12
expect_text encode "$tmp/out" "vertices          6475"
check info 0 "$bin" info "$tmp/a.gnc"
check info-json 0 "$bin" info "$tmp/a.gnc" --json
for key in '"vertices": 6475' '"ambient_dimension": 3' '"bits": 12' '"bytes":' '"geometry_bytes":'; do
  expect_text info-json "$tmp/out" "$key"
done
for ext in ply obj off node; do
  check "decode-$ext" 0 "$bin" decode "$tmp/a.gnc" "$tmp/back.$ext"
  check "reencode-$ext" 0 "$bin" encode "$tmp/back.$ext" "$tmp/b.gnc" --bits 12 --quiet
  # Decoded positions lie on the grid: coding them again gives the same grid points, hence a
  # geometry section of the same size (the header's step may differ in its last bits).
  g1=$("$bin" info "$tmp/a.gnc" --json | grep -o '"geometry_bytes": [0-9]*')
  g2=$("$bin" info "$tmp/b.gnc" --json | grep -o '"geometry_bytes": [0-9]*')
  if [ "$g1" != "$g2" ]; then echo "FAIL reencode-$ext: $g1 vs $g2"; failures=$((failures + 1)); fi
done
check decode-bad-extension 1 "$bin" decode "$tmp/a.gnc" "$tmp/back.xyz"
head -c 20 "$tmp/a.gnc" >"$tmp/trunc.gnc"
check decode-truncated 1 "$bin" decode "$tmp/trunc.gnc" "$tmp/t.ply"
expect_text decode-truncated "$tmp/err" "error"
check info-not-a-stream 1 "$bin" info "$data/samples/fandisk_points.ply"
expect_text info-not-a-stream "$tmp/err" "not a GEncode stream"
# Meshes: cells are coded, decoded with their orientation, and written back.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nf 1 2 3\nf 2 4 3\nf 1 5 2\n' >"$tmp/tri.obj"
check encode-mesh 0 "$bin" encode "$tmp/tri.obj" "$tmp/tri.gnc" --verify
expect_text encode-mesh "$tmp/out" "cells             3 of dimension 2"
expect_text encode-mesh "$tmp/out" "cells and orientations identical"
check info-mesh 0 "$bin" info "$tmp/tri.gnc" --json
for key in '"cells": 3' '"cell_dimension": 2' '"connectivity_bytes":'; do expect_text info-mesh "$tmp/out" "$key"; done
check decode-mesh-obj 0 "$bin" decode "$tmp/tri.gnc" "$tmp/tri_back.obj"
[ "$(grep -c '^f ' "$tmp/tri_back.obj")" -eq 3 ] || { echo "FAIL decode-mesh-obj: 3 faces expected"; failures=$((failures + 1)); }
check decode-mesh-node 0 "$bin" decode "$tmp/tri.gnc" "$tmp/tri_back.node"
[ -f "$tmp/tri_back.ele" ] || { echo "FAIL decode-mesh-node: no .ele"; failures=$((failures + 1)); }
check reencode-mesh 0 "$bin" encode "$tmp/tri_back.obj" "$tmp/tri2.gnc" --quiet
# The coding method: chosen per mesh by default, or forced; info names it.
check encode-classic 0 "$bin" encode "$tmp/tri.obj" "$tmp/tri_c.gnc" --method classic --verify
expect_text encode-classic "$tmp/out" "classic method"
check info-classic 0 "$bin" info "$tmp/tri_c.gnc" --json
expect_text info-classic "$tmp/out" '"method": "classic"'
check encode-mixed 0 "$bin" encode "$tmp/tri.obj" "$tmp/tri_m.gnc" --method mixed --verify
expect_text encode-mixed "$tmp/out" "mixed method"
expect_text encode-mixed "$tmp/out" "cells and orientations identical"
check info-mixed 0 "$bin" info "$tmp/tri_m.gnc" --json
expect_text info-mixed "$tmp/out" '"method": "mixed"'
# No leftover vertex: format 0.9 leaves the kd-tree part out; --no-surface-points writes the
# same mesh for 0.8 decoders (a 0.6 stream here: binary32 grids, no other newer feature).
expect_text info-mixed "$tmp/out" '"version": "0.9"'
check encode-mixed-for-0.8 0 "$bin" encode "$tmp/tri.obj" "$tmp/tri_m8.gnc" --method mixed --no-surface-points --quiet
check info-mixed-for-0.8 0 "$bin" info "$tmp/tri_m8.gnc" --json
expect_text info-mixed-for-0.8 "$tmp/out" '"version": "0.6"'
[ "$(stat -c %s "$tmp/tri_m8.gnc")" -eq $(($(stat -c %s "$tmp/tri_m.gnc") + 7)) ] ||
  { echo "FAIL info-mixed-for-0.8: 7 bytes more than the 0.9 stream expected"; failures=$((failures + 1)); }
check decode-mixed 0 "$bin" decode "$tmp/tri_m.gnc" "$tmp/tri_m.obj"
[ "$(grep -c '^f ' "$tmp/tri_m.obj")" -eq 3 ] || { echo "FAIL decode-mixed: 3 faces expected"; failures=$((failures + 1)); }
check encode-bad-method 2 "$bin" encode "$tmp/tri.obj" "$tmp/x.gnc" --method fast
# --weld: a soup of the 3 triangles (9 vertices) and an unused vertex decode to the 5 used points.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 0\nv 0 0 1\nv 1 0 0\nv 9 9 9\nf 1 2 3\nf 4 5 6\nf 7 8 9\n' >"$tmp/soup.obj"
for method in classic mixed; do
  check "encode-weld-$method" 0 "$bin" encode "$tmp/soup.obj" "$tmp/soup.gnc" --weld --method "$method" --verify
  expect_text "encode-weld-$method" "$tmp/out" "welded            5 vertices coded"
  expect_text "encode-weld-$method" "$tmp/out" "cells and orientations identical"
  check "info-weld-$method" 0 "$bin" info "$tmp/soup.gnc" --json
  expect_text "info-weld-$method" "$tmp/out" '"vertices": 5'
done
for opts in "--prior distance" "--prior circumradius --range-precision regular" "--range-precision detailed" \
  "--range circumradius" "--range circumradius --range-precision 1.5" "--range-precision 2.0 --prior distance"; do
  # shellcheck disable=SC2086
  check "encode-options ($opts)" 0 "$bin" encode "$tmp/tri.obj" "$tmp/tri_o.gnc" $opts --verify
  expect_text "encode-options ($opts)" "$tmp/out" "cells and orientations identical"
done
check bad-prior 2 "$bin" encode "$tmp/tri.obj" "$tmp/x.gnc" --prior sideways
check bad-precision 2 "$bin" encode "$tmp/tri.obj" "$tmp/x.gnc" --range-precision 0.5
expect_text bad-precision "$tmp/err" "ratio above 1"
check bad-precision-word 2 "$bin" encode "$tmp/tri.obj" "$tmp/x.gnc" --range-precision fine
check bad-range-kind 2 "$bin" encode "$tmp/tri.obj" "$tmp/x.gnc" --range sideways
expect_text bad-range-kind "$tmp/err" "--range wants distance or circumradius"
check numeric-precision 0 "$bin" encode "$tmp/tri.obj" "$tmp/x.gnc" --range-precision 1.5
expect_text numeric-precision "$tmp/err" "range step 76672/65536 octaves of G"
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n' >"$tmp/quad.obj"
check encode-quad 0 "$bin" encode "$tmp/quad.obj" "$tmp/quad.gnc"
expect_text encode-quad "$tmp/err" "triangulated"
printf 'v 0 0 0\nv 1 0 0\nv 2 1 0\nl 1 2 3\n' >"$tmp/line.obj"
check encode-lines 0 "$bin" encode "$tmp/line.obj" "$tmp/line.gnc"
expect_text encode-lines "$tmp/out" "cells             2 of dimension 1"
# 4-D .node round trip.
printf '3 4 0 0\n0 0 0 0 0\n1 1 2 3 4\n2 -1 0.5 7 2\n' >"$tmp/p4.node"
check encode-4d 0 "$bin" encode "$tmp/p4.node" "$tmp/p4.gnc" --bits 16
check decode-4d 0 "$bin" decode "$tmp/p4.gnc" "$tmp/p4_back.node"
check info-4d 0 "$bin" info "$tmp/p4.gnc" --json
expect_text info-4d "$tmp/out" '"ambient_dimension": 4'
# A grid far from the origin (steps of 1.5e-8 at 2e6): float32 PLY coordinates would collapse it
# (spacing 0.125 there), so decode writes float64 and the round trip through .ply is exact.
printf 'v 2000000 2000000 0\nv 2000000.001 2000000 0\nv 2000000 2000000.001 0\nv 2000000.001 2000000.001 0.0001\nf 1 2 3\nf 2 4 3\n' >"$tmp/far.obj"
check encode-far 0 "$bin" encode "$tmp/far.obj" "$tmp/far.gnc" --bits 16
check decode-far-ply 0 "$bin" decode "$tmp/far.gnc" "$tmp/far.ply"
expect_text decode-far-ply "$tmp/far.ply" "property double x"
check encode-far-ply 0 "$bin" encode "$tmp/far.ply" "$tmp/far2.gnc" --bits 16 --verify
expect_text encode-far-ply "$tmp/out" "max error 0 (0.000 steps)"
printf 'v 0 nan 0\n' >"$tmp/nan.obj"
check encode-nan 1 "$bin" encode "$tmp/nan.obj" "$tmp/nan.gnc"
# glTF: compress, info, dump, decompress; options and their errors.
check compress 0 "$bin" compress "$data/gltf/Box.glb" "$tmp/box.glb" --report "$tmp/report.json"
expect_text compress "$tmp/err" "mesh 0 primitive 0: triangles, 24 vertices, 12 cells"
expect_text compress-report "$tmp/report.json" '"NORMAL":'
check compress-quiet 0 "$bin" compress "$data/gltf/Box.glb" "$tmp/box2.gltf" -qp 12 -qn 8 --quiet
[ -s "$tmp/err" ] && { echo "FAIL compress-quiet: stderr not empty"; failures=$((failures + 1)); }
[ -f "$tmp/box2.bin" ] || { echo "FAIL compress-gltf: no .bin beside the .gltf"; failures=$((failures + 1)); }
check compress-ranges 0 "$bin" compress "$data/gltf/Box.glb" "$tmp/box_r.glb" --range circumradius --range-precision 1.25
expect_text compress-ranges "$tmp/err" "range step 42196/65536"
check compress-ranges-decompress 0 "$bin" decompress "$tmp/box_r.glb" "$tmp/box_r_plain.glb" --quiet
check compress-bad-range 2 "$bin" compress "$data/gltf/Box.glb" "$tmp/x.glb" --range far
check gltf-info 0 "$bin" info "$tmp/box.glb"
expect_text gltf-info "$tmp/out" " method, stream "
check gltf-info-json 0 "$bin" info "$tmp/box.glb" --json
expect_text gltf-info-json "$tmp/out" '"stream_bytes":'
check gltf-dump 0 "$bin" dump "$tmp/box.glb"
expect_text gltf-dump "$tmp/out" "gencode-gltf-dump 1"
check decompress 0 "$bin" decompress "$tmp/box.glb" "$tmp/plain.glb"
check compress-again 0 "$bin" compress "$tmp/plain.glb" "$tmp/again.glb" --quiet
# Already-compressed input is decoded and coded again at the settings given (issue 14.2); an
# output larger than its input says which primitive and why.
check compress-compressed 0 "$bin" compress "$tmp/box.glb" "$tmp/twice.glb" -qp 8
expect_text compress-compressed "$tmp/err" "already EXT_gencode_compression: decoded, then coded again"
stream_bytes() { "$bin" info "$1" --json | grep -o '"stream_bytes": [0-9]*' | grep -o '[0-9]*$'; }
[ "$(stream_bytes "$tmp/twice.glb")" -lt "$(stream_bytes "$tmp/box.glb")" ] ||
  { echo "FAIL compress-compressed: -qp 8 is not smaller than -qp 14"; failures=$((failures + 1)); }
check compress-compressed-decodes 0 "$bin" decompress "$tmp/twice.glb" "$tmp/twice_plain.glb"
check compress-larger 0 "$bin" compress "$tmp/twice.glb" "$tmp/finer.glb" -qp 24
expect_text compress-larger "$tmp/err" "is larger than the input"
expect_text compress-larger "$tmp/err" "mesh 0 primitive 0 came EXT_gencode_compression-compressed in"
check compress-larger-fallback 0 "$bin" compress "$data/gltf/Box.glb" "$tmp/fallback.gltf" --fallback
expect_text compress-larger-fallback "$tmp/err" "is larger than the input.*--fallback keeps an uncompressed copy"
check compress-smaller-no-warning 0 "$bin" compress "$data/gltf/Box.glb" "$tmp/small.glb"
if grep -q "larger than" "$tmp/err"; then echo "FAIL compress-smaller-no-warning"; failures=$((failures + 1)); fi
check compress-draco 0 "$bin" compress "$data/gltf/Box_draco.glb" "$tmp/from_draco.glb" --quiet
check compress-bad-bits 2 "$bin" compress "$data/gltf/Box.glb" "$tmp/x.glb" -qn 1
expect_text compress-bad-bits "$tmp/err" "from 2 to 30"
check compress-option-of-compress 2 "$bin" decompress "$tmp/box.glb" "$tmp/x.glb" -qp 12
check compress-not-gltf 2 "$bin" compress "$data/samples/fandisk_points.ply" "$tmp/x.glb"
check compress-missing 1 "$bin" compress "$tmp/nope.glb" "$tmp/x.glb"
printf 'glTF\002\000\000\000' >"$tmp/broken.glb"
check decompress-broken 1 "$bin" decompress "$tmp/broken.glb" "$tmp/x.glb"
# Writes that cannot lose data (issue 14.4): a failed write leaves no file, no temporary, and
# exits non-zero; compressing a file onto itself replaces it with a complete output only.
check compress-missing-folder 1 "$bin" compress "$data/gltf/Box.glb" "$tmp/no/such/box.glb"
expect_text compress-missing-folder "$tmp/err" "cannot create"
check encode-missing-folder 1 "$bin" encode "$tmp/tri.obj" "$tmp/no/such/tri.gnc"
check decode-missing-folder 1 "$bin" decode "$tmp/tri.gnc" "$tmp/no/such/tri.ply"
check report-missing-folder 1 "$bin" compress "$data/gltf/Box.glb" "$tmp/box_rep.glb" --report "$tmp/no/r.json" --quiet
cp "$data/gltf/Box.glb" "$tmp/self.glb"
check compress-onto-itself 0 "$bin" compress "$tmp/self.glb" "$tmp/self.glb" --quiet
check compress-onto-itself-decodes 0 "$bin" decompress "$tmp/self.glb" "$tmp/self_plain.glb" --quiet
"$bin" compress "$data/gltf/Box.glb" "$tmp/selfg.gltf" --quiet && "$bin" decompress "$tmp/selfg.gltf" "$tmp/selfg.gltf" --quiet
check gltf-onto-itself 0 "$bin" compress "$tmp/selfg.gltf" "$tmp/selfg.gltf" --quiet
check gltf-onto-itself-decodes 0 "$bin" dump "$tmp/selfg.gltf"
# --keep-quantization: the int16 positions decompress as the same int16 values (bounds of
# -32767..32767, where the default path writes floats of -1..1); exactness is the gtest's.
check keep-quantization 0 "$bin" compress "$data/gltf_encodings/Box_quantized.glb" "$tmp/kq.glb" --keep-quantization
check keep-quantization-decodes 0 "$bin" decompress "$tmp/kq.glb" "$tmp/kq_plain.gltf" --quiet
"$bin" compress "$data/gltf_encodings/Box_quantized.glb" "$tmp/dq.glb" --quiet
"$bin" decompress "$tmp/dq.glb" "$tmp/dq_plain.gltf" --quiet
grep -q '"min":\[-32767,-32767,-32767\]' <(tr -d ' \n' <"$tmp/kq_plain.gltf") ||
  { echo "FAIL keep-quantization: the positions are not the int16 grid"; failures=$((failures + 1)); }
grep -q '"min":\[-32767' <(tr -d ' \n' <"$tmp/dq_plain.gltf") &&
  { echo "FAIL keep-quantization: the default path kept the int16 grid too"; failures=$((failures + 1)); }
# Batches (issue 14.5): a folder or several files into a folder, -j N; the outputs are those of
# one file at a time, byte for byte; a bad file fails alone (exit 1, no output of its own).
check batch-serial 0 "$bin" compress "$data/gltf" "$tmp/batch1/" -j 1
expect_text batch-serial "$tmp/out" "^total .*0 failed"
expect_text batch-serial "$tmp/out" "CesiumMan/CesiumMan.glb "
check batch-parallel 0 "$bin" compress "$data/gltf" "$tmp/batch2" -j 2 --quiet
[ -s "$tmp/out" ] && { echo "FAIL batch-parallel: --quiet printed a table"; failures=$((failures + 1)); }
if diff -r "$tmp/batch1" "$tmp/batch2" >/dev/null && [ "$(find "$tmp/batch1" -name '*.gl*' | wc -l)" -ge 5 ]; then
  echo "ok   batch-identical"
else
  echo "FAIL batch-identical: -j 1 and -j 2 outputs differ (or are missing)"; failures=$((failures + 1))
fi
"$bin" compress "$data/gltf/CesiumMan/CesiumMan.glb" "$tmp/cesium_single.glb" --quiet
cmp -s "$tmp/cesium_single.glb" "$tmp/batch2/CesiumMan/CesiumMan.glb" ||
  { echo "FAIL batch-equals-single: the batch output differs from compress on the file alone"; failures=$((failures + 1)); }
check single-parallel 0 "$bin" compress "$data/gltf/CesiumMan/CesiumMan.glb" "$tmp/cesium_j3.glb" -j 3 --quiet
cmp -s "$tmp/cesium_single.glb" "$tmp/cesium_j3.glb" ||
  { echo "FAIL single-parallel: -j 3 differs from -j 1"; failures=$((failures + 1)); }
# One primitive (CesiumMan has one): -j 2 runs the parts of its encode at once (both methods'
# first passes, the attributes and their trials), same bytes.
check single-primitive-j2 0 "$bin" compress "$data/gltf/CesiumMan/CesiumMan.glb" "$tmp/cesium_j2.glb" -j 2 --quiet
cmp -s "$tmp/cesium_single.glb" "$tmp/cesium_j2.glb" ||
  { echo "FAIL single-primitive-j2: -j 2 differs from -j 1"; failures=$((failures + 1)); }
check single-primitive-j2-weld 0 "$bin" compress "$data/gltf/CesiumMan/CesiumMan.glb" "$tmp/cesium_w2.glb" -j 2 --weld --quiet
"$bin" compress "$data/gltf/CesiumMan/CesiumMan.glb" "$tmp/cesium_w1.glb" --weld --quiet
cmp -s "$tmp/cesium_w1.glb" "$tmp/cesium_w2.glb" ||
  { echo "FAIL single-primitive-j2-weld: -j 2 differs from -j 1"; failures=$((failures + 1)); }
check batch-files 0 "$bin" compress "$data/gltf/Box.glb" "$data/gltf/Box_draco.glb" "$tmp/several/"
[ -f "$tmp/several/Box.glb" ] && [ -f "$tmp/several/Box_draco.glb" ] ||
  { echo "FAIL batch-files: outputs missing"; failures=$((failures + 1)); }
mkdir -p "$tmp/mixed_in"
cp "$data/gltf/Box.glb" "$tmp/mixed_in/good.glb"
head -c 300 "$data/gltf/Box.glb" >"$tmp/mixed_in/bad.glb"
check batch-one-bad 1 "$bin" compress "$tmp/mixed_in" "$tmp/mixed_out" -j 2
expect_text batch-one-bad "$tmp/err" "error: .*bad.glb"
expect_text batch-one-bad "$tmp/out" "bad.glb .*failed"
[ -f "$tmp/mixed_out/good.glb" ] || { echo "FAIL batch-one-bad: the good file has no output"; failures=$((failures + 1)); }
[ "$(ls -A "$tmp/mixed_out")" = good.glb ] ||
  { echo "FAIL batch-one-bad: left behind: $(ls -A "$tmp/mixed_out")"; failures=$((failures + 1)); }
check batch-decompress 0 "$bin" decompress "$tmp/batch1" "$tmp/batch_plain" -j 2 --quiet
[ -f "$tmp/batch_plain/CesiumMan/CesiumMan.glb" ] || { echo "FAIL batch-decompress"; failures=$((failures + 1)); }
check batch-same-output 2 "$bin" compress "$data/gltf/Box.glb" "$tmp/several/Box.glb" "$tmp/clash/"
expect_text batch-same-output "$tmp/err" "would both be written"
check batch-out-not-folder 2 "$bin" compress "$data/gltf" "$tmp/small.glb"
check batch-bad-jobs 2 "$bin" compress "$data/gltf" "$tmp/x/" -j 0
if ls -A "$tmp" | grep -q 'tmp-'; then echo "FAIL temporaries left behind: $(ls -A "$tmp" | grep tmp-)"; failures=$((failures + 1)); fi
[ "$failures" -eq 0 ] && echo "all CLI tests passed" || { echo "$failures CLI test(s) failed"; exit 1; }
