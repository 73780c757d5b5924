#!/bin/bash
# The test command of libvertex (README):   bash scripts/test.sh
#
# On a fresh Debian 12 machine (as root) it first installs the Debian
# packages that are missing, then runs the whole test suite twice:
#   1. build-test/  plain build, -Dwerror=true -Dmpi=enabled (also builds
#                   the Doxygen reference and checks it has no warning; the
#                   MPI ensemble test runs here)
#   2. build-asan/  -Db_sanitize=address,undefined -Db_lundef=false
#                   -Dwerror=true -Dfault_injection=true, with LeakSanitizer
#                   on (the failure-injection test, tests/test_faults.c,
#                   runs here; the fuzz-corpus replay, suite 'fuzz', runs
#                   in both builds; the Python suite, test 'python', runs in
#                   both, here in python3 with libasan preloaded and without
#                   LeakSanitizer, docs/python.md)
# Both build directories are wiped and rebuilt from scratch. The last line
# printed is the sum over both runs: "N passed, M failed, K skipped"
# (a build that fails counts as one failure). Exit status 0 only if nothing
# failed.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)

# libopenmpi-dev and openmpi-bin: the plain build is configured with MPI so
# that the fig3-mpi test (issue 7, acceptance 6) runs rather than skips;
# gnuplot-nox: the figure tests then check the PNGs too, and the main-smoke
# test (scripts/main.sh, which needs it) installs nothing itself;
# libqhull-dev: the Voronoi constructor (reentrant Qhull); python3-vtk9: the
# VTK output is read back by VTK's own reader (tests/test_vtk.py);
# python3-numpy, python3-pytest, python3-matplotlib: the Python bindings'
# test suite and examples (tests/python/, the test 'python'; also needed by
# the main-smoke test, which runs scripts/main.sh)
packages=(meson ninja-build gcc g++ libc6-dev pkg-config libsuitesparse-dev libgsl-dev
  libqhull-dev libopenblas0-serial python3 python3-vtk9 python3-numpy python3-pytest
  python3-matplotlib binutils doxygen libopenmpi-dev openmpi-bin gnuplot-nox)

# install_missing PACKAGE...: shared with the other command
# shellcheck source=scripts/install-missing.sh
source scripts/install-missing.sh

install_missing "${packages[@]}"

# CHOLMOD's OpenMP teams (compiled-in size) only oversubscribe the 2 cores
# that run 2 tests at a time: cap them (docs/performance.md)
export OMP_THREAD_LIMIT=${OMP_THREAD_LIMIT:-1}

total_pass=0
total_fail=0
total_skip=0
report=()

# run_suite DIR [MESON_SETUP_OPTION...]: fresh configure, build, test; adds
# the results of DIR/meson-logs/testlog.json to the totals
run_suite() {
  local dir=$1
  shift
  echo
  echo "== $dir: meson setup $* "
  if [ -d "$dir" ]; then
    rm -rf "$dir"
  fi
  if ! meson setup "$dir" "$@"; then
    echo "error: meson setup of $dir failed (see $dir/meson-logs/meson-log.txt)" >&2
    total_fail=$((total_fail + 1))
    report+=("$dir: meson setup FAILED")
    return 0
  fi
  echo "== $dir: ninja"
  if ! ninja -C "$dir"; then
    echo "error: building $dir failed (compiler output above)" >&2
    total_fail=$((total_fail + 1))
    report+=("$dir: build FAILED")
    return 0
  fi
  echo "== $dir: meson test"
  local rc=0
  meson test -C "$dir" --print-errorlogs "${test_args[@]}" || rc=$?
  local log=$dir/meson-logs/testlog.json
  if [ ! -f "$log" ]; then
    echo "error: meson test wrote no $log (exit status $rc)" >&2
    total_fail=$((total_fail + 1))
    report+=("$dir: meson test FAILED to run (exit status $rc)")
    return 0
  fi
  local results pass fail skip
  results=$(grep -o '"result": "[A-Z]*"' "$log" | sed 's/.*: "//; s/"$//' || true)
  pass=$(printf '%s\n' "$results" | grep -cxE 'OK|EXPECTEDFAIL' || true)
  skip=$(printf '%s\n' "$results" | grep -cx 'SKIP' || true)
  fail=$(printf '%s\n' "$results" | grep -cxE 'FAIL|TIMEOUT|ERROR|UNEXPECTEDPASS' || true)
  if [ "$pass" -eq 0 ] && [ "$fail" -eq 0 ]; then
    echo "error: $dir ran no test" >&2
    fail=1
  fi
  if [ "$rc" -ne 0 ] && [ "$fail" -eq 0 ]; then
    echo "error: meson test exited with status $rc but logged no failure" >&2
    fail=1
  fi
  total_pass=$((total_pass + pass))
  total_fail=$((total_fail + fail))
  total_skip=$((total_skip + skip))
  report+=("$dir: $pass passed, $fail failed, $skip skipped")
}

test_args=()
run_suite build-test -Dwerror=true -Dmpi=enabled

# Sanitizer run: leaks are errors; UB stops the test with a stack trace.
# The documentation is built and checked by the plain run only.
export ASAN_OPTIONS=detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
test_args=(--timeout-multiplier 3)
run_suite build-asan -Db_sanitize=address,undefined -Db_lundef=false -Dwerror=true \
  -Ddocs=disabled -Dfault_injection=true

echo
echo "== summary ($root)"
for line in "${report[@]}"; do
  echo "   $line"
done
echo "$total_pass passed, $total_fail failed, $total_skip skipped"
[ "$total_fail" -eq 0 ]
