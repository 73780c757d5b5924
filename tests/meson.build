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
}

foreach name, spec : vx_unit_tests
  exe = executable('test_' + name, spec[0], dependencies: spec[1])
  test(name, exe, suite: 'unit', timeout: spec[2],
    workdir: meson.current_build_dir())
endforeach

# Packaging tests: header self-containment, exported symbols, downstream build.
subdir('infra')
