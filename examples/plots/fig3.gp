# fig3.gp: paper Fig. 3 from fig3_series.tsv (written by examples/fig3).
# Usage: gnuplot -e "dir='OUT'" examples/plots/fig3.gp   (writes OUT/fig3.png)
# Columns: 1 t, 2 imposed, dual: 3/4 total, 5/6 shape, 7/8 T1, 9/10 corr,
# 11/12 T+D, 15/16 Q; subcellular: 17/18 total, 19/20 shape, 21/22 T1,
# 23/24 corr, 25/26 T+D, 29/30 Q (value/standard error).
if (!exists("dir")) dir = "figures"
f = dir."/fig3_series.tsv"
set terminal pngcairo size 1400,560 font ",12"
set output dir."/fig3.png"
set datafile separator "\t"
set termoption noenhanced
# the column-name line is skipped as non-numeric
set xlabel "t [tau]"
set ylabel "cumulative shear (xx)"
set key top left
set grid
set multiplot layout 1,2 title "Fig. 3: shear decomposition under pure shear (mean +- SE over realizations)"
set title "(A) dual lattice triangulation"
plot f u 1:3 w l lw 2 lc rgb "#1f5fbf" t "total", \
     f u 1:($5-$6):($5+$6) w filledcurves lc rgb "#a0d0a0" notitle, \
     f u 1:5 w l lw 2 lc rgb "#2ca02c" t "cell shape", \
     f u 1:($7-$8):($7+$8) w filledcurves lc rgb "#f0a0a0" notitle, \
     f u 1:7 w l lw 2 lc rgb "#d62728" t "T1", \
     f u 1:($9-$10):($9+$10) w filledcurves lc rgb "#d0b0e0" notitle, \
     f u 1:9 w l lw 2 lc rgb "#9467bd" t "correlation"
set title "(B) subcellular triangulation"
plot f u 1:17 w l lw 2 lc rgb "#1f5fbf" t "total", \
     f u 1:($19-$20):($19+$20) w filledcurves lc rgb "#a0d0a0" notitle, \
     f u 1:19 w l lw 2 lc rgb "#2ca02c" t "cell shape", \
     f u 1:($21-$22):($21+$22) w filledcurves lc rgb "#f0a0a0" notitle, \
     f u 1:21 w l lw 2 lc rgb "#d62728" t "T1", \
     f u 1:($23-$24):($23+$24) w filledcurves lc rgb "#d0b0e0" notitle, \
     f u 1:23 w l lw 2 lc rgb "#9467bd" t "correlation"
# inset of (B): T1 + correlation in both triangulations
set origin 0.76, 0.20
set size 0.22, 0.34
set object 1 rectangle from graph 0, 0 to graph 1, 1 behind fc rgb "white" fs solid noborder
set title "T1 + correlation" font ",10"
unset xlabel
unset ylabel
unset grid
set key bottom right font ",9"
plot f u 1:11 w l lw 2 lc rgb "#d62728" t "dual", \
     f u 1:25 w l lw 2 dt 2 lc rgb "#9467bd" t "subcellular"
unset multiplot
