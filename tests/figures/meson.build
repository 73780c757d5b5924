# Smoke runs of the figure programs (examples/fig*.c): one test per program
# that exists (`fig_built`, a list of [name, exe] pairs from
# examples/meson.build). Each test runs `PROG --scale smoke --out TMPDIR
# --threads 2` and checks the outputs with check.py (generic checks for
# every TSV, plus the program's own check function when check.py has one).
py3 = find_program('python3', required: false)
if py3.found()
  fig_smoke_driver = files('smoke.py')
  foreach f : fig_built
    test(f[0], py3,
      args: [fig_smoke_driver, f[0], f[1]],
      suite: 'figures',
      timeout: 300,
      workdir: meson.current_build_dir())
  endforeach
endif

# The MPI ensemble gives the same TSV data as the threaded run (issue 7,
# acceptance 6): fig3's smoke sweep with `mpirun -np 2`. Skipped (77)
# unless configured with -Dmpi=enabled and mpirun is installed.
if py3.found()
  foreach f : fig_built
    if f[0] == 'fig3'
      test('fig3-mpi', py3,
        args: [files('mpi.py'), mpi_dep.found() ? '1' : '0', f[0], f[1]],
        suite: 'figures',
        timeout: 300,
        workdir: meson.current_build_dir())
    endif
  endforeach
endif
