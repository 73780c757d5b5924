# HTML API reference with Doxygen (option 'docs', a feature: auto builds it
# when doxygen is installed, enabled requires it, disabled skips it).
#   ninja -C <builddir> docs        -> <builddir>/docs/html/index.html
# With the test suite enabled, the test 'doxygen-warnings' (suite
# 'packaging') fails if Doxygen reports an undocumented public declaration
# or a documentation error (see docs/Doxyfile.in: WARN_*).

vx_doxygen = find_program('doxygen', required: get_option('docs'))

if vx_doxygen.found()
  vx_doxy_conf = configuration_data()
  vx_doxy_conf.set('VX_VERSION', meson.project_version())
  vx_doxy_conf.set('VX_SRCROOT', meson.project_source_root())
  vx_doxy_conf.set('VX_INPUT', meson.project_source_root() / 'include')
  vx_doxy_conf.set('VX_OUTPUT', meson.current_build_dir())
  vx_doxy_conf.set('VX_WARN_LOG', meson.current_build_dir() / 'doxygen-warnings.log')
  vx_doxyfile = configure_file(input: 'Doxyfile.in', output: 'Doxyfile',
    configuration: vx_doxy_conf)

  # Doxygen reads every header in include/vertex/ and every docs/*.md, a set
  # meson cannot list without globbing: rerun it on every build (about a
  # second) rather than miss a change.
  vx_docs_html = custom_target('docs-html',
    input: [vx_doxyfile, files('../include/vertex.h', '../README.md')] + vx_public_headers,
    output: 'html',
    command: [vx_doxygen, vx_doxyfile],
    build_always_stale: true,
    build_by_default: true)
  alias_target('docs', vx_docs_html)

  if get_option('tests')
    test('doxygen-warnings', find_program('bash'),
      args: [meson.project_source_root() / 'tests/infra/check_doxygen.sh',
             meson.current_build_dir() / 'doxygen-warnings.log',
             meson.current_build_dir() / 'html' / 'index.html'],
      depends: vx_docs_html,
      suite: 'packaging', timeout: 30)
  endif
endif
