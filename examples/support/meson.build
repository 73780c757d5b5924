# The examples' support library: what several example programs share,
# built once and linked into each (instead of copied code or sources
# compiled per program):
#   figcommon.h  fig_args.c fig_tsv.c fig_ensemble.c fig_plot.c
#                arguments, TSV output with a full header, threaded/MPI
#                ensembles with resumable per-realization results, gnuplot
#   steady.h     steady.c     constant-rate runs to a plateau (fig5, active)
#   pureshear.h  pureshear.c  the pure-shear realization of fig3, fig4, fig6
#   active.h     active.c     the active-stress realization of fig7, fig9
#   bench.h      bench.c      clocks, a seeded generator and the start
#                             networks of the benchmarks (bench_relax, speed)
# Variables from examples/meson.build: fig_deps, fig_args.
vx_example_support = static_library('vxexamples',
  'fig_args.c', 'fig_tsv.c', 'fig_ensemble.c', 'fig_plot.c',
  'steady.c', 'pureshear.c', 'active.c', 'bench.c',
  dependencies: fig_deps, c_args: fig_args)
vx_example_support_dep = declare_dependency(link_with: vx_example_support,
  include_directories: include_directories('.'),
  dependencies: fig_deps, compile_args: fig_args)
