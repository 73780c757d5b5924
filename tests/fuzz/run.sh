#!/bin/bash
# Run the libFuzzer targets of tests/fuzz (docs/reliability.md).
#
#   bash tests/fuzz/run.sh BUILD_DIR SECONDS [TARGET...]
#
# BUILD_DIR must be a clang build with the libFuzzer executables, e.g.
#   CC=clang meson setup build-fuzz -Db_sanitize=address,undefined \
#     -Db_lundef=false -Dc_args=-fsanitize=fuzzer-no-link -Dexamples=false
#   ninja -C build-fuzz tests/fuzz/fuzz_network tests/fuzz/fuzz_checkpoint tests/fuzz/fuzz_ops
# TARGET is network, checkpoint or ops (default: all three, one after the
# other, SECONDS each, under nice). Each run starts from a scratch copy of
# the committed corpus in BUILD_DIR/fuzz-work/TARGET (the tree is not
# touched), uses /dev/shm for the targets' temporary files when it exists,
# and writes its log to BUILD_DIR/fuzz-work/TARGET.log. A crash input is
# left as BUILD_DIR/fuzz-work/crash-* : minimise it, fix the bug and add it
# to tests/fuzz/corpus/TARGET/ as a regression input. The last line of
# each log is libFuzzer's final statistics (executions, coverage).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=$(cd "${1:?usage: run.sh BUILD_DIR SECONDS [TARGET...]}" && pwd)
seconds=${2:?usage: run.sh BUILD_DIR SECONDS [TARGET...]}
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(network checkpoint ops)
work=$build/fuzz-work
mkdir -p "$work"
if [ -d /dev/shm ]; then export TMPDIR=/dev/shm; fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
rc=0
for t in "${targets[@]}"; do
  exe=$build/tests/fuzz/fuzz_$t
  if [ ! -x "$exe" ]; then
    echo "run.sh: $exe not built (clang build with libFuzzer needed)" >&2
    exit 2
  fi
  rm -rf "${work:?}/$t"
  mkdir -p "$work/$t"
  cp "$here/corpus/$t"/* "$work/$t/"
  echo "== fuzz_$t for ${seconds}s"
  if ! (cd "$work" && nice "$exe" -max_total_time="$seconds" -print_final_stats=1 \
          -timeout=30 -rss_limit_mb=2048 -max_len=65536 "$t") > "$work/$t.log" 2>&1; then
    echo "   FINDING: see $work/$t.log and $work/crash-*"
    rc=1
  fi
  grep -E '^#[0-9]+ +(DONE|INITED)' "$work/$t.log" | tail -2 || true
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$work/$t.log" || true
done
exit $rc
