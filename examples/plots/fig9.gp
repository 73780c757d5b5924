# fig9.gp: paper Fig. 9. |Sigma~^ss| against the polarity angle psi (A,
# colour = V_xx) and against V_xx (B, colour = psi). Points: vertex model
# (error bars: standard errors); dashed: reduced-model elongation (fitted)
# into the fitted stress law (Eq. D35); dotted: the same with Table III.
# Usage: gnuplot -e "dir='figures'" fig9.gp  (reads dir/fig9_*.tsv, writes dir/fig9.png)
if (!exists("dir")) dir = 'figures'
set terminal pngcairo size 1400,550 font ",11"
set output dir.'/fig9.png'
set datafile separator "\t"
set datafile missing "NA"
set palette defined (0 "blue", 1 "red")
set multiplot layout 1,2 title "Fig. 9: steady shear-stress magnitude with active stress"

set title "A: |{/Symbol S}^{ss}| against {/Symbol Y} (dashed: fit, dotted: Table III)"
set xlabel "{/Symbol Y} [rad]"
set ylabel "|{/Symbol S}^{ss}| [K A_0]"
set cblabel "V_{xx} [1/{/Symbol t}]"
set xrange [-0.1:pi]
plot dir.'/fig9_stress.tsv' using 1:3:4:2 with yerrorbars lc palette pt 7 notitle, \
     dir.'/fig9_model.tsv' index 0 using 1:3:2 with lines lc palette dt 2 notitle, \
     dir.'/fig9_model.tsv' index 0 using 1:4:2 with lines lc palette dt 3 notitle

set title "B: |{/Symbol S}^{ss}| against V_{xx}"
set xlabel "V_{xx} [1/{/Symbol t}]"
set cblabel "{/Symbol Y} [rad]"
set xrange [*:*]
plot dir.'/fig9_stress.tsv' using 2:3:4:1 with yerrorbars lc palette pt 7 notitle, \
     dir.'/fig9_model.tsv' index 1 using 2:3:1 with lines lc palette dt 2 notitle, \
     dir.'/fig9_model.tsv' index 1 using 2:4:1 with lines lc palette dt 3 notitle
unset multiplot
