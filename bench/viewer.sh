#!/usr/bin/env bash
# The viewer's frame rate in a window: `vitrum view` on the default scene at 1280x720 under a
# virtual X display (Xvfb), the panel shown and hidden, the image cache off and on, each pair
# run in turn (A B A B) for ROUNDS rounds; prints a Markdown table of the medians. Used by
# bench/run.sh; or: bench/viewer.sh [BUILD_DIR] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
vitrum=${1:-build}/apps/vitrum/vitrum
rounds=${2:-3}
frames=120
work=$(mktemp -d)
Xvfb -displayfd 3 -screen 0 1280x720x24 -nolisten tcp 3>"$work/display" 2>/dev/null &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; wait $xvfb 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 100); do [[ -s "$work/display" ]] && break; sleep 0.1; done
export DISPLAY=:$(head -n1 "$work/display")

# frame_ms ARGS...: the median frame time that `vitrum view --frames N` prints, in ms.
frame_ms() {
    "$vitrum" view --frames "$frames" --no-vsync "$@" | sed -n 's/^view: .* median \([0-9.]*\) ms .*/\1/p'
}

echo "Measured $(date -u +%Y-%m-%dT%H:%MZ) from commit $(git rev-parse --short HEAD) by"
echo "\`bench/viewer.sh\`: \`vitrum view --frames $frames --no-vsync [--no-panel] [--cache]\`"
echo "at 1280x720 under Xvfb, each frame from input to swap; medians over the frames of a run,"
echo "the panel shown and hidden run in turn, $rounds rounds; the ratio is shown ÷ hidden per round."
echo
echo "| image cache | round | panel shown, ms (fps) | panel hidden, ms (fps) | shown ÷ hidden |"
echo "|---|---|---|---|---|"
for cache in off on; do
    extra=()
    [[ $cache == on ]] && extra=(--cache)
    for round in $(seq "$rounds"); do
        shown=$(frame_ms "${extra[@]}")
        hidden=$(frame_ms --no-panel "${extra[@]}")
        awk -v c="$cache" -v r="$round" -v s="$shown" -v h="$hidden" 'BEGIN {
            printf "| %s | %d | %.2f (%.1f) | %.2f (%.1f) | %.3f |\n", c, r, s, 1000 / s, h, 1000 / h, s / h }'
    done
done
