# fig7.gp: paper Fig. 7. A: |Q^ss| - |Q0^ss| and B: Phi^ss - psi against the
# polarity angle psi, colour = pure shear rate V_xx; C: d|Q^ss|/dV_xx at
# V_xx = 0.025; D: |Q|(t) of the runs at the largest rate (plateau detection).
# Points: vertex model (error bars: standard errors); dashed: reduced model
# (Eq. D30, D31) fitted; dotted: Table III. libvertex's D30b has the sign
# that solves the model; the paper prints the opposite sign (docs/continuum.md).
# Usage: gnuplot -e "dir='figures'" fig7.gp  (reads dir/fig7_*.tsv, writes dir/fig7.png)
if (!exists("dir")) dir = 'figures'
set terminal pngcairo size 1400,1100 font ",11"
set output dir.'/fig7.png'
set datafile separator "\t"
set datafile missing "NA"
set palette defined (0 "blue", 1 "red")
set cblabel "V_{xx} [1/{/Symbol t}]"
set xlabel "{/Symbol Y} [rad]"
set xrange [-0.1:pi]
set multiplot layout 2,2 title "Fig. 7: active stress {/Symbol S}_a = 0.04 under pure shear"

set title "A: |Q^{ss}| - |Q_0^{ss}| (dashed: fit, dotted: Table III)"
set ylabel "|Q^{ss}| - |Q_0^{ss}|"
plot dir.'/fig7_steady.tsv' using 1:($2 > 0 ? $5 : NaN):6:2 with yerrorbars lc palette pt 7 notitle, \
     dir.'/fig7_model.tsv' using 2:3:1 with lines lc palette dt 2 notitle, \
     dir.'/fig7_model.tsv' using 2:5:1 with lines lc palette dt 3 notitle, \
     0 lc rgb "gray" notitle

set title "B: {/Symbol F}^{ss} - {/Symbol Y}"
set ylabel "{/Symbol F}^{ss} - {/Symbol Y} [rad]"
plot dir.'/fig7_steady.tsv' using 1:7:8:2 with yerrorbars lc palette pt 7 notitle, \
     dir.'/fig7_model.tsv' using 2:4:1 with lines lc palette dt 2 notitle, \
     dir.'/fig7_model.tsv' using 2:6:1 with lines lc palette dt 3 notitle, \
     0 lc rgb "gray" notitle

set title "C: d|Q^{ss}|/dV_{xx} at V_{xx} = 0.025"
set ylabel "d|Q^{ss}|/dV_{xx} [{/Symbol t}]"
unset colorbox
# (the susceptibility columns of fig7_model.tsv repeat in every rate block)
plot dir.'/fig7_susc.tsv' using 1:2:3 with yerrorbars lc black pt 7 title "vertex model", \
     dir.'/fig7_model.tsv' using 2:7 every :::0::0 with lines lc rgb "red" dt 2 title "fit (Eq. D31)", \
     dir.'/fig7_model.tsv' using 2:8 every :::0::0 with lines lc rgb "gray" dt 3 title "Table III"

set title "D: |Q|(t) after the onset, colour = {/Symbol Y} (x: plateau time)"
set colorbox
set cblabel "{/Symbol Y} [rad]"
set xlabel "t [{/Symbol t}]"
set ylabel "|Q|"
set xrange [*:*]
stats dir.'/fig7_steady.tsv' using 2 nooutput
vmax = STATS_max
plot dir.'/fig7_series.tsv' using (abs($2 - vmax) < 1e-9 ? $4 : NaN):(sqrt($5**2 + $6**2)):1 with lines lc palette notitle, \
     dir.'/fig7_steady.tsv' using (abs($2 - vmax) < 1e-9 ? $12 : NaN):3:1 with points lc palette pt 2 ps 2 notitle
unset multiplot
