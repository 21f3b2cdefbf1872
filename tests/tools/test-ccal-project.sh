#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ccal-project on the bundled Kaneko data: the JSON report reproduces Table 2
# to within 1e-3 px, and malformed input exits 2 with a file:line message and
# nothing on stdout.
set -euo pipefail
# In a cross build the emulator comes from the cross file's tool_wrapper.
wrapper=${CCAL_TOOL_WRAPPER:-}
tool() { $wrapper "$tool_path" "$@"; }
tool_path=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

tool --json --compare "$data/observations.csv" --kaneko "$data/cameras.csv" "$data/points.csv" > "$tmp/out.json"
python3 - "$tmp/out.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert len(d["cameras"]) == 2, d["cameras"]
assert len(d["projections"]) == 10, len(d["projections"])
worst = max(max(abs(p["xgb"] - p["xgb_ref"]), abs(p["zgb"] - p["zgb_ref"])) for p in d["projections"])
assert worst < 1e-3, worst
assert abs(d["max_abs_diff_px"] - worst) < 2e-6, (d["max_abs_diff_px"], worst)  # JSON values carry 6 decimals
print("json ok, worst", worst)
PY

# a camera row with a non-number
sed 's/^A,1.46,/A,1.4x6,/' "$data/cameras.csv" > "$tmp/bad.csv"
set +e
tool --kaneko "$tmp/bad.csv" "$data/points.csv" > "$tmp/stdout" 2> "$tmp/stderr"
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "expected exit 2, got $rc"; exit 1; }
[ ! -s "$tmp/stdout" ] || { echo "partial output on error:"; cat "$tmp/stdout"; exit 1; }
grep -q "bad.csv:5: column 'Ox'" "$tmp/stderr" || { echo "message lacks file:line:"; cat "$tmp/stderr"; exit 1; }

# a truncated row
head -n 5 "$data/cameras.csv" | sed '$ s/,790$//' > "$tmp/trunc.csv"
set +e
tool --kaneko "$tmp/trunc.csv" "$data/points.csv" > "$tmp/stdout" 2> "$tmp/stderr"
rc=$?
set -e
[ "$rc" -eq 2 ] && [ ! -s "$tmp/stdout" ] || { echo "truncated file: rc $rc"; exit 1; }
grep -q "trunc.csv:5: 7 fields, the header has 8" "$tmp/stderr" || { cat "$tmp/stderr"; exit 1; }

tool --help | grep -q "usage: ccal-project"
set +e
tool --bogus > /dev/null 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "--bogus: expected 2, got $rc"; exit 1; }
echo "ccal-project tests ok"
