project('libvertex', 'c',
  version: '0.3.0',
  license: 'MIT',
  meson_version: '>=1.0.0',
  default_options: ['c_std=c11', 'warning_level=3', 'buildtype=debugoptimized'])

# API version lives in include/vertex/version.h; SOVERSION moves only on ABI breaks.
vx_soversion = '1'

cc = meson.get_compiler('c')
m_dep = cc.find_library('m', required: false)
thread_dep = dependency('threads')
gsl_dep = dependency('gsl', version: '>=2.7')

# CHOLMOD: SuiteSparse >= 7.2 ships CHOLMOD.pc; Debian 12 (5.12) has none.
cholmod_dep = dependency('CHOLMOD', required: false)
if not cholmod_dep.found()
  cholmod_lib = cc.find_library('cholmod', required: true)
  if not cc.has_header('suitesparse/cholmod.h')
    error('CHOLMOD header suitesparse/cholmod.h not found (Debian: libsuitesparse-dev)')
  endif
  if not cc.has_function('cholmod_factorize_p', dependencies: cholmod_lib,
                         prefix: '#include <suitesparse/cholmod.h>')
    error('libcholmod lacks cholmod_factorize_p')
  endif
  cholmod_dep = cholmod_lib
endif

# Qhull (reentrant library, qhull_r) for the Voronoi constructor; Debian:
# libqhull-dev ships qhull_r.pc, other systems may only have the library.
qhull_dep = dependency('qhull_r', required: false)
if not qhull_dep.found()
  qhull_dep = cc.find_library('qhull_r', required: false)
endif
if not qhull_dep.found() or not cc.has_header('libqhull_r/libqhull_r.h', dependencies: qhull_dep)
  error('Qhull (reentrant) not found: need libqhull_r and libqhull_r/libqhull_r.h (Debian: libqhull-dev)')
endif

add_project_arguments('-D_POSIX_C_SOURCE=200809L', language: 'c')

inc = include_directories('include')
# Optional MPI for the figure ensembles (-Dmpi=enabled; Debian libopenmpi-dev).
mpi_dep = dependency('mpi', language: 'c', required: get_option('mpi'))

subdir('include')
subdir('libvertex')
subdir('pkgconfig')
subdir('python')

fig_built = []
if get_option('examples')
  subdir('examples')
endif
if get_option('tests')
  subdir('tests')
endif
subdir('docs')
