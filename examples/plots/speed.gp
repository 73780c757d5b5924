# speed.gp: the charts of examples/speed (docs/performance.md) from its TSVs.
# Usage: gnuplot -e "dir='OUT'" examples/plots/speed.gp
# Writes OUT/speed_relax.png, OUT/speed_relax_disordered.png, OUT/speed_accuracy.png,
# OUT/speed_scaling.png.
if (!exists("dir")) dir = "figures"
relax = dir."/speed_relax.tsv"
proto = dir."/speed_protocol.tsv"
scal = dir."/speed_scaling.tsv"
set datafile separator "\t"
# the column line is skipped as non-numeric (no autotitle columnhead)
set terminal pngcairo size 1650,900 font ",12"

# ---- 1. force balance: time and error against the tolerance, per size ----
# one chart per start: speed_relax (weakly perturbed hexagons) and
# speed_relax_disordered (the paper's noise, displaced; docs/performance.md)
array M[5] = ["newton", "fire", "fire2", "bfgs", "cg"]
array C[5] = ["#d03030", "#3b6fc4", "#6cbf6c", "#f0a040", "#8040a0"]
# the sizes of this run (written by speed: sizes = "10 30 100")
sizes = "10 30 100"
if (exists("dir") && system("test -f ".dir."/speed_sizes.gp && echo 1") eq "1") load dir."/speed_sizes.gp"
nsz = words(sizes)
do for [start in "speed_relax speed_relax_disordered"] {
relax = dir."/".start.".tsv"
if (system("test -f ".relax." && echo 1") eq "1") {
set output dir."/".start.".png"
what = (start eq "speed_relax") ? "hexagons with i.i.d. tensions N(0.12, 0.03^2)" : "disordered network at DeltaLambda 0.06, displaced"
set multiplot layout 2,nsz title "Force balance from the same start (".what."): wall time and error of the result (open: tolerance not reached)"
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set xrange [1e-3:1e-13]
set grid
do for [n in sizes] {
  set title n."x".n
  set xlabel "force tolerance [K A0^{3/2}]"
  set ylabel "wall time [s]"
  if (n eq word(sizes, 1)) { set key top left } else { unset key }
  plot for [i=1:5] relax using (($1 == n+0 && strcol(3) eq M[i] && $7 == 1) ? $4 : 1/0):5 smooth unique \
         with linespoints pt 7 lc rgb C[i] title M[i], \
       for [i=1:5] relax using (($1 == n+0 && strcol(3) eq M[i] && $7 == 0) ? $4 : 1/0):5 \
         with points pt 6 ps 1.5 lc rgb C[i] notitle
}
do for [n in sizes] {
  set title n."x".n.": error of the result"
  set ylabel "max vertex distance to the 1e-13 minimum [sqrt(A0)]"
  unset key
  plot for [i=1:5] relax using (($1 == n+0 && strcol(3) eq M[i] && $7 == 1) ? $4 : 1/0):($12 > 0 ? $12 : 1e-16) smooth unique \
         with linespoints pt 7 lc rgb C[i] title M[i], \
       for [i=1:5] relax using (($1 == n+0 && strcol(3) eq M[i] && $7 == 0) ? $4 : 1/0):($12 > 0 ? $12 : 1e-16) \
         with points pt 6 ps 1.5 lc rgb C[i] notitle
}
unset multiplot
}
}
set autoscale x

# ---- 2. whole protocol: the speed-versus-accuracy chart ----
set terminal pngcairo size 1500,650 font ",12"
set output dir."/speed_accuracy.png"
set autoscale x
set offsets graph 0.05, graph 0.3, graph 0.05, graph 0.05
set multiplot layout 1,2 title "Pure shear (fig3 protocol): wall time against the error versus the reference (Newton 1e-12, dt 0.0025)"
set xlabel "wall time of the shear [s]"
set format x "10^{%T}"
set key bottom right
do for [j=0:1] {
  set title (j == 0 ? "Q_{xx}(t), dual triangulation" : "shear stress Sigma~_{xx}(t)")
  set ylabel (j == 0 ? "max_t |Q_{xx} - Q_{xx}^{ref}| / max_t |Q_{xx}^{ref} - Q_{xx}^{ref}(0)|" : \
                       "relative error of Sigma~_{xx}(t)")
  plot proto using ((strcol(2) eq "quasistatic") ? $7 : 1/0):(column(10 + j) > 1e-16 ? column(10 + j) : 1e-16) \
         with points pt 7 ps 1.5 lc rgb "#d03030" title "quasistatic Newton (tol, dt)", \
       proto using ((strcol(2) eq "overdamped") ? $7 : 1/0):(column(10 + j)) \
         with points pt 5 ps 1.5 lc rgb "#3b6fc4" title "overdamped dynamics (xi, h)", \
       proto using ($7):(column(10 + j) > 1e-16 ? column(10 + j) : 1e-16):(strcol(1)) \
         with labels left offset 0.8,0 font ",8" notitle, \
       1e-3 with lines dt 2 lc rgb "black" title "relative error 1e-3"
}
unset multiplot

# ---- 3. scaling: cost per quasistatic step ----
set terminal pngcairo size 900,650 font ",12"
set output dir."/speed_scaling.png"
set offsets 0, 0, 0, 0
set title "Cost per quasistatic step (dt 0.01, DeltaLambda 0.06, T1s)"
set xlabel "cells N"
set ylabel "wall time per step [s]"
set format x "10^{%T}"
set xrange [*:*]
set key top left
# least squares in log-log, as speed itself fits
set fit quiet
set fit logfile "/dev/null"
g(x) = la + b * x
la = -10; b = 1.2
fit g(x) scal using (log($1)):(log($2)) via la, b
f(x) = exp(la) * x**b
plot scal using 1:2 with linespoints pt 7 lw 2 lc rgb "black" title "step (total, wall)", \
     scal using 1:3 with linespoints pt 5 lw 2 dt 3 lc rgb "black" title "step (CPU time)", \
     scal using 1:4 with linespoints pt 6 lc rgb "#f0a040" title "assembly", \
     scal using 1:5 with linespoints pt 6 lc rgb "#8040a0" title "analysis", \
     scal using 1:6 with linespoints pt 6 lc rgb "#d03030" title "factorization", \
     scal using 1:7 with linespoints pt 6 lc rgb "#3b6fc4" title "solve (incl. PCG)", \
     scal using 1:8 with linespoints pt 6 lc rgb "#6cbf6c" title "topology", \
     scal using 1:9 with linespoints pt 6 lc rgb "grey" title "rest", \
     f(x) with lines dt 2 lc rgb "black" title sprintf("fit N^{%.2f}", b)
