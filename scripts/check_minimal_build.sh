#!/usr/bin/env bash
# Checks a build without the tracer and the window (make test-minimal): it renders the default
# scene, and `trace` and `view` fail in one line that says why.
set -euo pipefail
vitrum=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$vitrum" render --size 160x90 --out "$out/frame.png" >/dev/null
[[ -s $out/frame.png ]] || { echo "minimal build: render wrote no picture" >&2; exit 1; }
if "$vitrum" trace --size 16x9 --out "$out/trace.png" 2>"$out/err"; then
    echo "minimal build: trace succeeded without the tracer" >&2
    exit 1
fi
grep -q "built without the reference tracer" "$out/err" ||
    { echo "minimal build: trace's error does not say why: $(cat "$out/err")" >&2; exit 1; }
[[ $(wc -l <"$out/err") -eq 1 ]] || { echo "minimal build: more than one line" >&2; exit 1; }
[[ ! -e $out/trace.png ]] || { echo "minimal build: trace left a file" >&2; exit 1; }
if DISPLAY=:0 "$vitrum" view --frames 1 2>"$out/err"; then
    echo "minimal build: view succeeded without the window" >&2
    exit 1
fi
grep -q "built without its viewer" "$out/err" ||
    { echo "minimal build: view's error does not say why: $(cat "$out/err")" >&2; exit 1; }
[[ $(wc -l <"$out/err") -eq 1 ]] || { echo "minimal build: view printed more than one line" >&2; exit 1; }
echo "minimal build (no tracer, no window): renders; trace and view say they are not built"
