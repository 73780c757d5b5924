# The Python bindings' test suite (issue 21; docs/python.md): pytest on
# tests/python/ with the package from the source tree (python/) and the
# libvertex.so of this build, nothing installed. Two small C programs are
# the C side of the comparisons: c_run (a seeded protocol run printing
# positions and tensions in %a) and abi (sizes and offsets of the public
# structs, enumerator values).
#
# Sanitized builds (scripts/test.sh's build-asan): the suite runs there too,
# under the ASan runtime preloaded into Debian's python3 (LD_PRELOAD of the
# compiler's libasan.so: an ASan-built library loaded by an uninstrumented
# program needs its runtime first). LeakSanitizer is switched off for this
# one test (the interpreter's own allocations at exit are not leaks of
# libvertex; leaks are measured by the suite itself, through RSS, in the
# plain build), and VX_SANITIZED tells the suite to skip the RSS and timing
# measurements, which ASan's quarantine and slowdown make meaningless.
vx_c_run = executable('c_run', 'c_run.c', dependencies: [vertex_dep])
vx_abi = executable('abi', 'abi.c', dependencies: [vertex_dep])

vx_pytest_ok = false
vx_pytest_why = ''
if not vx_python_enabled
  vx_pytest_why = 'the Python package is disabled (-Dpython) or no python3 was found'
else
  vx_pytest_check = run_command(vx_python, '-c', 'import numpy, pytest', check: false)
  if vx_pytest_check.returncode() == 0
    vx_pytest_ok = true
  else
    vx_pytest_why = 'numpy or pytest missing for ' + vx_python.full_path() + ' (Debian: python3-numpy, python3-pytest)'
  endif
endif

if vx_pytest_ok
  vx_pytest_env = environment()
  vx_pytest_env.set('VERTEX_LIBRARY', libvertex.full_path())
  vx_pytest_env.prepend('PYTHONPATH', meson.project_source_root() / 'python')
  vx_pytest_env.set('PYTHONDONTWRITEBYTECODE', '1')
  vx_pytest_env.set('MPLBACKEND', 'Agg')
  vx_pytest_env.set('VX_C_RUN', vx_c_run.full_path())
  vx_pytest_env.set('VX_ABI', vx_abi.full_path())
  vx_pytest_env.set('VX_SOURCE_ROOT', meson.project_source_root())
  vx_pytest_env.set('VX_BUILD_ROOT', meson.project_build_root())
  vx_pytest_env.set('VX_FAULT_INJECTION', get_option('fault_injection') ? '1' : '0')
  if get_option('b_sanitize') != 'none'
    vx_asan_rt = run_command(cc.cmd_array() + ['-print-file-name=libasan.so'],
      check: true).stdout().strip()
    vx_pytest_env.set('LD_PRELOAD', vx_asan_rt)
    vx_pytest_env.set('ASAN_OPTIONS', 'detect_leaks=0')
    vx_pytest_env.set('VX_SANITIZED', '1')
  endif
  test('python', vx_python,
    args: ['-m', 'pytest', '-q', '-p', 'no:cacheprovider', '-rs',
           meson.current_source_dir()],
    env: vx_pytest_env,
    depends: [libvertex, vx_c_run, vx_abi],
    workdir: meson.current_build_dir(),
    suite: 'python',
    timeout: 900)
else
  test('python', find_program('bash'),
    args: ['-c', 'echo "SKIP: ' + vx_pytest_why + '"; exit 77'],
    suite: 'python')
endif
