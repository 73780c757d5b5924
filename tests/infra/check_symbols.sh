#!/bin/bash
# Exported-symbol test of libvertex (registered by tests/infra/meson.build).
#
# usage: check_symbols.sh LIBRARY FAULT_INJECTION SOVERSION INCLUDE_DIR HEADER...
#   LIBRARY          the built libvertex.so
#   FAULT_INJECTION  true|false: was the library built with -Dfault_injection
#   SOVERSION        expected SOVERSION (SONAME libvertex.so.SOVERSION)
#   INCLUDE_DIR      the source include/ directory
#   HEADER...        public headers relative to INCLUDE_DIR (vertex/fault.h
#                    among them: its VX_API functions must be exported exactly
#                    when FAULT_INJECTION is true)
#
# Checks:
#   1. the SONAME carries the SOVERSION;
#   2. every exported symbol starts with vx_ and not with vx__ (internal);
#   3. every exported symbol carries the version-script node (VERTEX_*);
#   4. every exported symbol is a VX_API declaration of a public header, and
#      every VX_API declaration is exported;
#   5. every header in INCLUDE_DIR/vertex/ is in the public header list (so
#      none is forgotten by the install, this test and the header test).
# Only nm, readelf (binutils), awk, sort and comm are used.
set -euo pipefail

# shellcheck source=tests/infra/testlib.sh
source "$(dirname "${BASH_SOURCE[0]}")/testlib.sh"
usage_unless [ "$#" -ge 5 ] -- LIBRARY FAULT_INJECTION SOVERSION INCLUDE_DIR HEADER...
lib=$1
fault=$2
soversion=$3
incdir=$4
shift 4

for tool in nm readelf awk sort comm; do
  need "$tool" "'$tool' not found (Debian: binutils, mawk, coreutils)"
done
if [ ! -f "$lib" ]; then
  echo "FAIL: library '$lib' does not exist" >&2
  exit 1
fi
case $fault in
  true | false) ;;
  *) echo "FAULT_INJECTION must be true or false, got '$fault'" >&2; exit 2 ;;
esac

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# list FILE: print its lines indented (for failure details)
list() { sed 's/^/       /' "$1"; }

# VX_API names declared in a header: comments and preprocessor lines are
# removed, then for every VX_API the declaration up to ';' or '{' is taken;
# a function's name is the identifier before its first '(', a variable's
# the last identifier.
vx_api_names() {
  awk '
    { text = text $0 "\n" }
    END {
      # strip /* ... */ and // comments
      out = ""
      while ((i = index(text, "/*")) > 0) {
        out = out substr(text, 1, i - 1) " "
        rest = substr(text, i + 2)
        j = index(rest, "*/")
        if (j == 0) { text = ""; break }
        # keep the newlines of the comment so preprocessor lines stay lines
        c = substr(rest, 1, j - 1); gsub(/[^\n]/, "", c)
        out = out c
        text = substr(rest, j + 2)
      }
      text = out text
      n = split(text, lines, "\n")
      code = ""; cont = 0
      for (k = 1; k <= n; k++) {
        line = lines[k]
        sub(/\/\/.*/, "", line)
        if (cont || line ~ /^[ \t]*#/) {
          cont = (line ~ /\\[ \t]*$/)
          continue
        }
        code = code " " line
      }
      while (match(code, /VX_API[^A-Za-z0-9_]/)) {
        code = substr(code, RSTART + 6)
        decl = code
        e = match(decl, /[;{]/)
        if (e) decl = substr(decl, 1, e - 1)
        p = index(decl, "(")
        if (p) decl = substr(decl, 1, p - 1)
        else sub(/\[[^]]*\][ \t]*$/, "", decl)
        sub(/[ \t]+$/, "", decl)
        if (match(decl, /[A-Za-z_][A-Za-z0-9_]*$/)) print substr(decl, RSTART, RLENGTH)
      }
    }' "$1"
}

# --- 1. SONAME -------------------------------------------------------------
soname=$(readelf -d "$lib" | awk '/\(SONAME\)/ { gsub(/^.*\[|\].*$/, ""); print }')
if [ "$soname" = "libvertex.so.$soversion" ]; then
  ok "SONAME is $soname (SOVERSION $soversion)"
else
  fail "SONAME is '$soname', expected libvertex.so.$soversion"
fi

