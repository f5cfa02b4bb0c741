#!/usr/bin/env bash
# Conformance runner: checks any GEncode decoder against the fixtures.
#   conformance/run.sh "DECODER_COMMAND" [STREAMS_DIR]
# DECODER_COMMAND is run as `DECODER_COMMAND FILE` for every FILE.gnc (a raw stream) and
# FILE.glb (a glTF asset using EXT_gencode_compression) in DIR/valid and DIR/invalid; it must
# print the canonical dump (formats in conformance/README.md: the stream dump for .gnc, the glTF
# dump for .glb) and exit 0 for a valid file, and exit non-zero for an invalid one. For each
# valid/NAME the dump must equal valid/NAME.txt byte for byte; for each invalid/NAME the command
# must fail, and its stderr must contain the text in invalid/NAME.err (the reference decoder's
# message; other decoders may word errors their own way, so pass --any-error to check only the
# exit status).
set -u
decoder=$1
dir=${2:-$(dirname "$0")/streams}
any_error=0
[ "${3:-}" = "--any-error" ] && any_error=1
pass=0 failed=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
shopt -s nullglob
for f in "$dir"/valid/*.gnc "$dir"/valid/*.glb; do
  name=$(basename "$f")
  if $decoder "$f" >"$tmp/out" 2>"$tmp/err" && cmp -s "$tmp/out" "${f%.*}.txt"; then
    pass=$((pass + 1))
  else
    echo "FAIL valid/$name"; head -c 400 "$tmp/err"; diff "${f%.*}.txt" "$tmp/out" | head -5
    failed=$((failed + 1))
  fi
done
for f in "$dir"/invalid/*.gnc "$dir"/invalid/*.glb; do
  name=$(basename "$f")
  if $decoder "$f" >"$tmp/out" 2>"$tmp/err"; then
    echo "FAIL invalid/$name: decoded without an error"; failed=$((failed + 1))
  elif [ $any_error -eq 0 ] && ! grep -qF -- "$(cat "${f%.*}.err")" "$tmp/err"; then
    echo "FAIL invalid/$name: wanted '$(cat "${f%.*}.err")', got '$(cat "$tmp/err")'"; failed=$((failed + 1))
  else
    pass=$((pass + 1))
  fi
done
echo "conformance: $pass passed, $failed failed"
[ $failed -eq 0 ] && [ $pass -gt 0 ]
