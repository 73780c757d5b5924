#!/bin/bash
# Smoke test of examples/convert and of the --in option of the benchmarks
# (issue 20; registered by tests/meson.build, suite 'examples').
#
# usage: convert_smoke.sh BUILD_EXAMPLES_DIR SOURCE_ROOT WORKDIR
#   1. convert examples/data/tissue.csv -> tissue.vtp + tissue.vxn: exit 0,
#      24 cells, relaxed below 1e-10, both files written;
#   2. the same table with --reverse (clockwise cells) is refused, exit 1,
#      with the library's message;
#   3. bench_protocol, bench_relax and speed (smoke scale) run on
#      tissue.vxn through --in;
#   4. with Debian's python3-vtk9, tissue.vtp has 24 polygons.
set -euo pipefail
ex=$1
root=$2
work=$3/convert-smoke
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=tests/infra/testlib.sh
source "$(dirname "${BASH_SOURCE[0]}")/infra/testlib.sh"

if "$ex/convert" "$root/examples/data/tissue.csv" "$work/tissue.vtp" --network "$work/tissue.vxn" \
    > "$work/convert.log" 2>&1; then
  ok "convert examples/data/tissue.csv"
else
  fail "convert exited with $?"
fi
sed 's/^/       | /' "$work/convert.log"
if grep -q '24 cells, 48 vertices, 72 bonds' "$work/convert.log" &&
  awk '$1 == "relaxed:" && $4 + 0 < 1e-10 { f = 1 } END { exit !f }' "$work/convert.log"; then
  ok "24 cells read, relaxed below 1e-10"
else
  fail "convert output lacks '24 cells' or a relaxed max force below 1e-10"
fi
for f in tissue.vtp tissue.vxn; do
  if [ -s "$work/$f" ]; then ok "wrote $f"; else fail "no $f"; fi
done

if "$ex/convert" "$root/examples/data/tissue.csv" "$work/bad.vtp" --reverse > "$work/bad.log" 2>&1; then
  fail "clockwise cells (--reverse) were accepted"
elif grep -q 'every cell is clockwise' "$work/bad.log" && [ ! -e "$work/bad.vtp" ]; then
  ok "clockwise cells refused with the library's message, nothing written"
else
  fail "clockwise cells: unexpected output: $(cat "$work/bad.log")"
fi

run() {
  local name=$1
  shift
  if "$@" > "$work/$name.log" 2>&1; then
    ok "$name --in tissue.vxn"
  else
    sed 's/^/       | /' "$work/$name.log"
    fail "$name --in tissue.vxn exited with an error"
  fi
}
run bench_protocol "$ex/bench_protocol" --in "$work/tissue.vxn" --tau 1
run bench_relax "$ex/bench_relax" --in "$work/tissue.vxn" --repeat 1
run speed "$ex/speed" --in "$work/tissue.vxn" --scale smoke --parts 13 --out "$work/speed"
if grep -q "24 cells from" "$work/bench_protocol.log"; then
  ok "bench_protocol ran the file's 24 cells"
else
  fail "bench_protocol did not report the file's network"
fi

if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import vtk' 2> /dev/null; then
  n=$(/usr/bin/python3 -c "
import sys, vtk
r = vtk.vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()
print(r.GetOutput().GetNumberOfPolys())" "$work/tissue.vtp")
  if [ "$n" = 24 ]; then ok "VTK reads 24 polygons from tissue.vtp"; else fail "VTK read $n polygons"; fi
else
  echo "     (no python3-vtk9: tissue.vtp not read back)"
fi
finish
