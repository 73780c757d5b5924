# stability.gp: the stability map of examples/stability (docs/reliability.md,
# "Stability map").
# Usage: gnuplot -e "dir='OUT'" examples/plots/stability.gp
# Reads OUT/stability_summary.tsv and OUT/stability_grids.gp (the grids of
# the run: names, titles, axis labels and tics, written by the program);
# writes OUT/stability_GRID.png per grid and OUT/stability.png (every grid).
# Each cell of a grid is coloured by the worst outcome of its runs (ok <
# error < invalid < nan < hang < crash) and labelled with the counts.
if (!exists("dir")) dir = "figures"
tab = dir."/stability_summary.tsv"
load dir."/stability_grids.gp"
set datafile separator "\t"
set datafile missing "NA"
# stability_summary.tsv columns: 1 grid, 2 x, 3 y, 4 ix, 5 iy, 6 runs,
# 7-12 ok error invalid nan hang crash, 13 worst_code, 14 worst, 15 frac_ok,
# 20 label
array C[6] = [0x5cb85c, 0xf0ad4e, 0xc0392b, 0x8e44ad, 0x2c3e50, 0x000000]
array ON[6] = ["ok", "error (documented)", "invalid", "nan", "hang", "crash"]
col(w) = C[int(w) + 1]
# a light cell for an ok cell with a fraction below 1 cannot happen (ok is the
# best outcome); the label gives the counts
txt(w) = (int(w) >= 4 ? 0xffffff : 0x000000)

set style fill solid 0.9 border lc rgb "white"
set bmargin 6
unset colorbox

# one panel: grid index g (1..NG)
panel(g) = sprintf("G%d", g)
do for [pass = 1:2] {
  if (pass == 1) {
    cols = (NG > 1 ? 2 : 1)
    rows = int((NG + cols - 1) / cols)
    set terminal pngcairo noenhanced size 900 * cols, 430 * rows font ",11"
    set output dir."/stability.png"
    set multiplot layout rows, cols title "libvertex stability map: outcome per grid cell (worst over the seeds; labels: runs per outcome)"
  }
  do for [g = 1:NG] {
    if (pass == 2) {
      set terminal pngcairo noenhanced size 1200, 560 font ",11"
      set output dir."/stability_".G[g].".png"
    }
    if (pass == 1) { set title G[g].": ".YL[g]." against ".XL[g] font ",11" } else { set title G[g]."\n".GT[g] font ",10" }
    set xlabel XL[g] noenhanced
    set ylabel YL[g] noenhanced
    eval XT[g]
    eval YT[g]
    set xrange [-0.5:NX[g] - 0.5]
    set yrange [-0.5:NY[g] - 0.5]
    # the colours' legend on the right of every panel
    set key outside bottom center horizontal samplen 1 font ",9"
    plot tab using ((strcol(1) eq G[g]) ? $4 : 1/0):5:(0.5):(0.5):(col($13)) \
           with boxxyerror lc rgb variable notitle, \
         tab using ((strcol(1) eq G[g]) ? $4 : 1/0):5:20:(txt($13)) \
           with labels tc rgb variable font ",8" notitle, \
         for [k = 1:6] keyentry with boxes fc rgb C[k] title ON[k]
    if (pass == 2) { unset output }
  }
  if (pass == 1) { unset multiplot; unset output }
}
