#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Line and branch coverage of src/ by the host-double unit and tool suites
# (gcc --coverage, gcovr). Prints the per-file table (uncovered lines listed)
# and the totals; fails when line coverage drops below CCAL_MIN_LINES
# (default 95 %) or branch coverage below CCAL_MIN_BRANCHES (default 85 %),
# and when an untaken branch outcome has no reason in
# scripts/coverage-uncovered.py (the list: build/coverage-uncovered.txt).
# Usage: bash scripts/coverage.sh
set -uo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
dir=build/host-coverage
rm -rf "$dir"
meson setup "$dir" -Dreal=double -Dbuildtype=debug -Db_coverage=true -Dtests=enabled > build/coverage.setup.log 2>&1 \
  || { tail -n 20 build/coverage.setup.log; exit 1; }
ninja -C "$dir" > build/coverage.build.log 2>&1 || { tail -n 20 build/coverage.build.log; exit 1; }
meson test -C "$dir" --suite unit --suite tools --num-processes 2 > build/coverage.test.log 2>&1 \
  || { grep -E 'FAIL|TIMEOUT' build/coverage.test.log | head; exit 1; }
cd "$dir"
# per file: lines, then branches (gcovr 5.2: -b for the branch table)
gcovr -r ../.. --filter '../../src/' --object-directory . -s . 2>/dev/null | tee ../coverage.txt | tail -n 30
gcovr -r ../.. --filter '../../src/' --object-directory . -b . 2>/dev/null | tail -n 22
gcovr -r ../.. --filter '../../src/' --object-directory . --json -o ../coverage.json . 2>/dev/null
cd "$top"
lines=$(grep -E '^lines:' build/coverage.txt | sed -E 's/lines: ([0-9.]+)%.*/\1/')
branches=$(grep -E '^branches:' build/coverage.txt | sed -E 's/branches: ([0-9.]+)%.*/\1/')
min=${CCAL_MIN_LINES:-95}
minb=${CCAL_MIN_BRANCHES:-85}
python3 scripts/coverage-uncovered.py build/coverage.json build/coverage-uncovered.txt || exit 1
if ! python3 -c "import sys; sys.exit(0 if float('$lines') >= float('$min') and float('$branches') >= float('$minb') else 1)"; then
  echo "coverage: lines $lines % (at least $min %), branches $branches % (at least $minb %): FAILED"; exit 1
fi
echo "coverage: lines $lines % (at least $min %), branches $branches % (at least $minb %)"
