#!/bin/bash
# Downstream test of libvertex (registered by tests/infra/meson.build).
#
# usage: downstream.sh BUILD_DIR DOWNSTREAM_DIR SOURCE_ROOT
# environment (set by meson): VX_MESON, VX_PKG_CONFIG, VX_CC, VX_CXX (empty:
# no C++ compiler), VX_SANITIZE (meson's b_sanitize value), VX_PYTHON (the
# python3 of the Python package; empty: none installed), VX_ASAN_RT (the
# compiler's libasan.so, preloaded into python3 in sanitized builds).
#
# 1. `meson install --destdir TMP` of the build tree BUILD_DIR.
# 2. Checks the installed tree: vertex.pc (found wherever the libdir is,
#    e.g. lib/x86_64-linux-gnu/pkgconfig on Debian), the headers, no
#    fault-injection header, no RPATH/RUNPATH into the build tree.
# 3. pkg-config: --libs is -L<installed libdir> -lvertex and nothing else;
#    CHOLMOD and GSL appear only with --static (Requires.private /
#    Libs.private); --cflags names the installed include dir.
# 4. Builds DOWNSTREAM_DIR/hello.c (C99) and hello.cpp (C++11) in a
#    temporary directory outside the source and build trees with only
#    `pkg-config --cflags --libs vertex`, runs them with LD_LIBRARY_PATH set
#    to the installed libdir, and checks: exit 0 (max force < 1e-8), the
#    installed library is the one loaded, the version printed is the one in
#    the installed vertex/version.h, the energy is finite, and the C and C++
#    outputs are identical.
# 5. The README's C example is hello.c verbatim (so the README's code is the
#    code this test compiles), and its "bring your own tissue" example (the
#    second ```c block) is tissue.c verbatim: built and run as hello.c is,
#    it must also write tissue.vtp.
# 6. The README's Python example (its ```python block) is hello.py verbatim;
#    it runs with Debian's python3 (VX_PYTHON) from the installed package
#    alone (PYTHONPATH = the installed purelib directory, no VERTEX_LIBRARY):
#    the package must find the installed libvertex.so by itself, and prints
#    the line the README shows. Skipped (not failed) without python3-numpy.
# Exit 77 (skip) when pkg-config or meson is missing; when only the C++
# compiler is missing the C half runs and the test then exits 77.
set -euo pipefail

# shellcheck source=tests/infra/testlib.sh
source "$(dirname "${BASH_SOURCE[0]}")/testlib.sh"
usage_unless [ "$#" -eq 3 ] -- BUILD_DIR DOWNSTREAM_DIR SOURCE_ROOT
build=$1
srcdir=$2
root=$3
meson=${VX_MESON:-}
pkgconfig=${VX_PKG_CONFIG:-}
cc=${VX_CC:-cc}
cxx=${VX_CXX:-}
sanitize=${VX_SANITIZE:-none}

need "$pkgconfig" "pkg-config not found (Debian: pkg-config)"
need "$meson" "the meson executable was not found on PATH, cannot run 'meson install'"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/vx-downstream.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
dest=$tmp/destdir
work=$tmp/work
mkdir -p "$work"

# --- 1. install --------------------------------------------------------------
if "$meson" install -C "$build" --destdir "$dest" --no-rebuild > "$tmp/install.log" 2>&1; then
  ok "meson install -C $build --destdir $dest"
else
  cat "$tmp/install.log"
  die "meson install -C $build --destdir $dest failed (log above)"
fi

# --- 2. installed tree -------------------------------------------------------
find "$dest" -name vertex.pc -path '*/pkgconfig/*' > "$tmp/pc.txt"
if [ "$(wc -l < "$tmp/pc.txt")" -ne 1 ]; then
  echo "installed files:"; (cd "$dest" && find . -type f | sort)
  die "expected exactly one installed pkgconfig/vertex.pc, found $(wc -l < "$tmp/pc.txt")"
fi
pcfile=$(cat "$tmp/pc.txt")
ok "installed ${pcfile#"$dest"}"

# The .pc file names the configured prefix (/usr/local ...); the sysroot
# variable makes pkg-config prefix every -I and -L with the staging DESTDIR.
pcdir=$(dirname "$pcfile")
export PKG_CONFIG_PATH="$pcdir${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
export PKG_CONFIG_SYSROOT_DIR=$dest

