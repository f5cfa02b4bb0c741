#!/usr/bin/env bash
# Compresses and decompresses every glTF asset given (directories are searched), and checks with
# the Khronos glTF-Validator that neither output has more errors than the input had.
#   gltf_validator_test.sh GENCODE VALIDATOR_DIR DIR_OR_FILE...
set -euo pipefail
gencode=$1 validator_dir=$2
shift 2
here=$(cd "$(dirname "$0")/../.." && pwd)
validate() { GLTF_VALIDATOR_DIR="$validator_dir" node "$here/scripts/gltf_validate.js" "$1"; }
errors() { validate "$1" | awk 'NR == 1 { print $1 }'; }  # awk reads it all: no SIGPIPE under pipefail
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
checked=0 failed=0
while IFS= read -r f; do
  name=$(basename "${f%.*}")
  before=$(errors "$f")
  for out in "$tmp/$name.glb" "$tmp/${name}_sep.gltf"; do
    # The .gltf output also carries the uncompressed fallback (a second buffer).
    opts=()
    [ "${out##*.}" = gltf ] && opts=(--fallback)
    "$gencode" compress "$f" "$out" --quiet "${opts[@]}"
    back="${out%.*}_plain.${out##*.}"
    "$gencode" decompress "$out" "$back" --quiet
    for g in "$out" "$back"; do
      e=$(errors "$g")
      if [ "$e" -gt "$before" ]; then
        echo "FAIL $f -> $(basename "$g"): $e validator errors, the input had $before"; validate "$g" | head -n 20
        failed=$((failed + 1))
      fi
      checked=$((checked + 1))
    done
  done
  echo "ok $f (input errors $before)"
done < <(for d in "$@"; do [ -e "$d" ] && find "$d" \( -name '*.gltf' -o -name '*.glb' \); done | sort)
echo "validator: $checked outputs checked, $failed failed"
[ "$failed" -eq 0 ] && [ "$checked" -gt 0 ]
