# Example and benchmark programs. They double as documentation of the API.
# What several of them share lives in the support library (support/).
fs = import('fs')
fig_deps = [vertex_dep, m_dep, thread_dep]
fig_args = ['-DFIG_PLOTS_DIR="' + meson.current_source_dir() / 'plots' + '"']
if mpi_dep.found()
  fig_deps += mpi_dep
  fig_args += '-DFIG_HAVE_MPI=1'
endif
subdir('support')

# Benchmarks and tools: the library and, where they share code, bench.h.
vx_examples = {
  'bench_relax': [['bench_relax.c'], [vx_example_support_dep]],
  't1_thresholds': [['t1_thresholds.c'], []],
  'bench_protocol': [['bench_protocol.c'], []],
  'convert': [['convert.c'], []],
}
vx_example_exes = {}
foreach name, spec : vx_examples
  vx_example_exes += {name: executable(name, spec[0],
    dependencies: [vertex_dep, m_dep] + spec[1], install: false)}
endforeach

# The figure programs (one per figure protocol, docs/figures.md) and the
# speed program, on the support library.
fig_programs = {
  'fig1': ['fig1.c'],
  'fig2': ['fig2.c'],
  'fig3': ['fig3.c'],
  'fig4': ['fig4.c'],
  'fig6': ['fig6.c'],
  'fig5': ['fig5.c'],
  'fig7': ['fig7.c'],
  'fig9': ['fig9.c'],
  'speed': ['speed.c', 'speed_relax.c', 'speed_protocol.c', 'speed_scaling.c'],
  'speed_noise': ['speed_noise.c'],
  'stability': ['stability.c'],
}
fig_built = []
foreach name, srcs : fig_programs
  ok = true
  foreach s : srcs
    if not fs.exists(s)
      ok = false
    endif
  endforeach
  if ok
    exe = executable(name, srcs, dependencies: [vx_example_support_dep], install: false)
    fig_built += [[name, exe]]
  endif
endforeach
