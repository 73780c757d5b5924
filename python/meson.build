# The Python package `vertex` (issue 21, docs/python.md): pure Python over
# libvertex.so through ctypes, installed next to the library by
# `meson install` into the purelib directory of Debian's /usr/bin/python3
# (python3 from PATH when that does not exist; the package has no
# compiled part, so any Python 3 works). The generated _paths.py tells the
# installed package where the library went (as a path relative to its own
# location first, so a DESTDIR install is usable as it is).
#
# The build tree needs no installation: `meson devenv -C BUILD` (or the
# environment of the test 'python') sets PYTHONPATH to this directory and
# VERTEX_LIBRARY to the built libvertex.so.
vx_pymod = import('python')
vx_python = vx_pymod.find_installation('/usr/bin/python3', required: false)
if not vx_python.found()
  vx_python = vx_pymod.find_installation('python3', required: false)
endif
vx_python_enabled = vx_python.found() and not get_option('python').disabled()
if get_option('python').enabled() and not vx_python.found()
  error('-Dpython=enabled but no python3 was found (Debian: python3, python3-numpy)')
endif

vx_python_sources = files(
  'vertex/__init__.py',
  'vertex/_base.py',
  'vertex/_ffi.py',
  'vertex/continuum.py',
  'vertex/enums.py',
  'vertex/errors.py',
  'vertex/network.py',
  'vertex/protocol.py',
  'vertex/solver.py',
  'vertex/topology.py',
  'vertex/triangulation.py',
  'vertex/vtk.py',
)

if vx_python_enabled
  # meson's choice for a prefix is lib/python3/dist-packages on Debian,
  # which Debian's python3 searches under /usr but not under /usr/local
  # (the default prefix): there the interpreter's own purelib
  # (/usr/local/lib/python3.11/dist-packages) is the directory it searches.
  # -Dpython.purelibdir=... overrides both.
  vx_python_dir = get_option('python.purelibdir')
  if vx_python_dir == ''
    vx_python_dir = vx_python.get_install_dir()
    vx_python_purelib = run_command(vx_python, '-c',
      'import sysconfig; print(sysconfig.get_path("purelib"))', check: false).stdout().strip()
    if get_option('prefix') == '/usr/local' and vx_python_purelib.startswith('/usr/local/')
      vx_python_dir = vx_python_purelib
    endif
  endif
  if not vx_python_dir.startswith('/')
    vx_python_dir = get_option('prefix') / vx_python_dir
  endif
  vx_paths_conf = configuration_data()
  vx_paths_conf.set('LIBDIR', get_option('prefix') / get_option('libdir'))
  vx_paths_conf.set('PYTHONDIR', vx_python_dir)
  vx_paths_conf.set('SONAME', 'libvertex.so.' + vx_soversion)
  vx_paths_conf.set('VERSION', meson.project_version())
  vx_python_paths = configure_file(input: 'vertex/_paths.py.in', output: '_paths.py',
    configuration: vx_paths_conf)
  install_data(vx_python_sources + [vx_python_paths], install_dir: vx_python_dir / 'vertex')

  vx_python_devenv = environment()
  vx_python_devenv.prepend('PYTHONPATH', meson.current_source_dir())
  vx_python_devenv.set('VERTEX_LIBRARY', libvertex.full_path())
  meson.add_devenv(vx_python_devenv)
endif
