# One test executable per module. Exit code 77 = skipped.
# Black-box tests link the shared library; white-box tests (Hessian,
# pattern, internals) link the internal static library of the same sources.
vx_test_util = static_library('vxtestutil', 'testutil.c',
  include_directories: [inc, include_directories('.')],
  dependencies: [m_dep])
vx_test_dep = declare_dependency(link_with: vx_test_util,
  include_directories: include_directories('.'),
  dependencies: [vertex_dep, m_dep])
vx_test_dep_internal = declare_dependency(link_with: vx_test_util,
  include_directories: include_directories('.'),
  dependencies: [vertex_internal_dep, m_dep])

vx_unit_tests = {
  # name: [sources, dependencies, timeout seconds]
  'network': [['test_network.c'], [vx_test_dep], 120],
  'energy': [['test_energy.c'], [vx_test_dep_internal], 120],
  'io': [['test_io.c'], [vx_test_dep], 120],
  'solver': [['test_solver.c'], [vx_test_dep], 300],
  'protocol': [['test_protocol.c'], [vx_test_dep], 600],
  'continuum': [['test_continuum.c'], [vx_test_dep, gsl_dep], 300],
  'topology': [['test_topology.c'], [vx_test_dep_internal], 600],
  'triangles': [['test_triangles.c'], [vx_test_dep_internal], 600],
  'failure': [['test_failure.c'], [vx_test_dep], 120],
  # docs/api-stability.md, "Options and results" (issue 17, item 4)
  'abi': [['test_abi.c'], [vx_test_dep_internal], 120],
  # reliability (issue 9, docs/reliability.md)
  'numeric': [['test_numeric.c'], [vx_test_dep_internal], 120],
  'threads': [['test_threads.c'], [vx_test_dep, thread_dep], 120],
  'precond': [['test_precond.c'], [vx_test_dep_internal, cholmod_dep], 120],
  # issue 20: polygons, Voronoi, shapes (docs/polygons-vtk.md)
  'polygons': [['test_polygons.c'], [vx_test_dep], 300],
  'voronoi': [['test_voronoi.c'], [vx_test_dep, thread_dep], 600],
}

# tests/data: stored inputs of regression tests (tests/data/README.md)
vx_test_data_arg = '-DVX_TEST_DATA="' + meson.current_source_dir() / 'data' + '"'
foreach name, spec : vx_unit_tests
  exe = executable('test_' + name, spec[0], dependencies: spec[1], c_args: [vx_test_data_arg])
  test(name, exe, suite: 'unit', timeout: spec[2],
    workdir: meson.current_build_dir())
endforeach

# VTK output read back by VTK's own reader (issue 20; Debian: python3-vtk9),
# with Debian's /usr/bin/python3 (the python3 on PATH may be another one,
# without the Debian modules); tests/vtk_export.c writes the files.
vx_vtk_export = executable('vtk_export', 'vtk_export.c', dependencies: [vx_test_dep, m_dep])
vx_debian_python = find_program('/usr/bin/python3', required: false)
if vx_debian_python.found()
  test('vtk', vx_debian_python,
    args: [files('test_vtk.py'), vx_vtk_export, meson.current_build_dir()],
    suite: 'unit', timeout: 300)
else
  test('vtk', find_program('bash'),
    args: ['-c', 'echo "SKIP: /usr/bin/python3 not found (Debian: python3, python3-vtk9)"; exit 77'],
    suite: 'unit')
endif

# The Python bindings (issue 21): pytest over python/vertex (suite 'python').
subdir('python')

# examples/convert and the benchmarks' --in option (issue 20).
if get_option('examples')
  vx_convert_deps = [vx_example_exes['convert'], vx_example_exes['bench_protocol'],
                     vx_example_exes['bench_relax']]
  foreach f : fig_built
    if f[0] == 'speed'
      vx_convert_deps += f[1]
    endif
  endforeach
  test('convert', find_program('bash'),
    args: [files('convert_smoke.sh'), meson.project_build_root() / 'examples',
           meson.project_source_root(), meson.current_build_dir()],
    depends: vx_convert_deps, suite: 'examples', timeout: 300)
endif

# Failure injection (docs/reliability.md): only in -Dfault_injection=true
# builds; the ASan run of scripts/test.sh is one. The test replaces
# SuiteSparse_config's allocator to inject CHOLMOD failures too.
if get_option('fault_injection')
  vx_ssconfig_dep = cc.find_library('suitesparseconfig', required: true)
  test('faults', executable('test_faults', 'test_faults.c',
      dependencies: [vx_test_dep, cholmod_dep, vx_ssconfig_dep]),
    suite: 'unit', timeout: 300, workdir: meson.current_build_dir())
endif

# Driver of scripts/soak.sh (kill-and-resume soak test; not a unit test).
executable('soak_run', 'soak_run.c', dependencies: [vx_test_dep])

# meson test --setup helgrind threads: the thread test under valgrind's
# race detector (docs/reliability.md).
vx_valgrind = find_program('valgrind', required: false)
if vx_valgrind.found()
  add_test_setup('helgrind', exe_wrapper: [vx_valgrind, '--tool=helgrind', '--error-exitcode=1'],
    timeout_multiplier: 40)
endif

# Packaging tests: header self-containment, exported symbols, downstream build.
subdir('infra')

# Smoke runs of the figure programs (examples/fig*) at --scale smoke.
if import('fs').exists('figures/meson.build')
  subdir('figures')
endif

# Fuzz-corpus replay (tests/fuzz).
if import('fs').exists('fuzz/meson.build')
  subdir('fuzz')
endif
