#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build Release, run the main job on the sample
# shipped in testdata/gltf: compress a glTF asset (EXT_gencode_compression), print its report,
# decompress it again, and set its sizes beside draco_transcoder's at the same quantisation.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
out=$(mktemp -d)
sample=testdata/gltf/CesiumMan/CesiumMan.glb
build/gltf_tool/gencode compress "$sample" "$out/CesiumMan.glb" --report "$out/report.json"
echo
build/gltf_tool/gencode info "$out/CesiumMan.glb"
build/gltf_tool/gencode decompress "$out/CesiumMan.glb" "$out/CesiumMan_decoded.glb"
echo
echo "GEncode / Draco, bytes per section (draco_transcoder -qp 14 -qn 10 -qt 12 -qc 8 -qtg 10 -qw 8 -qg 12):"
build/gltf_tool/gencode_gltf_bench "$sample"
echo "outputs in $out (report.json is the machine-readable report)"
