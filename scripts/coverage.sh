#!/usr/bin/env bash
# Line and branch coverage of src/ by the host-double unit and tool suites
# (gcc --coverage, gcovr). Prints the per-file table (uncovered lines listed)
# and the totals; fails when line coverage drops below CCAL_MIN_LINES
# (default 95 %). Branch coverage is reported (goal 85 %, not yet met).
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
lines=$(grep -E '^lines:' ../coverage.txt | sed -E 's/lines: ([0-9.]+)%.*/\1/')
min=${CCAL_MIN_LINES:-95}
if ! python3 -c "import sys; sys.exit(0 if float('$lines') >= float('$min') else 1)"; then
  echo "coverage: lines $lines % < $min %"; exit 1
fi
echo "coverage: lines $lines % (at least $min %)"
