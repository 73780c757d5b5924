# Fuzz targets (tests/fuzz, docs/reliability.md).
#
# Every build: one replay executable per target (target + replay.c) and a
# `meson test` entry (suite 'fuzz') that replays the committed corpus,
# tests/fuzz/corpus/<target>/, including the regression inputs of fixed
# findings. With clang the libFuzzer executables fuzz_<target> are built
# too; configure the library with coverage instrumentation:
#   CC=clang meson setup build-fuzz -Db_sanitize=address,undefined \
#     -Db_lundef=false -Dc_args=-fsanitize=fuzzer-no-link
# and run tests/fuzz/run.sh (see there).
vx_fuzz_util = static_library('vxfuzzutil', 'fuzzutil.c', dependencies: [m_dep])
# target: inputs of its seed corpus that must be accepted (all the seeds
# written by make_seeds; the fuzzer's additions may be rejected)
vx_fuzz_targets = {'network': 4, 'checkpoint': 9, 'ops': 4}
vx_fuzz_corpus = meson.current_source_dir() / 'corpus'

# libFuzzer supplies main(): probe with a target instead of the usual main.
vx_have_libfuzzer = cc.get_id() == 'clang' and cc.links('''
  #include <stddef.h>
  #include <stdint.h>
  int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);
  int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }
  ''', args: ['-fsanitize=fuzzer'], name: 'libFuzzer (-fsanitize=fuzzer)')

foreach name, min_accepted : vx_fuzz_targets
  replay = executable('fuzz_replay_' + name, ['fuzz_' + name + '.c', 'replay.c'],
    link_with: vx_fuzz_util, dependencies: [vertex_dep, m_dep])
  test('fuzz_' + name, replay,
    args: ['--min-accepted', min_accepted.to_string(), vx_fuzz_corpus / name], suite: 'fuzz',
    timeout: 120, workdir: meson.current_build_dir())
  if vx_have_libfuzzer
    executable('fuzz_' + name, 'fuzz_' + name + '.c',
      c_args: ['-fsanitize=fuzzer'], link_args: ['-fsanitize=fuzzer'],
      link_with: vx_fuzz_util, dependencies: [vertex_dep, m_dep])
  endif
endforeach

# Seed-corpus generator (not a test): make_seeds NET_DIR CKPT_DIR OPS_DIR.
executable('make_seeds', 'make_seeds.c', dependencies: [vertex_dep, m_dep])
