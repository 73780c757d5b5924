# Example and benchmark programs. They double as documentation of the API.
vx_examples = {
  'bench_relax': ['bench_relax.c'],
  't1_thresholds': ['t1_thresholds.c'],
  'bench_protocol': ['bench_protocol.c'],
  'convert': ['convert.c'],
}
vx_example_exes = {}
foreach name, srcs : vx_examples
  vx_example_exes += {name: executable(name, srcs, dependencies: [vertex_dep, m_dep],
    install: false)}
endforeach

# The figure programs (one per figure protocol, shared/design/figures.md)
# share figcommon.c: arguments, TSV output, threaded/MPI ensembles with
# resumable per-realization results, progress, gnuplot.
fs = import('fs')
fig_deps = [vertex_dep, m_dep, thread_dep]
fig_args = ['-DFIG_PLOTS_DIR="' + meson.current_source_dir() / 'plots' + '"']
if mpi_dep.found()
  fig_deps += mpi_dep
  fig_args += '-DFIG_HAVE_MPI=1'
endif
fig_programs = {
  'fig1': ['fig1.c'],
  'fig2': ['fig2.c'],
  'fig3': ['fig3.c', 'pureshear.c'],
  'fig4': ['fig4.c', 'pureshear.c'],
  'fig6': ['fig6.c', 'pureshear.c'],
  'fig5': ['fig5.c'],
  'fig7': ['fig7.c', 'active.c'],
  'fig9': ['fig9.c', 'active.c'],
  'speed': ['speed.c'],
  'speed_noise': ['speed_noise.c'],
}
fig_built = []
if fs.exists('figcommon.c')
  figcommon_lib = static_library('figcommon', 'figcommon.c',
    dependencies: fig_deps, c_args: fig_args)
  foreach name, srcs : fig_programs
    ok = true
    foreach s : srcs
      if not fs.exists(s)
        ok = false
      endif
    endforeach
    if ok
      exe = executable(name, srcs, link_with: figcommon_lib, dependencies: fig_deps,
        c_args: fig_args, install: false)
      fig_built += [[name, exe]]
    endif
  endforeach
endif
