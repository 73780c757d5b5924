# fig6.gp: paper Fig. 6 from fig6_v0.05.tsv and fig6_v0.2.tsv (examples/fig6).
# Usage: gnuplot -e "dir='OUT'" examples/plots/fig6.gp   (writes OUT/fig6.png)
# Columns: 1 t, 2/3 Q_xx (dual) mean/SE, 4/5 Sigma~_xx, 6/7 T + D (dual),
# 8 model q_xx, 9 model mu_s q_xx, 10 model cumulative rearrangement shear.
if (!exists("dir")) dir = "figures"
set terminal pngcairo size 1400,560 font ",12"
set output dir."/fig6.png"
set datafile separator "\t"
set termoption noenhanced
# the column-name line is skipped as non-numeric
set xlabel "t [tau]"
set key top left
set grid
set multiplot layout 1,2 title "Fig. 6: nonlinear continuum model (one fit to both rates)"
do for [i=1:2] {
  f = dir.(i == 1 ? "/fig6_v0.05.tsv" : "/fig6_v0.2.tsv")
  set title (i == 1 ? "(A) V~xx = 0.05" : "(B) V~xx = 0.2")
  plot f u 1:2:3 every 5 w yerrorbars pt 2 lc rgb "#2ca02c" t "Q_xx (vertex model)", \
       f u 1:8 w l lw 2 lc rgb "#2ca02c" t "q_xx (continuum)", \
       f u 1:4:5 every 5 w yerrorbars pt 2 lc rgb "#7f7f7f" t "shear stress Sigma~_xx", \
       f u 1:9 w l lw 2 lc rgb "#7f7f7f" t "mu_s q_xx", \
       f u 1:6:7 every 5 w yerrorbars pt 2 lc rgb "#8b0000" t "T1 + correlation (cumulative)", \
       f u 1:10 w l lw 2 lc rgb "#8b0000" t "int r dt"
}
unset multiplot
