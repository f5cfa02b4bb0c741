#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build Release, run the main job on the sample
# shipped in testdata/samples: encode a point cloud, decode it, print the report, and compare
# with Draco's kd-tree coder on the same points and quantisation.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
out=$(mktemp -d)
build/gltf_tool/gencode encode testdata/samples/fandisk_points.ply "$out/fandisk.gnc" --bits 12
build/gltf_tool/gencode info "$out/fandisk.gnc"
build/gltf_tool/gencode decode "$out/fandisk.gnc" "$out/fandisk_decoded.ply"
echo
build/gltf_tool/gencode_bench --bits 12 --repeats 5 testdata/samples/fandisk_points.ply
echo "outputs in $out"
