#!/bin/bash
# Test of the README's main-job command (registered by
# tests/infra/meson.build): runs scripts/main.sh end to end as on a fresh
# checkout (its own release build directory and an output directory that
# do not exist yet), with the figure programs at smoke scale and the
# benchmark on 6x6 networks, and checks what it reports:
#   - exit status 0;
#   - OUT/index.md has a row for bench_relax, bench_relax_disordered and for
#     every figure program built, each with exit status 0;
#   - every figure program wrote OUT/NAME.log, and OUT/NAME.png when
#     gnuplot is installed;
#   - the Python examples (rows py_fig1, py_fig4) ran and wrote their PNGs,
#     when /usr/bin/python3 has numpy and matplotlib;
#   - OUT/runs/ exists (realization files were written).
# (The main job on a fresh checkout once ended after its first program: a
# `find` of the not yet existing OUT/runs/ failed under pipefail.)
#
# usage: main_smoke.sh SOURCE_ROOT
set -euo pipefail

if [ "$#" -ne 1 ]; then
  echo "usage: $0 SOURCE_ROOT" >&2
  exit 2
fi
root=$1
if ! command -v meson >/dev/null 2>&1 || ! command -v ninja >/dev/null 2>&1; then
  echo "SKIP: meson or ninja not found on PATH"
  exit 77
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/vx-main-smoke.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
out=$tmp/figures
status=0
MAIN_BUILD=$tmp/build MAIN_OUT=$out MAIN_SCALE=smoke MAIN_BENCH_SIZES=6 \
  bash "$root/scripts/main.sh" > "$tmp/main.log" 2>&1 || status=$?

failed=0
fail() { failed=$((failed + 1)); echo "FAIL $*"; }
[ "$status" -eq 0 ] || fail "scripts/main.sh exited with status $status"
index=$out/index.md
if [ ! -f "$index" ]; then
  fail "no $index"
else
  names=(bench_relax bench_relax_disordered)
  for prog in "$tmp"/build/examples/fig*; do
    [ -f "$prog" ] && [ -x "$prog" ] && names+=("$(basename "$prog")")
  done
  if [ "${#names[@]}" -le 2 ]; then fail "no figure program was built in $tmp/build/examples"; fi
  # the Python examples (docs/python.md), when Debian's python3 can run them
  if [ -d "$root/python/examples" ] &&
     /usr/bin/python3 -c 'import numpy, matplotlib' > /dev/null 2>&1; then
    names+=(py_fig1 py_fig4)
  fi
  for name in "${names[@]}"; do
    # a row: | `NAME` | `command` | STATUS | ...
    row=$(grep -F "| \`$name\` |" "$index" || true)
    if [ -z "$row" ]; then
      fail "$name: no row in index.md"
      continue
    fi
    rc=$(printf '%s\n' "$row" | awk -F'|' '{gsub(/ /, "", $4); print $4}')
    [ "$rc" = "0" ] || fail "$name: exit status '$rc' in index.md"
    [ -s "$out/$name.log" ] || fail "$name: no $name.log"
    case $name in
    py_fig*)
      [ -s "$out/$name.png" ] || fail "$name: no $name.png"
      ;;
    fig*)
      if command -v gnuplot >/dev/null 2>&1 && [ ! -s "$out/$name.png" ]; then
        fail "$name: gnuplot is installed but no $name.png"
      fi
      ;;
    esac
  done
  [ -d "$out/runs" ] || fail "no $out/runs/"
fi
if [ "$failed" -ne 0 ]; then
  echo "$failed check(s) failed; the output of scripts/main.sh:"
  cat "$tmp/main.log"
  exit 1
fi
tail -n 25 "$index"
echo "ok: scripts/main.sh ran ${#names[@]} programs, every one with exit status 0"
