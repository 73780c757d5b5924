#!/bin/bash
# Soak / kill-and-resume test of the protocol checkpoints (docs/reliability.md).
# Not part of CI: a full run takes hours.
#
#   bash scripts/soak.sh [N [DURATION [KILLS [EVERY [SEED]]]]]
#
#   N         network of N x N cells (N even; default 30)
#   DURATION  simulated time [tau] (default 10000)
#   KILLS     SIGKILLs at random moments (default 12)
#   EVERY     checkpoint every EVERY steps of dt = 0.01 (default 500 = 5 tau)
#   SEED      protocol seed (default 1)
# Environment: BUILD (build directory, default build-soak; configured and
# built here if missing), WORK (scratch directory, default a new temporary
# directory), SOAK_RANDOM_SEED (seed of bash's $RANDOM for the kill times,
# default the SEED argument), SOAK_RSS (a file: the reference run appends
# "time rss_kB" to it every 100 tau; docs/reliability.md), SOAK_TREF (seconds:
# run the reference at the same time as the interrupted run, on another
# core, and space the kills by this estimate of its wall time instead of
# the measured one; halves the wall time on a machine with two free cores).
#
# 1. Reference: tests/soak_run runs the noisy simple-shear protocol
#    (DeltaLambda = 0.06, v0 = 0.02/tau) uninterrupted and saves its final
#    state; its wall time T is measured.
# 2. Interrupted: the same run is started, killed with SIGKILL after a
#    random delay uniform in [0.05, 1] T / (KILLS + 1), and restarted from
#    its last checkpoint, KILLS times; then it runs to the end.
# 3. The two final checkpoints must be identical byte for byte (cmp).
# Prints "soak: PASS ..." or "soak: FAIL ..." and exits 0 / 1.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
n=${1:-30}
duration=${2:-10000}
kills=${3:-12}
every=${4:-500}
seed=${5:-1}
build=${BUILD:-build-soak}
RANDOM=${SOAK_RANDOM_SEED:-$seed}
if [ ! -x "$build/tests/soak_run" ]; then
  [ -d "$build" ] || meson setup "$build" --buildtype=debugoptimized -Dexamples=false \
    -Ddocs=disabled > /dev/null
  ninja -C "$build" tests/soak_run > /dev/null
fi
exe=$build/tests/soak_run
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
rm -f "$work"/ref.ckpt "$work"/ref.final "$work"/run.ckpt "$work"/run.final
echo "soak: ${n}x${n}, ${duration} tau, ${kills} kills, checkpoint every ${every} steps, seed ${seed}, work ${work}"

t0=$(date +%s.%N)
if [ -n "${SOAK_TREF:-}" ]; then
  nice "$exe" "$work/ref.ckpt" "$work/ref.final" "$n" "$n" "$duration" "$every" "$seed" \
    > "$work/ref.out" 2>&1 &
  refpid=$!
  tref=$SOAK_TREF
  echo "soak: reference run started alongside (kills spaced by the estimate ${tref} s)"
else
  nice "$exe" "$work/ref.ckpt" "$work/ref.final" "$n" "$n" "$duration" "$every" "$seed"
  t1=$(date +%s.%N)
  tref=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
  echo "soak: reference run took ${tref} s"
fi

done_kills=0
restarts=0
while [ "$done_kills" -lt "$kills" ]; do
  # delay uniform in [0.05, 1] * tref / (kills + 1): the kills fit in the run
  delay=$(awk -v r="$RANDOM" -v t="$tref" -v k="$kills" \
    'BEGIN { printf "%.3f", (0.05 + 0.95 * r / 32767) * t / (k + 1) }')
  env -u SOAK_RSS nice "$exe" "$work/run.ckpt" "$work/run.final" "$n" "$n" "$duration" "$every" "$seed" \
    > "$work/run.out" 2>&1 &
  pid=$!
  sleep "$delay"
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    done_kills=$((done_kills + 1))
    # the step of the last checkpoint: "step = N" (format 4) or the fourth
    # field of the "time" line (formats 1-3)
    step=$(head -c 400 "$work/run.ckpt" 2>/dev/null |
      awk '$1 == "step" && $2 == "=" {print $3; exit} $1 == "time" && NF >= 4 {print $4; exit}' ||
      true)
    echo "soak: kill $done_kills after ${delay} s (last checkpoint at step ${step:-none})"
  else
    wait "$pid" || { echo "soak: FAIL: the run failed: $(cat "$work/run.out")"; exit 1; }
    echo "soak: the run finished before kill $((done_kills + 1)) (delay ${delay} s)"
    break
  fi
  restarts=$((restarts + 1))
done
if [ ! -f "$work/run.final" ]; then
  env -u SOAK_RSS nice "$exe" "$work/run.ckpt" "$work/run.final" "$n" "$n" "$duration" "$every" "$seed" \
    > "$work/run.out" 2>&1 || { echo "soak: FAIL: the resumed run failed: $(cat "$work/run.out")"; exit 1; }
fi
cat "$work/run.out"
if [ -n "${SOAK_TREF:-}" ]; then
  wait "$refpid" || { echo "soak: FAIL: the reference run failed: $(cat "$work/ref.out")"; exit 1; }
  t1=$(date +%s.%N)
  echo "soak: reference run: $(cat "$work/ref.out"), $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.0f", b - a }') s"
fi
ls "$work"/*.tmp.* > /dev/null 2>&1 && echo "soak: note: killed saves left temporary files: $(ls "$work"/*.tmp.* | wc -l)"
if cmp -s "$work/ref.final" "$work/run.final"; then
  echo "soak: PASS: ${done_kills} SIGKILLs, final checkpoint identical to the uninterrupted run ($(wc -c < "$work/ref.final") bytes)"
  exit 0
fi
echo "soak: FAIL: final state differs from the uninterrupted run (cmp: $(cmp "$work/ref.final" "$work/run.final" || true))"
exit 1
