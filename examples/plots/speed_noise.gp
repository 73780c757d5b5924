# speed_noise.gp: the noisy speed-against-accuracy chart of examples/speed_noise
# (docs/performance.md, "Speed against accuracy with the noise on").
# Usage: gnuplot -e "dir='OUT'" examples/plots/speed_noise.gp
# Reads OUT/speed_noise.tsv and OUT/speed_noise_cost.tsv; writes
# OUT/speed_noise.png (deviation from the reference in combined SE against CPU
# seconds per tau, one panel per box) and OUT/speed_noise_rel.png (the same
# deviations in % of the reference's value, with error bars of one combined SE).
if (!exists("dir")) dir = "figures"
tab = dir."/speed_noise.tsv"
cost = dir."/speed_noise_cost.tsv"
set datafile separator "\t"
set datafile missing "NA"
# Σ is the shear stress Sigma~ (the traceless part of the stress)
# the column line is skipped as non-numeric (no autotitle columnhead)
# speed_noise.tsv columns: 1 variant, 2 box, 3 observable, 12 dev_ref,
# 13 rel_dev, 14 rel_dev_se, 15 cpu_per_tau; speed_noise_cost.tsv: 1 variant,
# 2 box, 8 cpu_per_tau
array O[6] = ["Q_norm", "Q_xy", "Sigma_norm", "Sigma_xy", "T1_rate", "shape_index"]
array T[6] = ["|Q|", "Q_{xy}", "|Σ|", "Σ_{xy}", "T1 rate", "shape index P/√A"]
array C[6] = ["#d03030", "#3b6fc4", "#f0a040", "#6cbf6c", "#8040a0", "#404040"]
array P[6] = [7, 5, 9, 11, 13, 15]
array B[2] = ["fixed", "shear"]
array BT[2] = ["fixed box", "simple shear Ṽ_{xy} = 0.01"]
# points of one variant are spread a little in x by observable
jit(k) = 1 + 0.025 * (k - 3.5)

set terminal pngcairo size 1600,750 font ",12"
set logscale x
set grid
set bmargin 7
set xlabel "CPU seconds per simulated tau (measured window)"

# ---- 1. deviation in combined SE ----
set output dir."/speed_noise.png"
set multiplot layout 1,2 title "Speed against accuracy with the noise on: deviation from the reference (dt 0.01, tolerance 1e-10)"
do for [b = 1:2] {
  set autoscale y  # stats of one column honours a fixed yrange
  stats tab using ((strcol(2) eq B[b]) ? abs($12) : 1/0) nooutput
  Y = (STATS_max > 2.5 ? STATS_max * 1.15 : 3.25)
  # the band above Y holds the variant labels, one line each
  set yrange [-Y:Y * 1.7]
  set ytics -20, 2, Y
  set title BT[b]
  set ylabel "(mean - mean_{ref}) / combined SE"
  if (b == 1) { unset key } else { set key at screen 0.5, screen 0.03 center bottom horizontal maxcols 6 width 2 }
  set arrow 1 from graph 0, first 2 to graph 1, first 2 nohead dt 2 lc rgb "black"
  set arrow 2 from graph 0, first -2 to graph 1, first -2 nohead dt 2 lc rgb "black"
  set arrow 3 from graph 0, first 0 to graph 1, first 0 nohead lc rgb "#a0a0a0"
  plot for [k = 1:6] tab using ((strcol(2) eq B[b] && strcol(3) eq O[k]) ? $15 * jit(k) : 1/0):12 \
         with points pt P[k] ps 1.6 lc rgb C[k] title T[k], \
       cost using ((strcol(2) eq B[b]) ? $8 : 1/0):(Y * (1.65 - 0.065 * int($0 / 2))):1 \
         with labels font ",9" notitle
}
unset multiplot

# ---- 2. relative deviation in % with error bars ----
set output dir."/speed_noise_rel.png"
set multiplot layout 1,2 title "Relative deviation from the reference, +- one combined SE"
do for [b = 1:2] {
  set autoscale y  # stats of one column honours a fixed yrange
  stats tab using ((strcol(2) eq B[b]) ? abs($13) + $14 : 1/0) nooutput
  Y = STATS_max * 1.15
  set yrange [-Y:Y * 1.7]
  set ytics autofreq
  set title BT[b]
  set ylabel "(mean - mean_{ref}) / mean_{ref} [%]"
  if (b == 1) { unset key } else { set key at screen 0.5, screen 0.03 center bottom horizontal maxcols 6 width 2 }
  unset arrow 1
  unset arrow 2
  set arrow 3 from graph 0, first 0 to graph 1, first 0 nohead lc rgb "#a0a0a0"
  plot for [k = 1:6] tab using ((strcol(2) eq B[b] && strcol(3) eq O[k]) ? $15 * jit(k) : 1/0):13:14 \
         with yerrorbars pt P[k] ps 1.3 lc rgb C[k] title T[k], \
       cost using ((strcol(2) eq B[b]) ? $8 : 1/0):(Y * (1.65 - 0.065 * int($0 / 2))):1 \
         with labels font ",9" notitle
}
unset multiplot
