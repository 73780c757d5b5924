# fig5.gp: paper Fig. 5 (A: Q_xy^ss against V~xy, B: |Sigma~^ss| against
# |Q^ss| with the fitted slope mu_s), Fig. 8 (C: Q_xx^ss against V~xy) and
# the plateau detection (D: Q_xy(t) of every run, plateau times marked).
# Points: vertex model (error bars: standard errors); dashed: nonlinear
# model fitted per noise level; dotted: the paper's Table II model.
# Usage: gnuplot -e "dir='figures'" fig5.gp  (reads dir/fig5_*.tsv, writes dir/fig5.png)
if (!exists("dir")) dir = 'figures'
set terminal pngcairo size 1400,1100 font ",11"
set output dir.'/fig5.png'
set datafile separator "\t"
set datafile missing "NA"
dls = "0.2 0.25 0.3 0.35 0.4 0.5"
eq(a, b) = abs(a - b) < 1e-6
set multiplot layout 2,2 title "Fig. 5 / Fig. 8: steady states under simple shear"

set title "A: Q_{xy}^{ss} (dashed: fit, dotted: Table II)"
set logscale xy
set xlabel "V_{xy} [1/{/Symbol t}]"
set ylabel "Q_{xy}^{ss}"
set key left top
plot for [i=1:words(dls)] dir.'/fig5_steady.tsv' using (eq($1, word(dls,i)+0) ? $2 : NaN):5:6 \
       with yerrorbars lc i pt 7 title sprintf("{/Symbol D}{/Symbol L}/{/Symbol L}_0 = %s", word(dls,i)), \
     for [i=1:words(dls)] dir.'/fig5_model.tsv' using (eq($1, word(dls,i)+0) ? $2 : NaN):4 \
       with lines lc i dt 2 notitle, \
     for [i=1:words(dls)] dir.'/fig5_model.tsv' using (eq($1, word(dls,i)+0) ? $2 : NaN):6 \
       with lines lc i dt 3 notitle

set title "B: |{/Symbol S}^{ss}| against |Q^{ss}| (line: fit through 0)"
unset logscale
set xlabel "|Q^{ss}|"
set ylabel "|{/Symbol S}^{ss}| [K A_0]"
set xrange [0:*]
set yrange [0:*]
plot for [i=1:words(dls)] dir.'/fig5_steady.tsv' using (eq($1, word(dls,i)+0) ? $7 : NaN):13 \
       with points lc i pt 7 notitle, \
     dir.'/fig5_stress.tsv' using 1:2 with lines lc black dt 2 title "fit", \
     dir.'/fig5_stress.tsv' using 1:3 with lines lc rgb "gray" dt 3 title "paper {/Symbol m}_s = 0.44"
set autoscale

set title "C (Fig. 8): Q_{xx}^{ss}"
set logscale x
set xlabel "V_{xy} [1/{/Symbol t}]"
set ylabel "Q_{xx}^{ss}"
plot for [i=1:words(dls)] dir.'/fig5_steady.tsv' using (eq($1, word(dls,i)+0) ? $2 : NaN):3:4 \
       with yerrorbars lc i pt 7 notitle, \
     for [i=1:words(dls)] dir.'/fig5_model.tsv' using (eq($1, word(dls,i)+0) ? $2 : NaN):3 \
       with lines lc i dt 2 notitle, \
     for [i=1:words(dls)] dir.'/fig5_model.tsv' using (eq($1, word(dls,i)+0) ? $2 : NaN):5 \
       with lines lc i dt 3 notitle

set title "D: Q_{xy}(t) after the onset (x: plateau time)"
unset logscale
set xlabel "t [{/Symbol t}]"
set ylabel "Q_{xy}"
plot for [i=1:words(dls)] dir.'/fig5_series.tsv' using (eq($1, word(dls,i)+0) ? $4 : NaN):6 \
       with lines lc i notitle, \
     for [i=1:words(dls)] dir.'/fig5_steady.tsv' using (eq($1, word(dls,i)+0) ? $15 : NaN):5 \
       with points lc i pt 2 ps 2 notitle
unset multiplot
