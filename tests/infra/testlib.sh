# The shell tests' shared tally (sourced by tests/infra/*.sh and
# tests/convert_smoke.sh): ok/fail count the checks, finish prints the
# count and ends the test, need skips it when a tool is missing.
# shellcheck shell=bash

passed=0
failed=0
ok() { passed=$((passed + 1)); echo "ok   $*"; }
fail() { failed=$((failed + 1)); echo "FAIL $*"; }
# finish [STATUS]: print the count; exit 1 if a check failed, else STATUS
# (default 0; 77 is meson's skip)
finish() {
  echo "$passed passed, $failed failed"
  if [ "$failed" -ne 0 ]; then exit 1; fi
  exit "${1:-0}"
}
# die MESSAGE: a failure after which nothing else can be checked
die() {
  fail "$*"
  finish
}
# usage_unless CONDITION... -- USAGE: end the test with "usage: $0 USAGE"
# (exit 2) unless the test command CONDITION holds, e.g.
#   usage_unless [ "$#" -eq 1 ] -- SOURCE_ROOT
usage_unless() {
  local cond=()
  while [ "$1" != "--" ]; do
    cond+=("$1")
    shift
  done
  shift
  if ! "${cond[@]}"; then
    echo "usage: $0 $*" >&2
    exit 2
  fi
}
# need TOOL MESSAGE: skip the test (exit 77, "SKIP: MESSAGE") unless TOOL,
# a command name or path, is non-empty and found
need() {
  if [ -z "$1" ] || ! command -v "$1" >/dev/null 2>&1; then
    echo "SKIP: $2"
    exit 77
  fi
}
