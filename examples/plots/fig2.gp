# fig2.gp: paper Fig. 2D from fig2.tsv: shear decomposition of one forced
# T1, dual lattice triangulation (top row) and subcellular (bottom row).
# Usage: gnuplot -e "dir='OUT'" examples/plots/fig2.gp   (writes OUT/fig2.png)
if (!exists("dir")) dir = "figures"
f = dir."/fig2.tsv"
set terminal pngcairo size 2100,700 font ",11"
set output dir."/fig2.png"
set datafile separator "\t"
set key autotitle columnhead
set xlabel "t [steps]  (swap at t_k = 50)"
set xrange [0:100]
set arrow 1 from 50, graph 0 to 50, graph 1 nohead dt 2 lc rgb "gray50"
# columns of one triangulation start at 7 (dual) and 21 (subcellular):
# Q, total, shape (DQ/Dt), T1, correlation; area_T1 is the 14th
title(i) = i == 1 ? "mean elongation Q_{xx}" : i == 2 ? "total shear (xx)" : \
           i == 3 ? "cell shape DQ/Dt (xx)" : i == 4 ? "T1 (xx)" : i == 5 ? "correlation D (xx)" : \
           "mean area of the T1 triangles [A_0]"
color(i) = i == 1 ? "black" : i == 2 ? "blue" : i == 3 ? "dark-green" : i == 4 ? "red" : \
           i == 5 ? "purple" : "dark-orange"
set multiplot layout 2,6 title "Fig. 2D: forced T1 in a 10x10 hexagonal network (top: dual lattice, bottom: subcellular triangulation)"
do for [k=0:1] {
  base = k == 0 ? 7 : 21
  do for [i=1:6] {
    c = i == 6 ? base + 13 : base + 2 * (i - 1)
    set title (k == 0 ? "dual: " : "subcellular: ").title(i)
    # the terms that vanish (total shear; T1 in the subcellular one) on the
    # scale of the others, so that zero looks like zero
    if (i == 2 || (k == 1 && i == 4)) { set yrange [-0.0065:0.0065] } else { set autoscale y }
    plot f using 1:c with lines lw 2 lc rgb color(i) notitle
  }
}
unset multiplot
