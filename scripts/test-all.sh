#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The test command: installs what is missing, builds every configuration and
# runs every test in each; prints "N passed, N failed" over all of them last.
# Exit status non-zero if anything failed. Usage: bash scripts/test-all.sh
set -uo pipefail
exec < /dev/null # nothing reads the terminal (meson's compiler probes read stdin)
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
bash scripts/deps.sh test || { echo "test-all: installing packages failed"; echo "0 passed, 1 failed"; exit 1; }
cmocka_src=$(bash scripts/fetch-cmocka.sh) || { echo "test-all: fetching CMocka failed"; echo "0 passed, 1 failed"; exit 1; }

STACK_BOUND=512   # bytes per library function on the Cortex-M4F (-Wstack-usage)
total_p=0
total_f=0
report=()
lap=$SECONDS
# record LINE: one line of the summary, with the seconds since the last one
record() { report+=("$1 [$((SECONDS - lap)) s]"); lap=$SECONDS; }

run_config() {
  local name=$1; shift
  local dir="build/$name"
  echo
  echo "=== $name: meson setup $* ==="
  rm -rf "$dir"
  if ! meson setup "$dir" "$@" > "build/$name.setup.log" 2>&1; then
    tail -n 30 "build/$name.setup.log"
    echo "=== $name: setup FAILED ==="
    total_f=$((total_f + 1)); record "$name: setup failed"; return
  fi
  if ! ninja -C "$dir" > "build/$name.build.log" 2>&1; then
    grep -E 'error|warning' "build/$name.build.log" | head -n 40
    echo "=== $name: build FAILED ==="
    total_f=$((total_f + 1)); record "$name: build failed"; return
  fi
  # shellcheck disable=SC2086 # TEST_ARGS: words for meson test
  meson test -C "$dir" --print-errorlogs --num-processes 2 ${TEST_ARGS:-} || true
  local listed p f
  listed=$(meson test -C "$dir" --list 2>/dev/null | grep -c ' / ')
  if ! read -r p f < <(python3 scripts/count-tests.py "$dir/meson-logs/testlog.json" \
                         --expect "$listed" --min "${MIN_TESTS:-1}") || [ -z "${f:-}" ]; then
    p=0; f=1; echo "=== $name: counting the tests failed ==="
  fi
  total_p=$((total_p + p)); total_f=$((total_f + f))
  record "$name: $p passed, $f failed"
}

mkdir -p build
MIN_TESTS=33 run_config host-double -Dreal=double -Dbuildtype=debugoptimized -Dtests=enabled
# static analysis over src/, ports/, tools/ (clang-tidy reads host-double's compile_commands.json)
for a in cppcheck analyzer clang-tidy; do
  echo
  echo "=== static analysis: $a ==="
  if bash scripts/static-analysis.sh "$a" build/host-double; then
    total_p=$((total_p + 1)); record "static-$a: 1 passed, 0 failed"
  else
    total_f=$((total_f + 1)); record "static-$a: 0 passed, 1 failed"
  fi
done
MIN_TESTS=33 run_config host-float -Dreal=float -Dbuildtype=debugoptimized -Dtests=enabled
MIN_TESTS=32 run_config host-asan -Dreal=double -Dbuildtype=debug -Dtests=enabled -Db_sanitize=address,undefined \
  -Dc_args=-fno-sanitize-recover=all -Dc_link_args=-fno-sanitize-recover=all
# clang's UBSan as well: float-cast-overflow (a float converted to an integer
# it does not fit) and pointer arithmetic on NULL, which gcc does not check
MIN_TESTS=32 CC=clang run_config host-clang-asan -Dreal=double -Dbuildtype=debug -Dtests=enabled -Db_sanitize=address,undefined \
  -Db_lundef=false "-Dc_args=-fsanitize=float-cast-overflow -fno-sanitize-recover=all" \
  "-Dc_link_args=-fsanitize=float-cast-overflow -fno-sanitize-recover=all"
# QEMU's system emulation runs at very different speeds on different
# machines (the chessboard test, before its renderer sampled only the
# pixels on an edge, took 146 s on one and over 300 s on another): the
# M4F tests get three times their timeouts
MIN_TESTS=20 TEST_ARGS="--timeout-multiplier 3" run_config cortex-m4f -Dtests=enabled --cross-file ports/cross/cortex-m4f.ini -Dreal=float \
  -Dbuildtype=release -Dstack_usage=$STACK_BOUND \
  -Dcmocka_src="$cmocka_src" -Dcmocka_config=picolibc
