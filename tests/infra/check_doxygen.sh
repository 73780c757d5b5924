#!/bin/bash
# Doxygen completeness test (registered by docs/meson.build when doxygen is
# found): the HTML reference was generated and Doxygen's warning log is
# empty, i.e. every public declaration is documented and no documentation
# command is malformed.
#
# usage: check_doxygen.sh WARNING_LOG INDEX_HTML
set -euo pipefail

# shellcheck source=tests/infra/testlib.sh
source "$(dirname "${BASH_SOURCE[0]}")/testlib.sh"
usage_unless [ "$#" -eq 2 ] -- WARNING_LOG INDEX_HTML
log=$1
index=$2

if [ -s "$index" ]; then
  ok "HTML reference generated: $index"
else
  fail "no HTML reference at $index (did doxygen run?)"
fi

if [ ! -f "$log" ]; then
  fail "doxygen warning log $log missing"
elif [ -s "$log" ]; then
  n=$(grep -c 'warning:' "$log" || true)
  fail "doxygen reported $n warning(s) (undocumented public declarations or doc errors):"
  sed 's/^/       /' "$log"
else
  ok "doxygen reported no warning: every public declaration is documented"
fi

finish
