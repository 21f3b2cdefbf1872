#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Static analysis of src/, ports/ and tools/: cppcheck, gcc -fanalyzer and
# clang-tidy (checks in .clang-tidy: bugprone-*, clang-analyzer-*,
# cert-err33-c). A finding is suppressed only inline, with its reason on the
# same comment (cppcheck-suppress ID ; reason / NOLINTNEXTLINE(check): reason).
# Prints one line per analyser with its count; exit status non-zero on any.
# Usage: bash scripts/static-analysis.sh cppcheck|analyzer|clang-tidy BUILD_DIR
set -uo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
which=$1
build=${2:-build/host-double}
incs=(-Iinclude -I"$build/include" -Isrc -Iports/posix-serial -Iports/v4l2 -Itools)
files=(src/*.c ports/posix-serial/*.c ports/v4l2/*.c tools/*.c)
log="build/static-$which.log"
mkdir -p build
case "$which" in
  cppcheck)
    cppcheck --quiet --enable=warning,portability,performance --inline-suppr --std=c99 -D__GNUC__ \
      "${incs[@]}" --template='{file}:{line}: {severity}: {id}: {message}' \
      "${files[@]}" ports/cortex-m/example.c > "$log" 2>&1
    n=$(grep -cE '^(src|ports|tools)/' "$log")
    ;;
  analyzer)
    obj=$(mktemp -d) # objects go here: never -o /dev/null (run as root, a tool that
                     # replaces its output file would replace the device)
    # two halves of the files at once (two cores), each with its own log
    for half in 0 1; do
      : > "$log.$half"
      for i in "${!files[@]}"; do
        [ $((i % 2)) -eq "$half" ] || continue
        gcc -std=c99 -fanalyzer -O1 -c -o "$obj/a$half.o" "${incs[@]}" "${files[$i]}" >> "$log.$half" 2>&1
      done &
    done
    wait
    cat "$log.0" "$log.1" > "$log"
    rm -rf "$obj" "$log.0" "$log.1"
    n=$(grep -c 'warning:' "$log")
    ;;
  clang-tidy)
    [ -f "$build/compile_commands.json" ] || { echo "static-analysis: no $build/compile_commands.json"; exit 1; }
    for half in 0 1; do
      : > "$log.$half"
      for i in "${!files[@]}"; do
        [ $((i % 2)) -eq "$half" ] || continue
        clang-tidy -quiet -p "$build" "${files[$i]}" >> "$log.$half" 2>/dev/null
      done &
    done
    wait
    cat "$log.0" "$log.1" > "$log"
    rm -f "$log.0" "$log.1"
    n=$(grep -cE '(warning|error):' "$log")
    ;;
  *) echo "usage: $0 cppcheck|analyzer|clang-tidy [BUILD_DIR]" >&2; exit 2 ;;
esac
if [ "$n" -ne 0 ]; then
  grep -E '^(src|ports|tools)/|warning:|error:' "$log" | head -n 40
  echo "static-analysis $which: $n finding(s) (full log: $log)"
  exit 1
fi
echo "static-analysis $which: 0 findings over ${#files[@]} files"
