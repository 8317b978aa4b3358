#!/usr/bin/env bash
# The soak (issue 13): 3000 frames of 320x180, five scenes loaded, drawn along an orbit for
# 250 frames and unloaded in turn, the image cache (4 MiB) filling and evicting. Writes the
# curve to bench/results/soak.dat, its chart to docs/bench/soak.png and the summary to
# bench/results/soak.md. Run on a release build (AddressSanitizer inflates memory).
#   usage: bench/soak.sh [BUILD]     (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
vitrum=$build/apps/vitrum/vitrum
mkdir -p bench/results docs/bench
command=("$vitrum" bench soak --frames 3000 --frames-per-visit 250 --size 320x180 --csv bench/results/soak.dat
         default scenes/glass_cube.glb scenes/facing_mirrors.glb scenes/layer_gallery.glb scenes/rippled_pool.glb)
{
    echo '```'
    echo "\$ ${command[*]}"
    "${command[@]}"
    echo '```'
} > bench/results/soak.md
cat bench/results/soak.md
gnuplot <<'PLOT'
set terminal pngcairo size 900,420 font ",10"
set output "docs/bench/soak.png"
set title "vitrum bench soak: 3000 frames, five scenes loaded and unloaded in turn (250 frames each)"
set xlabel "frame"
set ylabel "resident memory (MiB)"
set y2label "vitrum's GL objects live"
set ytics nomirror
set y2tics
set key left top
set grid
plot "bench/results/soak.dat" using 1:2 with lines lw 2 title "resident memory (MiB)", \
     "" using 1:3 axes x1y2 with lines lw 1 title "GL objects live (right axis)"
PLOT
echo "wrote docs/bench/soak.png"