# --- exported symbols ------------------------------------------------------
# nm -D --defined-only: "address type name[@@version]". Type A entries are
# version-node definitions (VERTEX_0), not code or data.
nm -D --defined-only "$lib" > "$tmp/nm.txt"
awk '$2 != "A" && NF >= 3 { print $3 }' "$tmp/nm.txt" | sort -u > "$tmp/exported_versioned.txt"
sed 's/@.*//' "$tmp/exported_versioned.txt" | sort -u > "$tmp/exported.txt"
count=$(wc -l < "$tmp/exported.txt")
if [ "$count" -gt 0 ]; then
  ok "$lib exports $count symbols"
else
  fail "$lib exports no symbols at all (nm -D --defined-only is empty)"
fi

# --- 2. prefix -------------------------------------------------------------
awk '!/^vx_/ || /^vx__/' "$tmp/exported.txt" > "$tmp/bad_prefix.txt"
if [ -s "$tmp/bad_prefix.txt" ]; then
  fail "exported symbols without the vx_ prefix or with the internal vx__ prefix:"
  list "$tmp/bad_prefix.txt"
else
  ok "every exported symbol starts with vx_ and none with vx__"
fi

# --- 3. version node -------------------------------------------------------
awk '!/@@?VERTEX_/' "$tmp/exported_versioned.txt" > "$tmp/unversioned.txt"
if [ -s "$tmp/unversioned.txt" ]; then
  fail "exported symbols not tagged by the version script (libvertex/libvertex.map):"
  list "$tmp/unversioned.txt"
else
  ok "every exported symbol carries a VERTEX_* version node"
fi

# --- 4. headers vs exports -------------------------------------------------
: > "$tmp/declared.txt"
: > "$tmp/fault.txt"
for h in "$@"; do
  if [ ! -f "$incdir/$h" ]; then
    fail "public header $incdir/$h does not exist"
    continue
  fi
  if [ "$h" = "vertex/fault.h" ]; then
    vx_api_names "$incdir/$h" >> "$tmp/fault.txt"
  else
    vx_api_names "$incdir/$h" >> "$tmp/declared.txt"
  fi
done
sort -u -o "$tmp/declared.txt" "$tmp/declared.txt"
sort -u -o "$tmp/fault.txt" "$tmp/fault.txt"
ndecl=$(wc -l < "$tmp/declared.txt")
nfault=$(wc -l < "$tmp/fault.txt")
echo "     $ndecl VX_API declarations in the installed headers, $nfault in vertex/fault.h"

if [ "$fault" = true ]; then
  sort -u "$tmp/declared.txt" "$tmp/fault.txt" > "$tmp/expected.txt"
else
  cp "$tmp/declared.txt" "$tmp/expected.txt"
fi

comm -23 "$tmp/exported.txt" "$tmp/expected.txt" > "$tmp/undeclared.txt"
if [ -s "$tmp/undeclared.txt" ]; then
  fail "exported but not declared VX_API in a public header$([ "$fault" = false ] && echo ' (fault injection is off)'):"
  list "$tmp/undeclared.txt"
else
  ok "every exported symbol is declared VX_API in a public header"
fi

comm -13 "$tmp/exported.txt" "$tmp/expected.txt" > "$tmp/missing.txt"
if [ -s "$tmp/missing.txt" ]; then
  fail "declared VX_API but not exported by $lib (not defined, or hidden):"
  list "$tmp/missing.txt"
else
  ok "every VX_API declaration is exported"
fi

if [ "$fault" = false ]; then
  comm -12 "$tmp/exported.txt" "$tmp/fault.txt" > "$tmp/fault_leak.txt"
  if [ -s "$tmp/fault_leak.txt" ]; then
    fail "fault-injection hooks exported although -Dfault_injection=false:"
    list "$tmp/fault_leak.txt"
  else
    ok "no fault-injection hook is exported (-Dfault_injection=false)"
  fi
fi

# --- 5. every header under include/vertex/ is listed -----------------------
printf '%s\n' "$@" | sort -u > "$tmp/listed.txt"
(cd "$incdir" && for f in vertex/*.h; do [ -e "$f" ] && echo "$f"; done) | sort -u > "$tmp/present.txt"
comm -23 "$tmp/present.txt" "$tmp/listed.txt" > "$tmp/unlisted.txt"
if [ -s "$tmp/unlisted.txt" ]; then
  fail "headers in $incdir/vertex/ missing from vx_public_headers (include/meson.build):"
  list "$tmp/unlisted.txt"
else
  ok "every header in include/vertex/ is listed"
fi

finish
