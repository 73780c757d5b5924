# Packaging tests (suite 'packaging'):
#   headers-c99 / headers-c++11  every public header compiles alone
#   exported-symbols             libvertex.so exports exactly the VX_API names
#   downstream                   C and C++ programs built against the
#                                *installed* library with pkg-config only
#   subproject                   a meson project using libvertex as a
#                                subproject through dependency('vertex')
#   main-smoke                   the README's main job (scripts/main.sh) end
#                                to end with the figures at smoke scale, in
#                                its own release build (unsanitized builds
#                                only: it does not use this build)
# (docs/meson.build adds doxygen-warnings when doxygen is found.)
#
# Variables used from the parent scopes: vx_public_headers (include/),
# libvertex and vx_soversion (libvertex/, top level), cc.

fs = import('fs')
vx_bash = find_program('bash')

# ---------------------------------------------------------------------------
# Header test. One generated translation unit per header and language; the
# compile itself (-pedantic -Werror, as C99 and as C++11) happens during the
# build, the test executables check the units really were compiled as such.
# vertex/fault.h is not installed (fault-injection builds only) but lives in
# include/vertex/ and must be self-contained all the same.
vx_header_names = []
foreach h : vx_public_headers
  vx_header_names += 'vertex/' + fs.name(h)
endforeach
vx_header_names += ['vertex.h', 'vertex/fault.h']

vx_have_cpp = add_languages('cpp', required: false, native: false)

vx_header_langs = {
  'c99': {'suffix': 'c', 'lang': 'C99', 'min': '199901', 'max': '199901',
          'std': 'c_std=c99', 'test': 'headers-c99'},
}
if vx_have_cpp
  vx_header_langs += {
    'cxx11': {'suffix': 'cpp', 'lang': 'C++11', 'min': '201103', 'max': '201103',
              'std': 'cpp_std=c++11', 'test': 'headers-c++11'},
  }
else
  message('no C++ compiler: the C++ half of the header test is skipped')
  test('headers-c++11', vx_bash,
    args: ['-c', 'echo "SKIP: no C++ compiler found at configure time (Debian: g++)"; exit 77'],
    suite: 'packaging')
endif

# What a consumer's strict build would use. -U_POSIX_C_SOURCE undoes the
# project-wide feature macro so that headers are seen as a plain C99 or
# C++ program sees them.
vx_header_c_args = ['-Wall', '-Wextra', '-pedantic', '-Werror',
                    '-Wstrict-prototypes', '-Wundef', '-U_POSIX_C_SOURCE']
vx_header_cpp_args = ['-Wall', '-Wextra', '-pedantic', '-Werror', '-Wundef']

foreach tag, spec : vx_header_langs
  units = []
  decls = []
  entries = []
  foreach hdr : vx_header_names
    id = hdr.underscorify()
    conf = configuration_data()
    conf.set('HEADER', hdr)
    conf.set('ID', id)
    units += configure_file(input: 'header_tu.c.in',
      output: 'header_@0@_@1@.@2@'.format(tag, id, spec['suffix']),
      configuration: conf)
    decls += 'long vxht_@0@(void);'.format(id)
    entries += '    {"@0@", vxht_@1@},'.format(hdr, id)
  endforeach
  conf = configuration_data()
  conf.set('DECLS', '\n'.join(decls))
  conf.set('ENTRIES', '\n'.join(entries))
  conf.set('LANG', spec['lang'])
  conf.set('STD_NAME', spec['test'].substring(8))
  conf.set('STD_MIN', spec['min'])
  conf.set('STD_MAX', spec['max'])
  main_src = configure_file(input: 'header_main.c.in',
    output: 'header_@0@_main.@1@'.format(tag, spec['suffix']),
    configuration: conf)
  exe = executable('header_test_' + tag, units + [main_src],
    include_directories: inc,
    c_args: vx_header_c_args,
    cpp_args: vx_header_cpp_args,
    override_options: [spec['std'], 'werror=true'])
  test(spec['test'], exe, suite: 'packaging', timeout: 30)
endforeach

# ---------------------------------------------------------------------------
# Exported-symbol test: nm -D of the built libvertex.so against the VX_API
# declarations of the public headers (and vertex/fault.h, whose functions
# exist only with -Dfault_injection=true).
vx_symbol_args = [files('check_symbols.sh'), libvertex,
  get_option('fault_injection') ? 'true' : 'false',
  vx_soversion,
  meson.project_source_root() / 'include']
foreach h : vx_header_names
  vx_symbol_args += h
endforeach
test('exported-symbols', vx_bash, args: vx_symbol_args,
  suite: 'packaging', timeout: 60)

# ---------------------------------------------------------------------------
# Downstream test: meson install into a temporary DESTDIR, then build
# downstream/hello.c and downstream/hello.cpp outside the tree using only
# pkg-config, and run them against the installed library.
vx_meson = find_program('meson', required: false)
vx_pkg_config = find_program('pkg-config', required: false)
vx_downstream_env = environment()
vx_downstream_env.set('VX_MESON', vx_meson.found() ? vx_meson.full_path() : '')
vx_downstream_env.set('VX_PKG_CONFIG', vx_pkg_config.found() ? vx_pkg_config.full_path() : '')
vx_downstream_env.set('VX_CC', ' '.join(cc.cmd_array()))
vx_downstream_env.set('VX_CXX',
  vx_have_cpp ? ' '.join(meson.get_compiler('cpp').cmd_array()) : '')
# A sanitized libvertex.so needs a sanitized program (the ASan runtime must
# come first); the downstream programs are built with the same b_sanitize.
vx_downstream_env.set('VX_SANITIZE', get_option('b_sanitize'))
# The installed Python package (python/meson.build) is checked too: the
# README's Python example runs from the DESTDIR tree.
vx_downstream_env.set('VX_PYTHON', vx_python_enabled ? vx_python.full_path() : '')
vx_downstream_env.set('VX_ASAN_RT', get_option('b_sanitize') != 'none' ? run_command(
  cc.cmd_array() + ['-print-file-name=libasan.so'], check: true).stdout().strip() : '')
test('downstream', vx_bash,
  args: [files('downstream.sh'), meson.project_build_root(),
         meson.current_source_dir() / 'downstream',
         meson.project_source_root()],
  env: vx_downstream_env,
  depends: [libvertex],
  suite: 'packaging', timeout: 300)

# ---------------------------------------------------------------------------
# Subproject test: the README's dependency('vertex', fallback: 'libvertex')
# in a throw-away consumer project (builds the library a second time).
vx_subproject_env = environment()
vx_subproject_env.set('VX_MESON', vx_meson.found() ? vx_meson.full_path() : '')
vx_subproject_env.set('VX_SANITIZE', get_option('b_sanitize'))
test('subproject', vx_bash,
  args: [files('subproject.sh'), meson.project_source_root()],
  env: vx_subproject_env,
  suite: 'packaging', timeout: 600)

# ---------------------------------------------------------------------------
# Main-job test: scripts/main.sh as on a fresh checkout, at smoke scale. It
# configures and builds its own release build, so one run per CI (the
# sanitized build would only repeat the same unsanitized work).
if get_option('b_sanitize') == 'none'
  test('main-smoke', vx_bash,
    args: [files('main_smoke.sh'), meson.project_source_root()],
    suite: 'packaging', timeout: 900)
endif
