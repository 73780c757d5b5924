# fig1.gp: paper Fig. 1D from fig1_cells.tsv and fig1_box.tsv.
# Usage: gnuplot -e "dir='OUT'" examples/plots/fig1.gp   (writes OUT/fig1.png)
if (!exists("dir")) dir = "figures"
cells = dir."/fig1_cells.tsv"
box = dir."/fig1_box.tsv"
set terminal pngcairo size 1650,620 font ",12"
set output dir."/fig1.png"
set datafile separator "\t"
# no "autotitle columnhead": it would eat the first row of every index block;
# the column line is skipped as non-numeric
# neighbour number -> colour (4 blue, 5 green, 6 grey, 7 orange, 8+ red, 3 violet)
col(n) = n <= 3 ? 0x8040a0 : n == 4 ? 0x3b6fc4 : n == 5 ? 0x6cbf6c : n == 6 ? 0xd8d8d8 : \
         n == 7 ? 0xf0a040 : 0xd03030
set size ratio -1
set offsets graph 0.03, graph 0.03, graph 0.03, graph 0.03
unset xtics
unset ytics
set border 0
set multiplot layout 1,3 title "Fig. 1D: noisy network (DeltaLambda/Lambda0 = 0.5) under three boundary conditions"
do for [i=0:2] {
  set title (i == 0 ? "fixed box" : i == 1 ? "pure shear" : "simple shear (Lees-Edwards skew)")
  if (i == 2) { set key outside right top title "neighbours" } else { unset key }
  plot cells index i using 5:6:(col($3)) with filledcurves closed fc rgb variable fs solid notitle, \
       cells index i using 5:6 with lines lc rgb "black" lw 1 notitle, \
       box index i using 2:3 with lines lc rgb "red" lw 3 notitle, \
       keyentry with boxes fs solid fc rgb "#3b6fc4" title "4", \
       keyentry with boxes fs solid fc rgb "#6cbf6c" title "5", \
       keyentry with boxes fs solid fc rgb "#d8d8d8" title "6", \
       keyentry with boxes fs solid fc rgb "#f0a040" title "7", \
       keyentry with boxes fs solid fc rgb "#d03030" title "8+"
}
unset multiplot
