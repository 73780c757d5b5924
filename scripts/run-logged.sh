# Sourced by scripts/main.sh and scripts/paper.sh.
# shellcheck shell=bash

# run_logged LOG COMMAND...: run COMMAND with its output shown and kept in
# LOG; sets rc (its exit status, not an error under set -e) and seconds
# (its wall time)
run_logged() {
  local log=$1 start
  shift
  start=$(date +%s)
  set +e
  "$@" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  set -e
  seconds=$(($(date +%s) - start))
}
