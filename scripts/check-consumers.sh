#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The two ways a project consumes cornercal besides copying the sources:
#  1. as a Meson subproject (tests/consumers/subproject): the parent builds
#     the library and the one port it asks for (dependency('cornercal'),
#     dependency('cornercal-serial')) and nothing else of cornercal: no tests,
#     tools, bench, shared library, and no -Werror on our files;
#  2. installed, from CMake through pkg-config (tests/consumers/cmake):
#     pkg_check_modules(... IMPORTED_TARGET cornercal) builds and runs the
#     README's first example against the installed library.
# Usage: bash scripts/check-consumers.sh
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "check-consumers: $*"; exit 1; }

# -- 1. subproject
parent="$work/parent"
mkdir -p "$parent/subprojects/cornercal"
cp "$top"/tests/consumers/subproject/* "$parent/"
cp "$top/tests/plain/hello.c" "$parent/"
(cd "$top" && git ls-files -z | tar --null -T - -cf -) | tar -C "$parent/subprojects/cornercal" -xf -
meson setup "$parent/b" "$parent" > "$work/sub-setup.log" 2>&1 || { cat "$work/sub-setup.log"; fail "subproject setup failed"; }
ninja -C "$parent/b" > "$work/sub-build.log" 2>&1 || { cat "$work/sub-build.log"; fail "subproject build failed"; }
"$parent/b/hello" || fail "the parent's hello failed"
"$parent/b/serial-user" || fail "the parent's serial user failed"
built=$(grep -c '^\[' "$work/sub-build.log" || true)
# what was built of cornercal: object files and libraries under subprojects/cornercal
made=$(cd "$parent/b/subprojects/cornercal" && find . -type f \( -name '*.o' -o -name '*.a' -o -name '*.so*' -o -perm -u+x \) | sort)
echo "$made" | grep -qE 'tools/|bench/|tests/|\.so' && { echo "$made"; fail "the subproject built more than the library and the port"; }
echo "$made" | grep -q 'libcornercal.a' || fail "no libcornercal.a in the subproject"
echo "$made" | grep -q 'libcornercal-serial.a' || fail "no libcornercal-serial.a in the subproject"
echo "$made" | grep -q 'v4l2' && fail "the v4l2 port was built though nobody asked for it"
python3 - "$parent/b/compile_commands.json" <<'PY' || fail "-Werror on cornercal's files in the parent's build"
import json, sys
cmds = [c["command"] for c in json.load(open(sys.argv[1])) if "subprojects/cornercal" in c["file"]]
sys.exit(1 if not cmds or any("-Werror" in c.split() for c in cmds) else 0)
PY
echo "check-consumers: subproject: $built build steps; built of cornercal: $(echo "$made" | grep -c '\.a$') libraries, no tests, tools or shared library"

# -- 2. installed, consumed by CMake via pkg-config
if ! command -v cmake > /dev/null; then
  fail "cmake is not installed (scripts/deps.sh test installs it)"
fi
prefix="$work/prefix"
meson setup "$work/inst" "$top" --prefix="$prefix" -Dtests=disabled -Dtools=disabled > "$work/inst-setup.log" 2>&1 ||
  { cat "$work/inst-setup.log"; fail "install setup failed"; }
ninja -C "$work/inst" install > "$work/inst.log" 2>&1 || { cat "$work/inst.log"; fail "install failed"; }
pc=$(dirname "$(find "$prefix" -name cornercal.pc | head -n 1)")
[ -n "$pc" ] || fail "no cornercal.pc installed"
for f in cornercal-serial.pc include/ccal/ccal_serial.h include/ccal/config.h; do
  find "$prefix" -path "*$f" | grep -q . || fail "$f not installed"
done
cons="$work/cmake"
mkdir -p "$cons"
cp "$top/tests/consumers/cmake/CMakeLists.txt" "$top/tests/plain/hello.c" "$cons/"
PKG_CONFIG_PATH="$pc" cmake -S "$cons" -B "$cons/b" > "$work/cmake.log" 2>&1 || { cat "$work/cmake.log"; fail "cmake configure failed"; }
cmake --build "$cons/b" > "$work/cmake-build.log" 2>&1 || { cat "$work/cmake-build.log"; fail "cmake build failed"; }
"$cons/b/hello" || fail "the CMake consumer's hello failed"
echo "check-consumers: CMake found cornercal through pkg-config ($pc) and its hello runs"
echo "check-consumers: ok"