# camera files on the SBC as well (Debian's libyaml-dev:armhf, scripts/deps.sh)
MIN_TESTS=38 run_config armhf -Dtests=enabled --cross-file ports/cross/armhf-linux.ini -Dreal=double \
  -Dbuildtype=debugoptimized -Dcmocka_src="$cmocka_src" -Dcmocka_config=posix -Dcamera_files=enabled

# lane NAME TITLE COMMAND...: one check of the whole tree, one line of the summary
lane() {
  local name=$1 title=$2
  shift 2
  echo
  echo "=== $title ==="
  if "$@"; then
    total_p=$((total_p + 1)); record "$name: 1 passed, 0 failed"
  else
    total_f=$((total_f + 1)); record "$name: 0 passed, 1 failed"
  fi
}
# the 512-byte frame bound without -fPIC as well (the M4F build above has it),
# and every public entry point's worst-case stack depth from the call graph
m4f_stack() {
  rm -rf build/m4f-nopic
  meson setup build/m4f-nopic --cross-file ports/cross/cortex-m4f.ini -Dreal=float -Dbuildtype=release \
    -Dstack_usage=$STACK_BOUND -Db_staticpic=false -Dtests=disabled > build/m4f-nopic.setup.log 2>&1 &&
  ninja -C build/m4f-nopic src/libcornercal.a > build/m4f-nopic.build.log 2>&1 || {
    grep -E 'error|warning' build/m4f-nopic.build.log | head -n 20; return 1; }
  echo "--- without -fPIC (worst-case depth per public entry point; bound 2048 B) ---"
  python3 scripts/stack-depth.py build/m4f-nopic --bound 2048 --top 12 &&
  if [ -d build/cortex-m4f/src/libcornercal.a.p ]; then
    echo "--- with -fPIC (the cortex-m4f configuration) ---"
    python3 scripts/stack-depth.py build/cortex-m4f --bound 2048 --top 12
  fi
}
lane m4f-stack "Cortex-M4F stack: the $STACK_BOUND-byte frame bound without -fPIC, call-graph depth of each entry point" m4f_stack
lane coverage "coverage of src/ by the host-double unit and tool suites (gcovr)" bash scripts/coverage.sh
lane spdx "licence lines (SPDX) in every source, header, script and build file" python3 scripts/check-spdx.py
lane plain-build "the README's build without Meson, as written (host cc, arm-none-eabi-gcc)" \
  bash scripts/check-plain-build.sh
lane consumers "consumers: cornercal as a Meson subproject, and installed for CMake (pkg-config)" \
  bash scripts/check-consumers.sh
lane mutation-sample \
  "mutation: a sample of tests/mutation/{mutants,operators}.jsonl against host-double with ASan (full run: scripts/mutate.py)" \
  python3 scripts/mutate.py --sample "${CCAL_MUTANTS:-4}" --seed "$(date +%j)" --strict --lazy

echo
echo "=== fuzz: libFuzzer on the wire decoder and every tool parser, ${CCAL_FUZZ_SECONDS:-10} s each ==="
rebuild=1 # the instrumented library is built once, for the first target
for name in wire corner tri csv pgm scene camfile; do
  if CCAL_FUZZ_REBUILD=$rebuild bash scripts/fuzz.sh "$name" > "build/fuzz-$name.log" 2>&1; then
    total_p=$((total_p + 1)); record "fuzz-$name: 1 passed, 0 failed"
  else
    total_f=$((total_f + 1)); record "fuzz-$name: 0 passed, 1 failed"
  fi
  cat "build/fuzz-$name.log"
  rebuild=0
done

if [ -f build/cortex-m4f/src/libcornercal.a ]; then
  echo
  echo "=== cortex-m4f: size of the library objects (arm-none-eabi-size) ==="
  arm-none-eabi-size -t build/cortex-m4f/src/libcornercal.a
  if [ -f build/cortex-m4f/ports/cortex-m/ccal-m4f-example ]; then
    echo "=== cortex-m4f: bare-metal example (map: build/cortex-m4f/ports/cortex-m/ccal-m4f-example.map) ==="
    arm-none-eabi-size build/cortex-m4f/ports/cortex-m/ccal-m4f-example
  fi
  echo "=== cortex-m4f: deepest stack frames (-fstack-usage; bound $STACK_BOUND bytes) ==="
  cat build/cortex-m4f/src/libcornercal.a.p/*.su | sort -t$'\t' -k2 -n -r | head -n 8
fi

echo
echo "=== summary ==="
for line in "${report[@]}"; do echo "  $line"; done
echo "  (whole command: $SECONDS s)"
echo "$total_p passed, $total_f failed"
[ "$total_f" -eq 0 ]
