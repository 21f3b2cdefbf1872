#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ccal-plan on Nomura 2005's §5.3 example: eq (27) sigma_F and eq (31)
# sigma_RZ within 1 % of 9.58e-3 / 5.88e-4, the full covariance of the
# 10 x 10 set-up (docs/papers.md §3.3: 9.68e-3, 6.25e-4), an optimum near 1.6,
# --svg, and usage errors.
set -euo pipefail
wrapper=${CCAL_TOOL_WRAPPER:-}
tool() { $wrapper "$tool_path" "$@"; }
tool_path=$1
real=${CCAL_REAL:-double}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=(--focal-mm 16 --pixel-mm 0.013 --width-px 512 --grid 10 --sigma-px 1)
tool --json "${args[@]}" --depth-ratio 1.6 --svg "$tmp/plan.svg" > "$tmp/a.json"
tool --json "${args[@]}" --depth-ratio optimal > "$tmp/b.json"
res=(--focal-mm 16 --pixel-mm 0.013 --width-px 512 --res 0.138889 --sigma-px 1)
tool --json "${res[@]}" --depth-ratio optimal > "$tmp/c.json"
tool --json "${res[@]}" --depth-ratio 1.69 > "$tmp/d.json" 2> "$tmp/d.err"
grep -q "outside the image" "$tmp/d.err"
bopt=$(python3 -c "import json; print(json.load(open('$tmp/b.json'))['depth_ratio'])")
for m in $(python3 -c "print($bopt - 0.05, $bopt + 0.05)"); do
  tool --json "${args[@]}" --depth-ratio "$m" > "$tmp/e$m.json"
done
python3 - "$tmp" "$real" <<'PY'
import json, sys, xml.etree.ElementTree as ET
t, real = sys.argv[1], sys.argv[2]
tol = 2e-3 if real == "float" else 1e-3
a = json.load(open(t + "/a.json"))
def rel(x, y, r):
    assert abs(x - y) <= r * abs(y), (x, y)
rel(a["F"], 4.8077, 1e-4)
rel(a["Res"], 0.138889, 1e-5)
assert a["grid_used"] == 10 and a["points"] == 200
rel(a["sigma_F"]["closed_form"], 9.58e-3, 0.01)
rel(a["sigma_RZ_cpp"]["closed_form"], 5.88e-4, 0.01)
rel(a["sigma_F"]["covariance"], 9.68e-3, 0.01)
rel(a["sigma_RZ_cpp"]["covariance"], 6.25e-4, 0.01)
assert a["sigma_RZ_tpp"]["covariance"] > 5 * a["sigma_RZ_cpp"]["covariance"]
for k in ("sigma_C", "sigma_P"):
    assert a[k]["covariance"] > 0
assert 1.5 < a["optimal_depth_ratio"]["closed_form"] < 1.7
assert 1.9 < a["optimal_depth_ratio"]["covariance"] < 2.3  # this target, filling the near image
assert a["mode"] == "grid" and a["inside_image"] and abs(a["near_extent"] - 1) < 1e-6
b = json.load(open(t + "/b.json"))
assert b["depth_ratio"] == b["optimal_depth_ratio"]["covariance"]
assert b["sigma_F"]["covariance"] <= a["sigma_F"]["covariance"] * (1 + tol)
# the user's 10 x 10 target stays in the image at its optimum (it fills the
# near image); sigma_F there is below its neighbours' at +-0.05
assert b["grid_used"] == 10 and b["inside_image"] and b["near_extent"] <= 1 + 1e-6
import glob
for f in glob.glob(t + "/e*.json"):
    assert json.load(open(f))["sigma_F"]["covariance"] >= b["sigma_F"]["covariance"] * (1 - tol), f
# the paper's fixed-Res optimum is constrained to grids inside the image
c = json.load(open(t + "/c.json"))
assert c["mode"] == "res" and c["inside_image"] and c["near_extent"] <= 1 + 1e-6
assert 1.5 < c["depth_ratio"] < 1.8
d = json.load(open(t + "/d.json"))
assert not d["inside_image"] and d["near_extent"] > 1
svg = ET.parse(t + "/plan.svg").getroot()
assert len([e for e in svg.iter() if e.tag.endswith("polyline")]) == 4
print("ccal-plan json/svg ok")
PY
tool "${args[@]}" --depth-ratio 1.6 | grep -q "sigma_F "
set +e
tool --focal-mm 16 > /dev/null 2>&1; r1=$?
tool "${args[@]}" --depth-ratio 0.5 > /dev/null 2>&1; r2=$?
tool "${args[@]}" --depth-ratio abc > /dev/null 2>&1; r3=$?
tool "${args[@]}" --res 0.1 --depth-ratio 1.6 > /dev/null 2>&1; r4=$?   # --grid and --res: refused
set -e
[ "$r1" -eq 2 ] && [ "$r2" -eq 2 ] && [ "$r3" -eq 2 ] && [ "$r4" -eq 2 ] || { echo "usage errors: $r1 $r2 $r3 $r4"; exit 1; }
tool --help | grep -q "usage: ccal-plan"
echo "ccal-plan tests ok"
