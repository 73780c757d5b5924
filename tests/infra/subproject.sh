#!/bin/bash
# Subproject test of libvertex (registered by tests/infra/meson.build): the
# README says a meson project can use libvertex as a subproject with
#     dependency('vertex', fallback: 'libvertex')
# (libvertex registers 'vertex' with meson.override_dependency). This
# builds a throw-away consumer project in a temporary directory, with the
# source tree as subprojects/libvertex (a symlink) and the fallback forced,
# and runs tests/infra/downstream/hello.c from it.
#
# usage: subproject.sh SOURCE_ROOT
# environment (set by meson): VX_MESON, VX_SANITIZE (meson's b_sanitize).
set -euo pipefail

# shellcheck source=tests/infra/testlib.sh
source "$(dirname "${BASH_SOURCE[0]}")/testlib.sh"
usage_unless [ "$#" -eq 1 ] -- SOURCE_ROOT
root=$1
meson=${VX_MESON:-}
sanitize=${VX_SANITIZE:-none}
need "$meson" "the meson executable was not found on PATH"
need ninja "ninja not found (Debian: ninja-build)"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/vx-subproject.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
proj=$tmp/consumer
mkdir -p "$proj/subprojects"
ln -s "$root" "$proj/subprojects/libvertex"
cp "$root/tests/infra/downstream/hello.c" "$proj/"
cat > "$proj/meson.build" <<'EOF'
project('vx-consumer', 'c', default_options: ['c_std=c99', 'warning_level=3', 'werror=true'])
vertex_dep = dependency('vertex', fallback: 'libvertex',
  default_options: ['tests=false', 'examples=false', 'docs=disabled'])
executable('hello', 'hello.c', dependencies: vertex_dep)
EOF

setup=(--force-fallback-for=vertex)
if [ "$sanitize" != none ] && [ -n "$sanitize" ]; then
  setup+=("-Db_sanitize=$sanitize" -Db_lundef=false)
fi
if "$meson" setup "${setup[@]}" "$tmp/build" "$proj" > "$tmp/setup.log" 2>&1; then
  ok "meson setup of a consumer project with subprojects/libvertex and dependency('vertex', fallback: 'libvertex')"
else
  sed 's/^/       /' "$tmp/setup.log"
  fail "meson setup of the consumer project failed (log above)"
  finish
fi
if ninja -C "$tmp/build" > "$tmp/build.log" 2>&1; then
  ok "the consumer project builds hello.c (C99, -Werror) against the subproject"
else
  sed 's/^/       /' "$tmp/build.log"
  fail "building the consumer project failed (log above)"
  finish
fi
rc=0
"$tmp/build/hello" > "$tmp/hello.out" 2>&1 || rc=$?
sed 's/^/       | /' "$tmp/hello.out"
if [ "$rc" -eq 0 ] && grep -q '^max_force ' "$tmp/hello.out"; then
  ok "hello from the consumer project ran: max force below 1e-8"
else
  fail "hello from the consumer project exited with status $rc"
fi
finish
