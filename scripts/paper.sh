#!/bin/bash
# Paper-scale figure sweeps on one machine:
#   bash scripts/paper.sh [-o DIR] [-n RANKS] [FIG...]
#
# Builds build-paper/ (release, -Dmpi=enabled) and runs each figure program
# at --scale paper as `mpirun -np RANKS` with one thread per rank, into DIR
# (default paper/). MPI ranks, not threads: on one node K processes do ~20%
# more work per CPU second than one process with K threads
# (docs/figures.md, "Threads or processes"), and ranks are bitwise
# reproducible. Without mpirun it falls back to one process with RANKS
# threads (not bitwise reproducible with Debian's serial OpenBLAS:
# docs/reliability.md, "Threads"). A relative DIR is taken from the
# directory the script is called from.
#
# Every sweep resumes from DIR/runs/: kill this script at any time and run
# it again with the same arguments to continue. Realization results are
# keyed by the libvertex version, so runs spread over several days must use
# the same version (docs/figures.md, "Results on disk").
#
# FIG... defaults to every program in the order of their cost, cheapest
# first, with the programs that only read back another's sweeps after it:
# fig2 fig1 fig4 fig6 fig3 fig7 fig9 fig5 (fig5 is ~45 CPU hours; the
# projected cost of each is in docs/figures.md). Each program's output goes
# to DIR/NAME.log; DIR/index.md lists what ran, its exit status and wall
# time. Exit status 0 only if every program succeeded.
set -euo pipefail

caller=$(pwd)
cd "$(dirname "${BASH_SOURCE[0]}")/.."

out=paper
ranks=$(nproc)
while getopts "o:n:h" opt; do
  case $opt in
  o) out=$OPTARG ;;
  n) ranks=$OPTARG ;;
  h)
    # the comment block at the top of this file, without a fixed line range
    awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
    exit 0
    ;;
  *) exit 1 ;;
  esac
done
shift $((OPTIND - 1))
case $out in
/*) ;;
*) out=$caller/$out ;;
esac
figs=("$@")
if [ "${#figs[@]}" -eq 0 ]; then
  figs=(fig2 fig1 fig4 fig6 fig3 fig7 fig9 fig5)
fi
case $ranks in
'' | *[!0-9]* | 0)
  echo "error: -n needs a positive number of ranks, not '$ranks'" >&2
  exit 1
  ;;
esac

packages=(meson ninja-build gcc g++ libc6-dev pkg-config libsuitesparse-dev libgsl-dev
  libqhull-dev libopenblas0-serial python3 binutils gnuplot-nox libopenmpi-dev openmpi-bin)
# shellcheck source=scripts/install-missing.sh
source scripts/install-missing.sh
# run_logged LOG COMMAND...: shared with the other command
# shellcheck source=scripts/run-logged.sh
source scripts/run-logged.sh
install_missing "${packages[@]}"

# one thread per rank, and none inside CHOLMOD or BLAS (docs/figures.md)
export OMP_THREAD_LIMIT=1 OPENBLAS_NUM_THREADS=1

build=build-paper
if [ -f "$build/meson-private/coredata.dat" ]; then
  meson setup --reconfigure "$build" --buildtype=release -Dmpi=enabled
else
  rm -rf "$build"
  meson setup "$build" --buildtype=release -Dmpi=enabled
fi
ninja -C "$build"

launch=()
if command -v mpirun >/dev/null 2>&1; then
  launch=(mpirun -np "$ranks")
  if mpirun --version 2>&1 | grep -q "Open MPI"; then
    # Open MPI refuses root without this, and more ranks than cores
    # without --oversubscribe
    launch+=(--oversubscribe)
    if [ "$(id -u)" -eq 0 ]; then launch+=(--allow-run-as-root); fi
  fi
  threads=1
else
  echo "== no mpirun: one process with $ranks threads per program"
  threads=$ranks
fi

mkdir -p "$out"
rows=()
failures=0
for name in "${figs[@]}"; do
  prog=$build/examples/$name
  if [ ! -x "$prog" ]; then
    echo "error: $prog was not built (no such figure program)" >&2
    failures=$((failures + 1))
    rows+=("| \`$name\` | (not built) | - | - |")
    continue
  fi
  cmd=("${launch[@]}" "$prog" --scale paper --threads "$threads" --out "$out/")
  echo
  echo "== $(date -u '+%H:%M:%S') running: ${cmd[*]}   (output also in $out/$name.log)"
  run_logged "$out/$name.log" "${cmd[@]}"
  if [ "$rc" -ne 0 ]; then
    echo "error: $name exited with status $rc" >&2
    failures=$((failures + 1))
  fi
  rows+=("| \`$name\` | \`${cmd[*]}\` | $rc | $seconds s |")
done

{
  echo "# Paper-scale runs of \`bash scripts/paper.sh\`"
  echo
  echo "Written on $(date -u '+%Y-%m-%d %H:%M UTC') from commit" \
    "$(git rev-parse --short HEAD 2>/dev/null || echo unknown), build $build (release, MPI)." \
    "Wall times include realizations computed by earlier runs only as the time to read them."
  echo
  echo "| program | command | exit status | wall time |"
  echo "| --- | --- | --- | --- |"
  printf '%s\n' "${rows[@]}"
} > "$out/index.md"
echo
cat "$out/index.md"
[ "$failures" -eq 0 ]
