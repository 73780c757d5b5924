#!/bin/bash
# Doxygen completeness test (registered by docs/meson.build when doxygen is
# found): the HTML reference was generated and Doxygen's warning log is
# empty, i.e. every public declaration is documented and no documentation
# command is malformed.
#
# usage: check_doxygen.sh WARNING_LOG INDEX_HTML
set -euo pipefail

if [ "$#" -ne 2 ]; then
  echo "usage: $0 WARNING_LOG INDEX_HTML" >&2
  exit 2
fi
log=$1
index=$2
passed=0
failed=0

if [ -s "$index" ]; then
  passed=$((passed + 1)); echo "ok   HTML reference generated: $index"
else
  failed=$((failed + 1)); echo "FAIL no HTML reference at $index (did doxygen run?)"
fi

if [ ! -f "$log" ]; then
  failed=$((failed + 1)); echo "FAIL doxygen warning log $log missing"
elif [ -s "$log" ]; then
  n=$(grep -c 'warning:' "$log" || true)
  failed=$((failed + 1))
  echo "FAIL doxygen reported $n warning(s) (undocumented public declarations or doc errors):"
  sed 's/^/       /' "$log"
else
  passed=$((passed + 1)); echo "ok   doxygen reported no warning: every public declaration is documented"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
