vx_sources = files(
  'error.c',
  'boxmode.c',
  'alloc.c',
  'network.c',
  'geometry.c',
  'energy.c',
  'io.c',
  'newton.c',
  'chol_lock.c',
  'precond.c',
  'precond_io.c',
  'precond_tree.c',
  'solver_patches.c',
  'local.c',
  'solver.c',
  'solver_util.c',
  'fire.c',
  'gslmin.c',
  'continuum.c',
  'continuum_roots.c',
  'continuum_steady.c',
  'continuum_integrate.c',
  'continuum_fit.c',
  'continuum_fit_engine.c',
  'random.c',
  'eventlog.c',
  'topology.c',
  'topology_edit.c',
  'topology_layout.c',
  'topology_ops.c',
  'protocol.c',
  'protocol_cause.c',
  'protocol_options.c',
  'checkpoint.c',
  'triangles.c',
  'triangles_shape.c',
  'triangles_plan.c',
  'triangles_integrate.c',
  'triangles_frames.c',
  'shape.c',
  'polygons.c',
  'voronoi.c',
  'vtk.c',
  'overdamped.c',
)

vx_c_args = ['-DVX_BUILDING_LIBRARY']
if get_option('fault_injection')
  vx_c_args += '-DVX_FAULT_INJECTION'
endif

vx_version_script = meson.current_source_dir() / 'libvertex.map'

libvertex = library('vertex', vx_sources,
  include_directories: inc,
  c_args: vx_c_args,
  gnu_symbol_visibility: 'hidden',
  link_args: ['-Wl,--version-script=' + vx_version_script],
  link_depends: vx_version_script,
  dependencies: [gsl_dep, cholmod_dep, qhull_dep, m_dep],
  version: meson.project_version(),
  soversion: vx_soversion,
  install: true)

vertex_dep = declare_dependency(link_with: libvertex, include_directories: inc)
meson.override_dependency('vertex', vertex_dep)

# The same sources as a static library with every symbol visible, for the
# white-box tests (Hessian, pattern, internals). Not installed.
libvertex_internal = static_library('vertex_internal', vx_sources,
  include_directories: inc,
  c_args: vx_c_args,
  dependencies: [gsl_dep, cholmod_dep, qhull_dep, m_dep],
  install: false)
vertex_internal_dep = declare_dependency(link_with: libvertex_internal,
  include_directories: [inc, include_directories('.')],
  dependencies: [gsl_dep, cholmod_dep, qhull_dep, m_dep])