pc() { "$pkgconfig" "$@" vertex; }
if ! cflags=$(pc --cflags) || ! libs=$(pc --libs) || ! static_libs=$(pc --static --libs); then
  die "pkg-config cannot resolve vertex (Requires.private of vertex.pc not installed?)"
fi
echo "     pkg-config --cflags vertex:        $cflags"
echo "     pkg-config --libs vertex:          $libs"
echo "     pkg-config --static --libs vertex: $static_libs"

incdir=""
for f in $cflags; do
  case $f in -I"$dest"/*) [ -z "$incdir" ] && incdir=${f#-I} ;; esac
done
libdir=""
other_libs=""
for f in $libs; do
  case $f in
    -L"$dest"/*) [ -z "$libdir" ] && libdir=${f#-L} ;;
    -lvertex) ;;
    *) other_libs="$other_libs $f" ;;
  esac
done
[ -n "$incdir" ] || die "pkg-config --cflags vertex has no -I into the installed tree: '$cflags'"
[ -n "$libdir" ] || die "pkg-config --libs vertex has no -L into the installed tree: '$libs'"

if [ -f "$incdir/vertex.h" ] && [ -f "$incdir/vertex/common.h" ]; then
  ok "headers installed in ${incdir#"$dest"} (vertex.h, vertex/*.h)"
else
  fail "vertex.h or vertex/common.h missing under ${incdir#"$dest"}"
fi
if [ -e "$incdir/vertex/fault.h" ]; then
  fail "vertex/fault.h is installed (test-only header, not part of the API)"
else
  ok "vertex/fault.h (test-only) is not installed"
fi
if [ -f "$libdir/libvertex.so" ]; then
  ok "libvertex.so installed in ${libdir#"$dest"}"
else
  fail "libvertex.so not installed in ${libdir#"$dest"}"
fi
if command -v readelf >/dev/null 2>&1; then
  rpath=$(readelf -d "$libdir/libvertex.so" | awk '/\((RPATH|RUNPATH)\)/ { print }')
  case $rpath in
    *"$build"*) fail "installed libvertex.so keeps an RPATH into the build tree: $rpath" ;;
    *) ok "installed libvertex.so has no RPATH into the build tree" ;;
  esac
fi

# --- 3. private dependencies -------------------------------------------------
if [ -z "$other_libs" ]; then
  ok "pkg-config --libs vertex is -L<libdir> -lvertex only"
else
  fail "pkg-config --libs vertex leaks link flags besides -lvertex:$other_libs"
fi
case " $static_libs " in
  *" -lcholmod "*) ok "pkg-config --static --libs vertex has -lcholmod (Libs.private)" ;;
  *) fail "pkg-config --static --libs vertex lacks -lcholmod" ;;
esac
case " $static_libs " in
  *" -lgsl "*) ok "pkg-config --static --libs vertex has -lgsl (Requires.private: gsl)" ;;
  *) fail "pkg-config --static --libs vertex lacks -lgsl" ;;
esac
case " $cflags " in
  *suitesparse* | *cholmod* | *VX_BUILDING_LIBRARY*)
    fail "pkg-config --cflags vertex exposes library internals: $cflags" ;;
  *) ok "pkg-config --cflags vertex exposes no CHOLMOD path or build-only define" ;;
esac

# --- 5. README examples = hello.c, tissue.c ----------------------------------
# readme_block N FILE WHAT: the N-th ```c block of the README is FILE verbatim
readme_block() {
  awk -v want="$1" '/^```c[ \t]*$/ { n++; if (n == want) { on = 1; next } }
    on && /^```/ { exit } on { print }' "$root/README.md" > "$tmp/readme_$1.c"
  if cmp -s "$tmp/readme_$1.c" "$srcdir/$2"; then
    ok "README.md's $3 is tests/infra/downstream/$2 verbatim"
  else
    diff -u "$srcdir/$2" "$tmp/readme_$1.c" | sed 's/^/       /' || true
    fail "README.md's $3 (\`\`\`c block $1) differs from tests/infra/downstream/$2 (diff above)"
  fi
}
if [ -f "$root/README.md" ]; then
  readme_block 1 hello.c "C example"
  readme_block 2 tissue.c "\"bring your own tissue\" example"
else
  fail "$root/README.md does not exist"
fi

# --- 4. build and run outside the tree ----------------------------------------
extra=()
if [ "$sanitize" != none ] && [ -n "$sanitize" ]; then
  # the sanitizer runtime must be loaded first: build the programs with it too
  extra=("-fsanitize=$sanitize" -fno-omit-frame-pointer)
fi
want_version=$(awk '/#define VX_VERSION_(MAJOR|MINOR|PATCH) / { v[$2] = $3 }
  END { print v["VX_VERSION_MAJOR"] "." v["VX_VERSION_MINOR"] "." v["VX_VERSION_PATCH"] }' \
  "$incdir/vertex/version.h")

cp "$srcdir/hello.c" "$srcdir/hello.cpp" "$srcdir/tissue.c" "$work/"

# run_program NAME: run $work/NAME against the installed library and check
# its output; the output is left in $work/NAME.out
run_program() {
  local name=$1 out=$work/$1.out resolved
  if command -v ldd >/dev/null 2>&1; then
    resolved=$(LD_LIBRARY_PATH=$libdir ldd "$work/$name" | awk '$1 ~ /^libvertex\.so/ { print $3 }')
    case $resolved in
      "$libdir"/libvertex.so*) ok "$name loads the installed ${resolved#"$dest"}" ;;
      *) fail "$name resolves libvertex to '$resolved', not into $libdir" ;;
    esac
  fi
  local rc=0
  (cd "$work" && LD_LIBRARY_PATH=$libdir "./$name") > "$out" 2> "$work/$name.err" || rc=$?
  sed 's/^/       | /' "$out" "$work/$name.err"
  if [ "$rc" -ne 0 ]; then
    fail "$name exited with status $rc (max force not below 1e-8, or an error above)"
    return
  fi
  ok "$name ran: max force below 1e-8"
  if grep -qx "libvertex $want_version" "$out"; then
    ok "$name: vx_version() is $want_version, as in the installed vertex/version.h"
  else
    fail "$name: vx_version() line is '$(head -n 1 "$out")', installed headers say $want_version"
  fi
  if awk '$1 == "energy" && $2 + 0 > 0 && $2 + 0 < 1e300 { found = 1 } END { exit !found }' "$out"; then
    ok "$name: energy is a finite positive number"
  else
    fail "$name: no finite positive 'energy' line in its output"
  fi
  if awk '$1 == "max_force" && $2 + 0 >= 0 && $2 + 0 < 1e-8 { found = 1 } END { exit !found }' "$out"; then
    ok "$name: printed max_force < 1e-8"
  else
    fail "$name: printed max_force missing or not below 1e-8"
  fi
}

# build COMPILER STD SOURCE PROGRAM: compile $work/SOURCE against the
# installed libvertex (-std=STD, every warning an error) into PROGRAM; the
# compiler's output is shown when it fails
build() {
  local compiler=$1 std=$2 src=$3 prog=$4
  # shellcheck disable=SC2086  # pkg-config output is a list of words
  if (cd "$work" && $compiler -std="$std" -Wall -Wextra -pedantic -Werror "${extra[@]}" $cflags \
        -o "$prog" "$src" $libs) > "$work/$prog.cc.log" 2>&1; then
    return 0
  fi
  cat "$work/$prog.cc.log"
  return 1
}

if build "$cc" c99 hello.c hello_c; then
  ok "built hello.c: $cc -std=c99 -Wall -Wextra -pedantic -Werror ${extra[*]} \$(pkg-config --cflags --libs vertex)"
  run_program hello_c
else
  fail "compiling hello.c against the installed libvertex failed (log above)"
fi

if build "$cc" c99 tissue.c tissue_c; then
  ok "built tissue.c (README: bring your own tissue) the same way"
  run_program tissue_c
  if head -c 200 "$work/tissue.vtp" 2> /dev/null | grep -q '<VTKFile type="PolyData"'; then
    ok "tissue_c wrote tissue.vtp (VTK XML PolyData)"
  else
    fail "tissue_c did not write a VTK PolyData file tissue.vtp"
  fi
else
  fail "compiling tissue.c against the installed libvertex failed (log above)"
fi

# --- 6. the Python package, installed ----------------------------------------
python=${VX_PYTHON:-}
if [ -z "$python" ]; then
  echo "SKIP Python half: the Python package is not built (-Dpython, python3)"
else
  awk '/^```python[ \t]*$/ { on = 1; next } on && /^```/ { exit } on { print }' \
    "$root/README.md" > "$tmp/readme.py"
  if cmp -s "$tmp/readme.py" "$srcdir/hello.py"; then
    ok "README.md's Python example is tests/infra/downstream/hello.py verbatim"
  else
    diff -u "$srcdir/hello.py" "$tmp/readme.py" | sed 's/^/       /' || true
    fail "README.md's Python example (\`\`\`python block) differs from tests/infra/downstream/hello.py"
  fi
  pkg=$(find "$dest" -path '*/vertex/__init__.py' | head -n 1)
  if [ -z "$pkg" ]; then
    fail "no vertex/__init__.py installed under $dest"
  else
    pydir=$(dirname "$(dirname "$pkg")")
    ok "Python package installed in ${pydir#"$dest"}/vertex"
    [ -f "$pydir/vertex/_paths.py" ] && ok "vertex/_paths.py (where the library is) installed" ||
      fail "vertex/_paths.py not installed"
    pyenv=(env -u VERTEX_LIBRARY PYTHONPATH="$pydir" PYTHONDONTWRITEBYTECODE=1)
    if [ "$sanitize" != none ] && [ -n "$sanitize" ] && [ -n "${VX_ASAN_RT:-}" ]; then
      # an ASan-built library in an uninstrumented interpreter: runtime first;
      # the interpreter's own allocations at exit are not leaks of libvertex
      pyenv+=(LD_PRELOAD="$VX_ASAN_RT" ASAN_OPTIONS=detect_leaks=0)
    fi
    cp "$srcdir/hello.py" "$work/"
    if ! "${pyenv[@]}" "$python" -c 'import numpy' 2> /dev/null; then
      echo "SKIP Python example: numpy missing for $python (Debian: python3-numpy)"
    elif (cd "$work" && "${pyenv[@]}" "$python" -c 'import vertex; print(vertex.library_path)') \
           > "$work/pylib.out" 2> "$work/pylib.err"; then
      case $(cat "$work/pylib.out") in
        "$libdir"/libvertex.so*) ok "the installed package loads the installed $(sed "s|^$dest||" "$work/pylib.out")" ;;
        *) fail "the installed package loads '$(cat "$work/pylib.out")', not the library in $libdir" ;;
      esac
      if (cd "$work" && "${pyenv[@]}" "$python" hello.py) > "$work/hello_py.out" 2> "$work/hello_py.err"; then
        sed 's/^/       | /' "$work/hello_py.out"
        if grep -Eqx 't = 1\.00 tau, W/N = 0\.4[0-9]+, T1s = [0-9]+' "$work/hello_py.out"; then
          ok "hello.py (README) ran against the installed package and library"
        else
          fail "hello.py printed an unexpected line (above)"
        fi
      else
        sed 's/^/       | /' "$work/hello_py.out" "$work/hello_py.err"
        fail "hello.py failed against the installed package (output above)"
      fi
    else
      sed 's/^/       | /' "$work/pylib.err"
      fail "import vertex from the installed package failed (above)"
    fi
  fi
fi

if [ -z "$cxx" ]; then
  echo "SKIP C++ half: no C++ compiler (Debian: g++)"
  finish 77
fi
if build "$cxx" c++11 hello.cpp hello_cpp; then
  ok "built hello.cpp: $cxx -std=c++11 -Wall -Wextra -pedantic -Werror ${extra[*]} \$(pkg-config --cflags --libs vertex)"
  run_program hello_cpp
else
  fail "compiling hello.cpp against the installed libvertex failed (log above)"
fi

if [ -s "$work/hello_c.out" ] && [ -s "$work/hello_cpp.out" ]; then
  if cmp -s "$work/hello_c.out" "$work/hello_cpp.out"; then
    ok "the C and C++ programs print identical results"
  else
    diff -u "$work/hello_c.out" "$work/hello_cpp.out" | sed 's/^/       /' || true
    fail "the C and C++ programs print different results (diff above)"
  fi
fi

finish
