#!/bin/bash
# The main-job command of libvertex (README):   bash scripts/main.sh
#
# On a fresh Debian 12 machine (as root) it first installs the Debian
# packages that are missing, then
#   1. builds build-main/ (buildtype=release),
#   2. runs the benchmark build-main/examples/bench_relax if it was built
#      (hexagonal and disordered starts),
#   3. runs every figure program build-main/examples/fig* at quick scale:
#      `fig... --scale quick --out figures/`,
#   4. runs the Python examples python/examples/fig1_snapshot.py and
#      fig4_linear_fit.py (docs/python.md) at the same scale, from the build
#      tree (nothing installed): figures/py_fig1.png, py_fig4.png,
#   5. writes figures/index.md: what was run, its exit status, the files it
#      produced; each program's output is kept in figures/NAME.log.
# It prints every command it runs. Exit status 0 only if everything it ran
# succeeded.
#
# Environment (for the test of this script, tests/infra/main_smoke.sh; the
# defaults are the main job): MAIN_BUILD (build directory, build-main),
# MAIN_OUT (output directory, figures), MAIN_SCALE (--scale of the figure
# programs, quick), MAIN_BENCH_SIZES (--sizes of both bench_relax runs;
# default: the benchmark's own, then 30 for the disordered start).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

# libqhull-dev: the Voronoi constructor (reentrant Qhull); python3-numpy and
# python3-matplotlib: the Python examples (the package `vertex`, python/)
packages=(meson ninja-build gcc g++ libc6-dev pkg-config libsuitesparse-dev libgsl-dev
  libqhull-dev libopenblas0-serial python3 python3-numpy python3-matplotlib binutils
  gnuplot-nox)

# install_missing PACKAGE...: shared with the other command
# shellcheck source=scripts/install-missing.sh
source scripts/install-missing.sh
# run_logged LOG COMMAND...: shared with the other command
# shellcheck source=scripts/run-logged.sh
source scripts/run-logged.sh

install_missing "${packages[@]}"

build=${MAIN_BUILD:-build-main}
out=${MAIN_OUT:-figures}
scale=${MAIN_SCALE:-quick}
bench_sizes=()
disordered_sizes=(--sizes 30)
if [ -n "${MAIN_BENCH_SIZES:-}" ]; then
  bench_sizes=(--sizes "$MAIN_BENCH_SIZES")
  disordered_sizes=(--sizes "$MAIN_BENCH_SIZES")
fi
# CHOLMOD (Debian, SuiteSparse 5.12) opens OpenMP teams inside every
# supernodal factorization with a compiled-in thread count that
# OMP_NUM_THREADS does not override; with one realization per core they only
# oversubscribe: capping them saves ~20% CPU (docs/performance.md).
export OMP_THREAD_LIMIT=${OMP_THREAD_LIMIT:-1}
if [ -f "$build/meson-private/coredata.dat" ]; then
  echo "== meson setup --reconfigure $build --buildtype=release"
  meson setup --reconfigure "$build" --buildtype=release
else
  rm -rf "$build"
  echo "== meson setup $build --buildtype=release"
  meson setup "$build" --buildtype=release
fi
echo "== ninja -C $build"
ninja -C "$build"

mkdir -p "$out"
index=$out/index.md
entries=()
failures=0
stamp=$(mktemp)
trap 'rm -f "$stamp"' EXIT

# run NAME COMMAND...: run the command, keep its output in $out/NAME.log and
# record the command, its status and the files it created or changed under
# $out/
run() {
  local name=$1 rc seconds files
  shift
  echo
  echo "== running: $*   (output also in $out/$name.log)"
  touch "$stamp"
  run_logged "$out/$name.log" "$@"
  # the per-realization results under runs/ are counted, not listed
  files=$(find "$out" -type f -newer "$stamp" ! -name index.md ! -path "$out/runs/*" | sort |
    sed "s|^$out/||" | tr '\n' ' ')
  # (no runs/ yet on a fresh checkout: find would fail and, under
  # pipefail, end the script)
  nruns=0
  if [ -d "$out/runs" ]; then
    nruns=$(find "$out/runs" -type f -newer "$stamp" | wc -l)
  fi
  if [ "$nruns" -gt 0 ]; then files="$files runs/: $nruns realization files"; fi
  if [ "$rc" -ne 0 ]; then
    echo "error: '$*' exited with status $rc" >&2
    failures=$((failures + 1))
  fi
  entries+=("| \`$name\` | \`$*\` | $rc | $seconds s | ${files:-(none)} |")
}

bench=$build/examples/bench_relax
if [ -x "$bench" ]; then
  run bench_relax "$bench" "${bench_sizes[@]}"
  # the same comparison on the disordered networks simulations live in
  # (the paper's DeltaLambda = 0.06, displaced from their minimum;
  # docs/performance.md section 1)
  run bench_relax_disordered "$bench" "${disordered_sizes[@]}" --protocol 0 --noise 0.06
else
  echo "== $bench was not built (no benchmark in this version): skipped"
fi

nfig=0
for prog in "$build"/examples/fig*; do
  if [ ! -f "$prog" ] || [ ! -x "$prog" ]; then continue; fi
  nfig=$((nfig + 1))
  run "$(basename "$prog")" "$prog" --scale "$scale" --out "$out/"
done
if [ "$nfig" -eq 0 ]; then
  echo "== no figure program ($build/examples/fig*) exists in this version: no figure reproduced"
fi

# The Python examples, with Debian's python3, the package of python/ and the
# library of this build (as `meson devenv` would set them).
pylib=$build/libvertex/libvertex.so
if [ -x /usr/bin/python3 ] && [ -f "$pylib" ] && [ -d python/examples ]; then
  pyenv=(env VERTEX_LIBRARY="$pylib" PYTHONPATH="$(pwd)/python" PYTHONDONTWRITEBYTECODE=1
    MPLBACKEND=Agg)
  run py_fig1 "${pyenv[@]}" /usr/bin/python3 python/examples/fig1_snapshot.py --scale "$scale" \
    --out "$out/"
  run py_fig4 "${pyenv[@]}" /usr/bin/python3 python/examples/fig4_linear_fit.py \
    --scale "$scale" --out "$out/"
else
  echo "== /usr/bin/python3, $pylib or python/examples missing: Python examples skipped"
fi

{
  echo "# What \`bash scripts/main.sh\` ran"
  echo
  echo "Written by scripts/main.sh on $(date -u '+%Y-%m-%d %H:%M UTC') from commit" \
    "$(git rev-parse --short HEAD 2>/dev/null || echo unknown), build $build (release)."
  echo
  if [ "${#entries[@]}" -eq 0 ]; then
    echo "Nothing was run: neither \`examples/bench_relax\` nor any \`examples/fig*\` program" \
      "is built by this version of libvertex."
  else
    echo "| program | command | exit status | wall time | files written to $out/ |"
    echo "| --- | --- | --- | --- | --- |"
    printf '%s\n' "${entries[@]}"
  fi
  if [ "$nfig" -eq 0 ]; then
    echo
    echo "No figure program exists yet, so no figure of the paper was reproduced."
  fi
  for png in "$out"/*.png; do
    [ -f "$png" ] || continue
    echo
    echo "## $(basename "$png" .png)"
    echo
    echo "![$(basename "$png" .png)]($(basename "$png"))"
  done
} > "$index"

echo
echo "== wrote $index:"
cat "$index"
if [ "$failures" -ne 0 ]; then
  echo "error: $failures program(s) failed (see above and $index)" >&2
  exit 1
fi
