# The scaling charts of BENCHMARKS.md from the series `vitrum bench scaling` writes.
# Usage: gnuplot -e "data='bench/results'; out='docs/bench'" bench/charts.gp
set terminal pngcairo size 720,420 font "sans,11"
set grid
set key top left
set style data linespoints

set output out.'/triangles.png'
set title "Frame time against scene triangles (1280x720, 256² portal images)"
set xlabel "triangles in the scene"
set ylabel "ms per frame (median)"
set logscale x
plot data.'/triangles.dat' using 1:2 title "no portals" lw 2, \
     '' using 1:3 title "6 glass panes" lw 2
unset logscale x

set output out.'/portals.png'
set title "Frame time against portal count (glass panes, 256² images)"
set xlabel "portals in view"
set ylabel "ms per frame (median)"
set y2label "measured ÷ ideal"
set y2tics
set y2range [0:*]
set key bottom right
plot data.'/portals.dat' using 1:3 title "ms per frame" lw 2, \
     '' using 1:4 axes x1y2 title "measured ÷ ideal (right)" lw 2 dt 2
unset y2label
unset y2tics
set key top left

set output out.'/depth.png'
set title "Frame time against recursion depth (two facing mirrors)"
set xlabel "depth limit"
set ylabel "ms per frame (median)"
plot data.'/depth.dat' using 1:3 title "ms per frame" lw 2

set output out.'/resolution.png'
set title "Frame time against portal resolution (12 glass panes)"
set xlabel "portal image side (pixels)"
set ylabel "ms per frame (median)"
set logscale xy 2
plot data.'/resolution.dat' using 1:2 title "ms per frame" lw 2
unset logscale

set output out.'/size.png'
set title "Frame time against frame size (16:9)"
set xlabel "frame height (pixels)"
set ylabel "ms per frame (median)"
plot data.'/size.dat' using 1:2 title "no portals" lw 2, \
     '' using 1:3 title "12 glass panes at 256²" lw 2
