#!/usr/bin/env bash
# Builds the wire decoder's libFuzzer target with clang (library and target
# instrumented; address and undefined sanitizers, no recovery) and runs it
# for CCAL_FUZZ_SECONDS (default 60) from the seed corpus in
# tests/fuzz/corpus/wire (copied: the repository's corpus is not modified).
# Exit status 0 when no property failed. Usage: bash scripts/fuzz-wire.sh
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
secs=${CCAL_FUZZ_SECONDS:-60}
dir=build/fuzz
san=-fsanitize=address,undefined
rm -rf "$dir"
CC=clang meson setup "$dir" -Dreal=double -Dbuildtype=debugoptimized -Dtests=disabled \
  -Dtools=disabled -Dc_args="$san -fno-sanitize-recover=all -fsanitize=fuzzer-no-link" \
  -Dc_link_args="$san" > build/fuzz.setup.log 2>&1 || { tail -n 20 build/fuzz.setup.log; exit 1; }
ninja -C "$dir" src/libcornercal.a > build/fuzz.build.log 2>&1 || { tail -n 20 build/fuzz.build.log; exit 1; }
clang -std=c99 -Wall -Wextra -Wpedantic -Werror -g -O1 -fsanitize=fuzzer,address,undefined \
  -fno-sanitize-recover=all -I include -I "$dir/include" tests/fuzz/fuzz_wire.c "$dir/src/libcornercal.a" \
  -lm -o "$dir/fuzz_wire"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp tests/fuzz/corpus/wire/* "$work/"
# every seed on its own first (the properties hold on them), then the bounded run
set +e
"$dir/fuzz_wire" -runs=0 tests/fuzz/corpus/wire/* > "$dir/seeds.log" 2>&1
rc_seeds=$?
"$dir/fuzz_wire" -max_total_time="$secs" -max_len=4096 -print_final_stats=1 \
  -artifact_prefix="$dir/" "$work" > "$dir/run.log" 2>&1
rc_run=$?
set -e
grep -E 'stat::number_of_executed_units|Done|ERROR|SUMMARY|deadly' "$dir/seeds.log" "$dir/run.log" || true
if [ $rc_seeds -ne 0 ] || [ $rc_run -ne 0 ]; then
  echo "fuzz-wire: FAILED (logs and artifacts in $dir)"; exit 1
fi
echo "fuzz-wire: ok"
