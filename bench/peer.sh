#!/usr/bin/env bash
# vitrum against three.js's Reflector on the peer room of ../shared/peer-threejs, in one run:
# vitrum, three.js, vitrum again (so that the machine's drift shows), 1280x720, 256² mirror
# images, one bounce, no mirrors and 12. Writes bench/results/peer.md, which bench/run.sh puts
# into BENCHMARKS.md. About 4 minutes.
#   bench/peer.sh [BUILD_DIR] [PEER_DIR]
# PEER_DIR is a writable copy of ../shared/peer-threejs set up by its setup.sh (Chromium, npm
# packages, the scenes); by default /tmp/peer-threejs, made here when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
peer=${2:-/tmp/peer-threejs}
vitrum=$build/apps/vitrum/vitrum
results=bench/results
mkdir -p "$results"
if [[ ! -f "$peer/scenes/room_mirrors_12.gltf" || ! -d "$peer/node_modules" ]]; then
    echo "peer: setting up $peer (../shared/peer-threejs/setup.sh: Chromium, npm packages)" >&2
    rm -rf "$peer"
    cp -r ../shared/peer-threejs "$peer"
    chmod -R u+w "$peer"
    (cd "$peer" && sh setup.sh >&2)
fi

# One vitrum pass: the median ms of no mirrors and of 12, as "a b".
vitrum_pass() {
    local medians=()
    for n in 0 12; do
        "$vitrum" bench scene "$peer/scenes/room_mirrors_$n.gltf" --camera bench --size 1280x720 \
            --portal-res 256 --max-depth 1 --frames 200 --json "$results/peer-vitrum-$1-$n.json" \
            >/dev/null
        medians+=("$(python3 -c 'import json, sys; print("%.2f" % json.load(open(sys.argv[1]))["ms"]["median"])' \
            "$results/peer-vitrum-$1-$n.json")")
    done
    echo "${medians[*]}"
}

echo "peer: vitrum" >&2
read -r before0 before12 <<<"$(vitrum_pass before)"
echo "peer: three.js (node run.js --backend llvmpipe --n 0,12 --r 256 --repeat 3 --shot none)" >&2
(cd "$peer" && node run.js --backend llvmpipe --n 0,12 --r 256 --repeat 3 --shot none \
    --out peer-three.json >/dev/null)
read -r three0 three12 <<<"$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
rows = {r["n"]: r["median_ms"] for r in d["results"] if r["r"] == 256}
print("%.2f %.2f" % (rows[0], rows[12]))' "$peer/peer-three.json")"
echo "peer: vitrum again" >&2
read -r after0 after12 <<<"$(vitrum_pass after)"

python3 - "$results/peer.md" "$before0" "$before12" "$three0" "$three12" "$after0" "$after12" \
    "$(date -u +%Y-%m-%dT%H:%MZ)" <<'PY'
import sys
out, b0, b12, t0, t12, a0, a12, when = sys.argv[1:]
b0, b12, t0, t12, a0, a12 = map(float, (b0, b12, t0, t12, a0, a12))
v0, v12 = (b0 + a0) / 2, (b12 + a12) / 2
with open(out, "w") as f:
    f.write(f"""Measured {when} by `bench/peer.sh`: vitrum, then three.js r187 (Chromium, ANGLE on
the same llvmpipe; `node run.js --backend llvmpipe --n 0,12 --r 256 --repeat 3 --shot none`,
best of 3 rounds), then vitrum again; each vitrum figure the median of 200 frames of
`vitrum bench scene PEER/scenes/room_mirrors_N.gltf --camera bench --size 1280x720
--portal-res 256 --max-depth 1 --frames 200`.

| mirrors | vitrum before, ms | three.js, ms | vitrum after, ms | vitrum ÷ three.js |
|---|---|---|---|---|
| 0 | {b0:.2f} | {t0:.2f} | {a0:.2f} | {v0 / t0:.2f} |
| 12 | {b12:.2f} | {t12:.2f} | {a12:.2f} | {v12 / t12:.2f} |

fps(12) ÷ fps(0): vitrum {v0 / v12:.2f}, three.js {t0 / t12:.2f} (aim: vitrum ≤ 0.5 of three.js's
frame, and fps(12) ÷ fps(0) ≥ 0.6).
""")
PY
cat "$results/peer.md"
