#!/usr/bin/env bash
# Conformance runner: checks any GEncode decoder against the fixtures.
#   conformance/run.sh "DECODER_COMMAND" [STREAMS_DIR]
# DECODER_COMMAND is run as `DECODER_COMMAND FILE.gnc`; it must print the canonical dump
# (format in conformance/README.md) and exit 0 for a valid stream, and exit non-zero for an
# invalid one. For each valid/NAME.gnc the dump must equal valid/NAME.txt byte for byte; for each
# invalid/NAME.gnc the command must fail, and its stderr must contain the text in
# invalid/NAME.err (the reference decoder's message; other decoders may word errors their own
# way, so pass --any-error to check only the exit status).
set -u
decoder=$1
dir=${2:-$(dirname "$0")/streams}
any_error=0
[ "${3:-}" = "--any-error" ] && any_error=1
pass=0 failed=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in "$dir"/valid/*.gnc; do
  name=$(basename "$f" .gnc)
  if $decoder "$f" >"$tmp/out" 2>"$tmp/err" && cmp -s "$tmp/out" "${f%.gnc}.txt"; then
    pass=$((pass + 1))
  else
    echo "FAIL valid/$name"; head -c 400 "$tmp/err"; diff "${f%.gnc}.txt" "$tmp/out" | head -5
    failed=$((failed + 1))
  fi
done
for f in "$dir"/invalid/*.gnc; do
  name=$(basename "$f" .gnc)
  if $decoder "$f" >"$tmp/out" 2>"$tmp/err"; then
    echo "FAIL invalid/$name: decoded without an error"; failed=$((failed + 1))
  elif [ $any_error -eq 0 ] && ! grep -qF -- "$(cat "${f%.gnc}.err")" "$tmp/err"; then
    echo "FAIL invalid/$name: wanted '$(cat "${f%.gnc}.err")', got '$(cat "$tmp/err")'"; failed=$((failed + 1))
  else
    pass=$((pass + 1))
  fi
done
echo "conformance: $pass passed, $failed failed"
[ $failed -eq 0 ] && [ $pass -gt 0 ]
