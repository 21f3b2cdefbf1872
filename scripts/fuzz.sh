#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets with clang (library, tool parsers and target
# instrumented; address and undefined sanitizers, no recovery) and runs each
# named one for CCAL_FUZZ_SECONDS (default 10) from its seed corpus in
# tests/fuzz/corpus/NAME (copied: the repository's corpus is not modified).
# Every seed is first run on its own. Exit status 0 when no property failed.
# Usage: bash scripts/fuzz.sh NAME...   (wire corner tri csv pgm scene camfile)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
secs=${CCAL_FUZZ_SECONDS:-10}
dir=build/fuzz
san="-fsanitize=address,undefined,float-cast-overflow"
flags="-std=c99 -Wall -Wextra -Wpedantic -Werror -g -O1 -fno-sanitize-recover=all"
mkdir -p build
if [ ! -f "$dir/src/libcornercal.a" ] || [ "${CCAL_FUZZ_REBUILD:-1}" = 1 ]; then
  rm -rf "$dir"
  CC=clang meson setup "$dir" -Dreal=double -Dbuildtype=debugoptimized -Dtests=disabled \
    -Dtools=disabled -Dports=disabled -Dc_args="$san -fno-sanitize-recover=all -fsanitize=fuzzer-no-link" \
    -Dc_link_args="$san" > build/fuzz.setup.log 2>&1 || { tail -n 20 build/fuzz.setup.log; exit 1; }
  ninja -C "$dir" src/libcornercal.a > build/fuzz.build.log 2>&1 || { tail -n 20 build/fuzz.build.log; exit 1; }
fi
# the tool sources each target exercises (host code: POSIX, the heap)
tools_of() {
  case "$1" in
    wire) echo "" ;;
    corner) echo "tools/corner_file.c" ;;
    tri) echo "tools/tri_file.c" ;;
    csv) echo "tools/csv.c" ;;
    pgm) echo "tools/pgm.c" ;;
    scene) echo "tools/scene_file.c" ;;
    camfile) echo "tools/camera_file.c tools/out.c -DCCAL_HAVE_YAML=1 -lyaml" ;;
    *) echo "fuzz.sh: unknown target $1" >&2; return 1 ;;
  esac
}
fail=0
for name in "$@"; do
  srcs=$(tools_of "$name")
  # shellcheck disable=SC2086
  clang $flags -D_GNU_SOURCE -fsanitize=fuzzer $san -I include -I "$dir/include" -I tools -I tests/fuzz \
    "tests/fuzz/fuzz_$name.c" $srcs "$dir/src/libcornercal.a" -lm -o "$dir/fuzz_$name"
  work=$(mktemp -d)
  cp "tests/fuzz/corpus/$name"/* "$work/"
  set +e
  "$dir/fuzz_$name" -runs=0 -close_fd_mask=2 "tests/fuzz/corpus/$name"/* > "$dir/$name.seeds.log" 2>&1
  rc_seeds=$?
  "$dir/fuzz_$name" -max_total_time="$secs" -max_len=16384 -print_final_stats=1 -timeout=10 -close_fd_mask=2 \
    -rss_limit_mb=2048 -artifact_prefix="$dir/$name-" "$work" > "$dir/$name.run.log" 2>&1
  rc_run=$?
  set -e
  rm -rf "$work"
  execs=$(grep -E 'stat::number_of_executed_units' "$dir/$name.run.log" | awk '{print $2}' | tail -n 1 || true)
  if [ $rc_seeds -ne 0 ] || [ $rc_run -ne 0 ]; then
    grep -E 'property failed|ERROR|SUMMARY|deadly|runtime error' "$dir/$name.seeds.log" "$dir/$name.run.log" | head -n 20 || true
    echo "fuzz-$name: FAILED (logs and artifacts in $dir)"
    fail=1
  else
    echo "fuzz-$name: ok, ${execs:-?} executions in ${secs} s"
  fi
done
exit $fail
